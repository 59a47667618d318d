# Test suites, all run by ctest (scripts/test).
find_package(GTest REQUIRED)
include(GoogleTest)

# deckland_add_gtest(name source... [LIBS lib...]): one gtest executable, its tests discovered.
function(deckland_add_gtest name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE deckland::deckland GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DECKLAND_TOOLS_DIR="${DECKLAND_TOOLS_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test DISCOVERY_TIMEOUT 60)
endfunction()

deckland_add_gtest(test_core PadLayoutTest.cpp CameraModelTest.cpp TagFamilyTest.cpp)

# Perception: detection, pad-centre estimators, synthetic views.
deckland_add_gtest(test_perception SyntheticViewTest.cpp TagDetectorTest.cpp PadEstimatorTest.cpp
                   PadInWorldTest.cpp)

# Perception tools: deckland_demo_views renders views (fixture); deckland_estimate's output holds to
# ARCHITECTURE.md (check-contracts), its exit codes follow its documentation.
set(DECKLAND_CHECK_CONTRACTS "${PROJECT_SOURCE_DIR}/../shared/tools/check-contracts" CACHE FILEPATH
    "the contract checker of ARCHITECTURE.md")
set(_views ${CMAKE_BINARY_DIR}/test/demo_views)
set(_estimate ${DECKLAND_TOOLS_DIR}/deckland_estimate --pad ${PROJECT_SOURCE_DIR}/config/pad.yaml
              --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml)
add_test(NAME tool_demo_views
         COMMAND ${DECKLAND_TOOLS_DIR}/deckland_demo_views --pad ${PROJECT_SOURCE_DIR}/config/pad.yaml
                 --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml --out ${_views})
set_tests_properties(tool_demo_views PROPERTIES FIXTURES_SETUP demo_views
                     PASS_REGULAR_EXPRESSION "centre_tag_only_0m3 +joint +4 +yes")
string(REPLACE ";" " " _estimate_sh "${_estimate}")
if(EXISTS ${DECKLAND_CHECK_CONTRACTS})
  foreach(method joint area_weighted)
    add_test(NAME tool_estimate_contract_${method}
             COMMAND sh -c "${_estimate_sh} --method ${method} ${_views}/*.png > estimate_${method}.jsonl && ${DECKLAND_CHECK_CONTRACTS} estimate estimate_${method}.jsonl && test $(grep -c '\"pose\":{' estimate_${method}.jsonl) -eq 6"
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
    set_tests_properties(tool_estimate_contract_${method} PROPERTIES FIXTURES_REQUIRED demo_views)
  endforeach()
  # An unreadable image: reported on its own line (null pose, `error`), the others processed, exit 1.
  add_test(NAME tool_estimate_unreadable_image
           COMMAND sh -c "${_estimate_sh} missing.png ${_views}/high_4m.png > estimate_bad.jsonl; rc=$?; test $rc -eq 1 && ${DECKLAND_CHECK_CONTRACTS} estimate estimate_bad.jsonl && grep -q '\"error\"' estimate_bad.jsonl && grep -q '\"pose\":{' estimate_bad.jsonl"
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  set_tests_properties(tool_estimate_unreadable_image PROPERTIES FIXTURES_REQUIRED demo_views)
else()
  message(STATUS "deckland: ${DECKLAND_CHECK_CONTRACTS} not found; deckland_estimate's contract test is not registered")
endif()
# A malformed pad file (here: a camera file given as the pad): exit 2 with the file named.
add_test(NAME tool_estimate_bad_pad
         COMMAND sh -c "${DECKLAND_TOOLS_DIR}/deckland_estimate --pad ${PROJECT_SOURCE_DIR}/config/camera.yaml --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml x.png 2>&1; test $? -eq 2")
set_tests_properties(tool_estimate_bad_pad PROPERTIES PASS_REGULAR_EXPRESSION "camera.yaml")
add_test(NAME tool_estimate_bad_method COMMAND ${_estimate} --method average x.png)
set_tests_properties(tool_estimate_bad_method PROPERTIES WILL_FAIL TRUE)
