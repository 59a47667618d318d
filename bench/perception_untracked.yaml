# Perception with tracking off: every frame searched whole (the comparison of docs/perf.md and
# docs/results.md). Every other key takes its default.
tracking:
  enabled: false
