# Benchmarks: built, never run by the tests (they report figures, they assert nothing).
