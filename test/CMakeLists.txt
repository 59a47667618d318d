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

# The simulator (simulation/): scenario, sea, Bullet world, sensors, renderer, runs, campaigns.
if(DECKLAND_WITH_SIM)
  if(NOT TARGET apriltag::apriltag)
    find_package(apriltag REQUIRED)
  endif()
  deckland_add_gtest(test_sim ScenarioTest.cpp SeaMotionTest.cpp BulletWorldTest.cpp
                     RangefinderTest.cpp RenderTest.cpp LIBS deckland_sim_core apriltag::apriltag)
  find_package(nlohmann_json REQUIRED)
  deckland_add_gtest(test_sim_run SimRunTest.cpp CampaignTest.cpp
                     LIBS deckland_sim_core nlohmann_json::nlohmann_json)
  add_dependencies(test_sim_run deckland_sim)
endif()
