# Benchmarks: built, never run by the tests (they report figures, they assert nothing).

# Guidance on the idealised closed loop of test/ClosedLoopWorld.h, over many seeds.
add_executable(deckland_guidance_eval guidance_eval.cpp)
target_link_libraries(deckland_guidance_eval PRIVATE deckland::deckland)
target_include_directories(deckland_guidance_eval PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(deckland_guidance_eval PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(deckland_guidance_eval PRIVATE -Wall -Wextra)
