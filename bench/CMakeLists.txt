# Benchmarks: built, never run by the tests (they report figures, they assert nothing). Added with
# the simulator only (DECKLAND_WITH_SIM): an on-board build has no use for them.
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_detection)
if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
set(_bench_dir ${PROJECT_BINARY_DIR}/bench)

# Guidance on the idealised closed loop of test/ClosedLoopWorld.h, over many seeds (build/bin).
add_executable(deckland_guidance_eval guidance_eval.cpp)
target_link_libraries(deckland_guidance_eval PRIVATE deckland::deckland)
target_include_directories(deckland_guidance_eval PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(deckland_guidance_eval PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(deckland_guidance_eval PRIVATE -Wall -Wextra)
set_target_properties(deckland_guidance_eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DECKLAND_TOOLS_DIR})

# The simulator's real-time factor (docs/simulation.md).
add_executable(sim_realtime_bench sim_realtime_bench.cpp)
target_link_libraries(sim_realtime_bench PRIVATE deckland_sim_core CLI11::CLI11)
target_compile_options(sim_realtime_bench PRIVATE -Wall -Wextra)
set_target_properties(sim_realtime_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_bench_dir})
# Per-stage cost of a closed-loop landing against the bare AprilTag detector (docs/perf.md).
add_executable(stage_bench stage_bench.cpp)
target_link_libraries(stage_bench PRIVATE deckland_sim_core apriltag::apriltag CLI11::CLI11
                                          ${OSMESA_LIBRARY})
target_compile_options(stage_bench PRIVATE -Wall -Wextra)
set_target_properties(stage_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_bench_dir})

# Perception: pipeline cost against bare libapriltag, accuracy sweep of both pad-centre methods.
foreach(prog bench_perception eval_perception)
  add_executable(${prog} ${prog}.cpp)
  target_link_libraries(${prog} PRIVATE deckland::deckland CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(${prog} PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${prog} PRIVATE -Wall -Wextra)
  set_target_properties(${prog} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_bench_dir})
endforeach()
target_link_libraries(bench_perception PRIVATE apriltag::apriltag ${VISP_LIBRARIES})
target_include_directories(bench_perception SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})

# Deck-motion prediction against ground truth in simulated landings (docs/results.md).
add_executable(deckland_deck_prediction_eval deck_prediction_eval.cpp)
target_link_libraries(deckland_deck_prediction_eval PRIVATE deckland_sim_core CLI11::CLI11)
target_compile_options(deckland_deck_prediction_eval PRIVATE -Wall -Wextra)
set_target_properties(deckland_deck_prediction_eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_bench_dir})
