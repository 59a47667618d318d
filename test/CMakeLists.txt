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

# Range filter, guidance, state machine, missions (issue 3 and issue 2 item 7).
deckland_add_gtest(test_guidance RangeFilterTest.cpp GuidanceLawsTest.cpp PbvsTest.cpp StateMachineTest.cpp MissionTest.cpp ClosedLoopTest.cpp)
# The C++ example of docs/guidance.md, extracted so that the test compiles exactly the doc's code.
set(_deckland_guidance_doc_path ${PROJECT_SOURCE_DIR}/docs/guidance.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_deckland_guidance_doc_path})
file(READ ${_deckland_guidance_doc_path} _deckland_guidance_doc)
if(NOT _deckland_guidance_doc MATCHES "<!-- example:begin -->\n```cpp\n(.*)```\n<!-- example:end -->")
  message(FATAL_ERROR "docs/guidance.md: expected a ```cpp block between <!-- example:begin --> and <!-- example:end -->")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/guidance_example.inc.tmp "${CMAKE_MATCH_1}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/guidance_example.inc.tmp
               ${CMAKE_CURRENT_BINARY_DIR}/guidance_example.inc COPYONLY)  # touched only on change
deckland_add_gtest(test_guidance_example GuidanceExampleTest.cpp)
target_include_directories(test_guidance_example PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
