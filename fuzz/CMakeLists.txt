# libFuzzer targets (docs/robustness.md). Configure a build of their own with clang, e.g.
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DDECKLAND_FUZZ=ON -DDECKLAND_WITH_ROS=OFF \
#       -DDECKLAND_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz --target deckland_fuzzers -j2
# and build only that target: it compiles the library's sources (and the scenario loader) once
# more, instrumented for coverage, ASan and UBSan, and nothing else of the project.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DECKLAND_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
if(NOT TARGET apriltag::apriltag)
  find_package(apriltag REQUIRED)
endif()
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_visual_features visp_vs)

# -O1 and line tables only (after the build type's flags, so they win): the usual fuzzing build,
# and half the compile time of -O2 -g on the Eigen-heavy sources.
set(DECKLAND_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer -O1 -gline-tables-only)

# The library's own sources (whatever libdeckland/CMakeLists.txt lists), instrumented.
get_target_property(_deckland_sources deckland SOURCES)
list(TRANSFORM _deckland_sources PREPEND ${PROJECT_SOURCE_DIR}/libdeckland/)
add_library(deckland_fuzz_lib STATIC EXCLUDE_FROM_ALL ${_deckland_sources}
            ${PROJECT_SOURCE_DIR}/simulation/src/scenario.cpp fuzz_targets.cpp)
target_include_directories(deckland_fuzz_lib
  PUBLIC ${PROJECT_SOURCE_DIR}/libdeckland/include ${PROJECT_SOURCE_DIR}/simulation/include
  PRIVATE ${PROJECT_SOURCE_DIR}/libdeckland/src)
target_include_directories(deckland_fuzz_lib SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_compile_definitions(deckland_fuzz_lib PRIVATE
  DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DECKLAND_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  DECKLAND_FUZZ_WITH_SCENARIO)
target_compile_options(deckland_fuzz_lib PRIVATE ${DECKLAND_FUZZ_FLAGS} -Wall -Wextra)
target_link_libraries(deckland_fuzz_lib PUBLIC Eigen3::Eigen ${VISP_LIBRARIES} yaml-cpp apriltag::apriltag)

# deckland_fuzz_<name>: one program a target; corpora in fuzz/corpus/<name>, dictionaries in fuzz/dict.
set(DECKLAND_FUZZ_TARGETS
  pad_layout:padLayout camera_model:cameraModel scenario:scenario mission:mission
  landing_config:landingConfig perception_config:perceptionConfig pad_estimator:padEstimator)
add_custom_target(deckland_fuzzers)
foreach(entry ${DECKLAND_FUZZ_TARGETS})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 body)
  add_executable(deckland_fuzz_${name} EXCLUDE_FROM_ALL fuzz_main.cpp)
  target_compile_definitions(deckland_fuzz_${name} PRIVATE DECKLAND_FUZZ_BODY=${body})
  target_compile_options(deckland_fuzz_${name} PRIVATE ${DECKLAND_FUZZ_FLAGS} -Wall -Wextra)
  target_link_libraries(deckland_fuzz_${name} PRIVATE deckland_fuzz_lib)
  target_link_options(deckland_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(deckland_fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(deckland_fuzzers deckland_fuzz_${name})
endforeach()

# deckland_fuzz_ros_messages: the ROS message conversions (ros/src/sensor_conversions.cpp, no node,
# no deckland message) on deserialised bytes (ros_fuzz_targets.h), with roscpp's serialisation and
# time libraries from Debian; deckland_fuzz_ros_messages_seeds writes its seeds.
find_path(DECKLAND_FUZZ_ROS_INCLUDE_DIR ros/serialization.h)
find_library(DECKLAND_FUZZ_ROSCPP_SERIALIZATION_LIB roscpp_serialization)
find_library(DECKLAND_FUZZ_ROSTIME_LIB rostime)
find_library(DECKLAND_FUZZ_CPP_COMMON_LIB cpp_common)
foreach(_v DECKLAND_FUZZ_ROS_INCLUDE_DIR DECKLAND_FUZZ_ROSCPP_SERIALIZATION_LIB DECKLAND_FUZZ_ROSTIME_LIB
           DECKLAND_FUZZ_CPP_COMMON_LIB)
  if(NOT ${_v})
    message(FATAL_ERROR "${_v} not found (Debian packages ros-base-dev, libroscpp-dev)")
  endif()
endforeach()
add_library(deckland_fuzz_ros STATIC EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/ros/src/sensor_conversions.cpp
            ros_fuzz_targets.cpp)
target_include_directories(deckland_fuzz_ros PUBLIC ${PROJECT_SOURCE_DIR}/ros/include)
target_include_directories(deckland_fuzz_ros SYSTEM PUBLIC ${DECKLAND_FUZZ_ROS_INCLUDE_DIR})
target_compile_options(deckland_fuzz_ros PRIVATE ${DECKLAND_FUZZ_FLAGS} -Wall -Wextra)
target_link_libraries(deckland_fuzz_ros PUBLIC deckland_fuzz_lib ${DECKLAND_FUZZ_ROSCPP_SERIALIZATION_LIB}
                      ${DECKLAND_FUZZ_ROSTIME_LIB} ${DECKLAND_FUZZ_CPP_COMMON_LIB})
add_executable(deckland_fuzz_ros_messages EXCLUDE_FROM_ALL fuzz_main.cpp)
target_compile_definitions(deckland_fuzz_ros_messages PRIVATE DECKLAND_FUZZ_BODY=rosMessages DECKLAND_FUZZ_ROS)
target_compile_options(deckland_fuzz_ros_messages PRIVATE ${DECKLAND_FUZZ_FLAGS} -Wall -Wextra)
target_link_libraries(deckland_fuzz_ros_messages PRIVATE deckland_fuzz_ros)
target_link_options(deckland_fuzz_ros_messages PRIVATE -fsanitize=fuzzer,address,undefined)
add_executable(deckland_fuzz_ros_messages_seeds EXCLUDE_FROM_ALL ros_fuzz_seeds.cpp)
target_link_libraries(deckland_fuzz_ros_messages_seeds PRIVATE deckland_fuzz_ros)
target_link_options(deckland_fuzz_ros_messages_seeds PRIVATE -fsanitize=address,undefined)
set_target_properties(deckland_fuzz_ros_messages deckland_fuzz_ros_messages_seeds PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
add_dependencies(deckland_fuzzers deckland_fuzz_ros_messages deckland_fuzz_ros_messages_seeds)
