# Test suites, all run by ctest (scripts/test), grouped by component. A group whose component is
# not built (DECKLAND_WITH_ROS, DECKLAND_WITH_SIM off) registers one placeholder test that says so
# and is reported as skipped.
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

# deckland_add_skipped(name message): a test that prints why a group is not run and exits with
# its SKIP_RETURN_CODE, so that ctest lists it as "Not Run (Skipped)" rather than as passed.
function(deckland_add_skipped name message)
  add_test(NAME ${name} COMMAND sh -c "echo '${message}'; exit 77")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

# The contract checker of docs/architecture.md "Command contracts" (estimate, outcome, summary).
set(_check_contracts /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_contracts.py)
string(REPLACE ";" " " _check_contracts_sh "${_check_contracts}")

# --- core & config ----------------------------------------------------------------------------
# Pad layout, camera model, tag families.
deckland_add_gtest(test_core PadLayoutTest.cpp CameraModelTest.cpp TagFamilyTest.cpp)
# config/landing.yaml, the key tables and docs/landing_config.md agree; each range check holds.
find_package(yaml-cpp REQUIRED)
deckland_add_gtest(test_landing_config LandingConfigTableTest.cpp LIBS yaml-cpp)

# A separate C++ program finds the library with find_package(deckland), from the build tree and
# from an install (examples/).
add_test(NAME find_package_consumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600)

# --- perception -------------------------------------------------------------------------------
# Detection, pad-centre estimators, synthetic views.
deckland_add_gtest(test_perception SyntheticViewTest.cpp TagDetectorTest.cpp PadEstimatorTest.cpp
                   PadTrackerTest.cpp PadPerceptionTest.cpp
                   PadInWorldTest.cpp)

# --- estimation -------------------------------------------------------------------------------
# Range filter (relative height and vertical velocity).
deckland_add_gtest(test_range_filter RangeFilterTest.cpp)
# Latency compensation.
deckland_add_gtest(test_latency LatencyTest.cpp VehicleTrackTest.cpp)
# Deck-motion prediction, and the deck estimator that feeds it and publishes the deck state.
deckland_add_gtest(test_deck_predictor DeckPredictorTest.cpp DeckEstimatorTest.cpp)
# Pad motion: the filter, feed-forward, intercept and search.
deckland_add_gtest(test_pad_motion PadMotionTest.cpp)
# Touchdown confirmation: the accelerometer/thrust evidence.
deckland_add_gtest(test_touchdown TouchdownDetectorTest.cpp)

# --- guidance ---------------------------------------------------------------------------------
# Guidance laws, PBVS, the state machine (transitions, landing, the calm window's wait, touchdown
# confirmation), missions, the closed loop on a model world.
deckland_add_gtest(test_guidance GuidanceLawsTest.cpp PbvsTest.cpp StateMachineTransitionsTest.cpp
                   StateMachineLandingTest.cpp StateMachineResumeTest.cpp CalmWindowWaitTest.cpp
                   TouchdownConfirmationTest.cpp MissionTest.cpp ClosedLoopTest.cpp
                   HeightConsistencyTest.cpp)
# Calm-window touchdown: the planner, and the landings it times.
deckland_add_gtest(test_calm_window CalmWindowTest.cpp CalmWindowPlannerTest.cpp)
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

# --- pipeline ---------------------------------------------------------------------------------
# The whole on-board chain in one object (LandingPipeline) and its stages (GuidanceChain,
# RangeStage, VehicleTrack).
deckland_add_gtest(test_pipeline LandingPipelineTest.cpp GuidanceChainTest.cpp RangeStageTest.cpp)

# --- simulator --------------------------------------------------------------------------------
if(DECKLAND_WITH_SIM)
  if(NOT TARGET apriltag::apriltag)
    find_package(apriltag REQUIRED)
  endif()
  # Scenario, sea, Bullet world, turbulence, sensors, renderer.
  deckland_add_gtest(test_sim ScenarioTest.cpp SeaMotionTest.cpp BulletWorldTest.cpp
                     RangefinderTest.cpp RenderTest.cpp DistortionMapTest.cpp PadSceneTest.cpp
                     AirframeTest.cpp TurbulenceTest.cpp
                     LIBS deckland_sim_core apriltag::apriltag ${OSMESA_LIBRARY})
  # Runs and campaigns, their outputs held to the contracts.
  find_package(nlohmann_json REQUIRED)
  deckland_add_gtest(test_sim_run SimRunTest.cpp CampaignTest.cpp CampaignClaimTest.cpp
                     CampaignOutputsTest.cpp
                     LIBS deckland_sim_core nlohmann_json::nlohmann_json)
  add_dependencies(test_sim_run deckland_sim)
  # The autopilot's navigation estimate: its error processes, and the autopilot flying on it.
  deckland_add_gtest(test_navigation NavigationModelTest.cpp NavigationErrorsTest.cpp
                     AutopilotOnEstimateTest.cpp LIBS deckland_sim_core)
  # Touchdown confirmation in the simulated world.
  deckland_add_gtest(test_sim_touchdown SimTouchdownTest.cpp LIBS deckland_sim_core)
  # The simulator's turning vessel and a landing on it.
  deckland_add_gtest(test_pad_motion_sim PadMotionSimTest.cpp LIBS deckland_sim_core)
  # deckland_sim with the library's pilot lands on the paper's scenario (one seed, no plots), and
  # its outcome holds to the contract.
  add_test(NAME sim_paper_landing
           COMMAND sh -c "rm -rf sim_paper && ${DECKLAND_TOOLS_DIR}/deckland_sim --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper.yaml --seed 7 --out sim_paper --no-plots && /usr/bin/python3 -c \"import json,sys; o=json.load(open('sim_paper/outcome.json')); sys.exit(0 if o['landed'] and not o['unsafe'] and o['touchdown_error_m'] < 0.10 else 1)\""
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  set_tests_properties(sim_paper_landing PROPERTIES TIMEOUT 300 FIXTURES_SETUP sim_paper)
  add_test(NAME sim_paper_landing_contract
           COMMAND ${_check_contracts} outcome sim_paper/outcome.json
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  set_tests_properties(sim_paper_landing_contract PROPERTIES FIXTURES_REQUIRED sim_paper)
  # simulation/scripts/campaigns.py: its report and the variant scenarios of its sets.
  add_test(NAME campaigns_script
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaigns_script.sh ${PROJECT_SOURCE_DIR} ${DECKLAND_TOOLS_DIR}/deckland_sim)
  set_tests_properties(campaigns_script PROPERTIES TIMEOUT 600)
  # Campaigns stopped by SIGTERM and SIGINT (no process left, no half-written run, the counts,
  # --resume finishes them), and two campaigns writing into one folder at once.
  add_test(NAME campaign_preemption
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_preemption.sh ${PROJECT_SOURCE_DIR} ${DECKLAND_TOOLS_DIR}/deckland_sim)
  set_tests_properties(campaign_preemption PROPERTIES TIMEOUT 600)
  # A campaign's shards through GNU parallel on localhost, stopped and finished.
  add_test(NAME campaign_parallel
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_parallel.sh ${PROJECT_SOURCE_DIR} ${DECKLAND_TOOLS_DIR}/deckland_sim)
  set_tests_properties(campaign_parallel PROPERTIES TIMEOUT 600)
  # simulation/scripts/slurm_campaign.sh on a single-node Slurm started on localhost (as root).
  add_test(NAME campaign_slurm
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm.sh ${PROJECT_SOURCE_DIR} ${DECKLAND_TOOLS_DIR}/deckland_sim)
  set_tests_properties(campaign_slurm PROPERTIES TIMEOUT 900)
else()
  deckland_add_skipped(sim_tests_not_run
    "simulator tests not run: the simulator is not built (DECKLAND_WITH_SIM=OFF): test_sim, test_sim_run, test_navigation, test_sim_touchdown, test_pad_motion_sim, test_sim_fault_tolerance, sim_paper_landing, campaigns_script, campaign_preemption, campaign_parallel, campaign_slurm, tool_bad_input, and the scenario inputs of test_robustness")
endif()

# --- tools ------------------------------------------------------------------------------------
# deckland_pad: the printable pad.
find_package(PNG REQUIRED)
deckland_add_gtest(test_pad_tool PadToolTest.cpp LIBS PNG::PNG)
add_dependencies(test_pad_tool deckland_pad)

# deckland_demo_views renders views (fixture); deckland_estimate's output holds to
# docs/architecture.md (tools/check_contracts.py), its exit codes follow its documentation.
set(_views ${CMAKE_BINARY_DIR}/test/demo_views)
set(_estimate ${DECKLAND_TOOLS_DIR}/deckland_estimate --pad ${PROJECT_SOURCE_DIR}/config/pad.yaml
              --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml)
add_test(NAME tool_demo_views
         COMMAND ${DECKLAND_TOOLS_DIR}/deckland_demo_views --pad ${PROJECT_SOURCE_DIR}/config/pad.yaml
                 --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml --out ${_views})
set_tests_properties(tool_demo_views PROPERTIES FIXTURES_SETUP demo_views
                     PASS_REGULAR_EXPRESSION "centre_tag_only_0m3 +joint +4 +yes")
string(REPLACE ";" " " _estimate_sh "${_estimate}")
foreach(method joint area_weighted)
  add_test(NAME tool_estimate_contract_${method}
           COMMAND sh -c "${_estimate_sh} --method ${method} ${_views}/*.png > estimate_${method}.jsonl && ${_check_contracts_sh} estimate estimate_${method}.jsonl && test $(grep -c '\"pose\":{' estimate_${method}.jsonl) -eq 6"
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
  set_tests_properties(tool_estimate_contract_${method} PROPERTIES FIXTURES_REQUIRED demo_views)
endforeach()
# An unreadable image: reported on its own line (null pose, `error`), the others processed, exit 1.
add_test(NAME tool_estimate_unreadable_image
         COMMAND sh -c "${_estimate_sh} missing.png ${_views}/high_4m.png > estimate_bad.jsonl; rc=$?; test $rc -eq 1 && ${_check_contracts_sh} estimate estimate_bad.jsonl && grep -q '\"error\"' estimate_bad.jsonl && grep -q '\"pose\":{' estimate_bad.jsonl"
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/test)
set_tests_properties(tool_estimate_unreadable_image PROPERTIES FIXTURES_REQUIRED demo_views)
# A malformed pad file (here: a camera file given as the pad): exit 2 with the file named.
add_test(NAME tool_estimate_bad_pad
         COMMAND sh -c "${DECKLAND_TOOLS_DIR}/deckland_estimate --pad ${PROJECT_SOURCE_DIR}/config/camera.yaml --camera ${PROJECT_SOURCE_DIR}/config/camera.yaml x.png 2>&1; test $? -eq 2")
set_tests_properties(tool_estimate_bad_pad PROPERTIES PASS_REGULAR_EXPRESSION "camera.yaml")
add_test(NAME tool_estimate_bad_method COMMAND ${_estimate} --method average x.png)
set_tests_properties(tool_estimate_bad_method PROPERTIES WILL_FAIL TRUE)

# Bad command lines and malformed files given to the three tools: exit codes and messages.
if(DECKLAND_WITH_SIM)
  add_test(NAME tool_bad_input
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${DECKLAND_TOOLS_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(tool_bad_input PROPERTIES TIMEOUT 600)
endif()

# tools/check_contracts.py itself, on small fixtures: good files pass, broken ones fail.
add_test(NAME contracts_script
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/contracts_script.sh ${PROJECT_SOURCE_DIR})

# The tracked text speaks of the product, not of the history of its making.
add_test(NAME product_text_has_no_history
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_history_words.sh ${PROJECT_SOURCE_DIR})

# --- robustness -------------------------------------------------------------------------------
# Malformed inputs (docs/robustness.md), and every saved input of the fuzz targets of fuzz/ (seeds,
# corpus, crash regressions) through the normal build.
set(_robustness_libs)
set(_robustness_defs)
if(DECKLAND_WITH_SIM)
  set(_robustness_libs deckland_sim_core)
  set(_robustness_defs DECKLAND_FUZZ_WITH_SCENARIO DECKLAND_TEST_SCENARIO)
endif()
deckland_add_gtest(test_robustness BadInputTest.cpp FuzzRegressionTest.cpp
                   ${PROJECT_SOURCE_DIR}/fuzz/fuzz_targets.cpp LIBS ${_robustness_libs})
target_include_directories(test_robustness PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_robustness PRIVATE ${_robustness_defs})
target_compile_options(test_robustness PRIVATE -Wall -Wextra)
# Sensor faults met by the state machine and the range filter, and the landings under faults and
# gusts that were unsafe, flown again on their seeds (docs/results.md, the fault sweep).
deckland_add_gtest(test_fault_tolerance FaultToleranceTest.cpp)
target_compile_options(test_fault_tolerance PRIVATE -Wall -Wextra)
if(DECKLAND_WITH_SIM)
  deckland_add_gtest(test_sim_fault_tolerance SimFaultToleranceTest.cpp LIBS deckland_sim_core)
  target_compile_options(test_sim_fault_tolerance PRIVATE -Wall -Wextra)
endif()

# --- ROS --------------------------------------------------------------------------------------
if(DECKLAND_WITH_ROS)
  # After `source build/devel/setup.bash` ROS tools find the package and its messages.
  add_test(NAME ros_package_found
           COMMAND bash -c "source '${CMAKE_BINARY_DIR}/devel/setup.bash' && test \"$(rospack find deckland)\" = '${PROJECT_SOURCE_DIR}' && rosmsg show deckland/RelativeHeight | grep -q height_m")
  # Messages <-> library types, node utilities.
  deckland_add_gtest(test_ros_conversions RosConversionsTest.cpp RosNodeUtilTest.cpp LIBS deckland_ros)
  # mavros_msgs (MAVROS's or ros/mavros_msgs): the MD5 sums of MAVROS's messages and services.
  deckland_add_gtest(test_ros_mavros_msgs ros/MavrosMsgsTest.cpp LIBS deckland_ros)
  # landing's side of MAVROS: the flight-mode gate and the PositionTarget setpoint.
  deckland_add_gtest(test_ros_mavros_link ros/MavrosLinkTest.cpp LIBS deckland_mavros_link)
  # The fuzz target over the message conversions (fuzz/ros_fuzz_targets.cpp): seeds and saved inputs.
  deckland_add_gtest(test_ros_fuzz_regression RosFuzzRegressionTest.cpp
                     ${PROJECT_SOURCE_DIR}/fuzz/ros_fuzz_targets.cpp LIBS deckland_ros)
  target_include_directories(test_ros_fuzz_regression PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  target_compile_options(test_ros_fuzz_regression PRIVATE -Wall -Wextra)

  # Rostests, each on its own master, run by ctest.
  # deckland_add_rostest(name test_file source): the test node goes to devel/lib/deckland, where
  # rostest finds it by package and type.
  function(deckland_add_rostest name test_file source)
    add_executable(test_${name}_node ${source})
    target_link_libraries(test_${name}_node PRIVATE deckland_ros GTest::gtest)
    target_compile_definitions(test_${name}_node PRIVATE DECKLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME rostest_${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_rostest.sh ${CMAKE_BINARY_DIR}
                     ${CMAKE_CURRENT_SOURCE_DIR}/ros/${test_file})
    set_tests_properties(rostest_${name} PROPERTIES TIMEOUT 300 RESOURCE_LOCK ros_master)
  endfunction()
  deckland_add_rostest(pad_detector pad_detector.test ros/PadDetectorNodeTest.cpp)
  deckland_add_rostest(range_filter range_filter.test ros/RangeFilterNodeTest.cpp)
  deckland_add_rostest(landing landing.test ros/LandingNodeTest.cpp)
  # The pad_detector test again, against deckland/PadDetectorNodelet loaded into a nodelet manager.
  add_test(NAME rostest_pad_detector_nodelet
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_rostest.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/ros/pad_detector_nodelet.test)
  set_tests_properties(rostest_pad_detector_nodelet PROPERTIES TIMEOUT 300 RESOURCE_LOCK ros_master)
  # pad_detector fed hostile input (sizes that wrap, zero stamps, a camera_info from the future),
  # as the node and as the nodelet; and its ~image_transport parameter.
  deckland_add_rostest(pad_detector_wire pad_detector_wire.test ros/PadDetectorWireTest.cpp)
  add_test(NAME rostest_pad_detector_wire_nodelet
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/run_rostest.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/ros/pad_detector_wire_nodelet.test)
  set_tests_properties(rostest_pad_detector_wire_nodelet PROPERTIES TIMEOUT 300 RESOURCE_LOCK ros_master)
  add_test(NAME ros_pad_detector_image_transport
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/pad_detector_transport.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(ros_pad_detector_image_transport PROPERTIES TIMEOUT 300)
  # range_filter and pad_detector fed known bad inputs: /diagnostics reports the exact counts.
  deckland_add_rostest(diagnostics diagnostics.test ros/DiagnosticsTest.cpp)
  add_test(NAME ros_nodes_refuse_bad_parameters
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/refuses_bad_parameters.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(ros_nodes_refuse_bad_parameters PROPERTIES TIMEOUT 300)
  # The package built by catkin_make in a new workspace (on-board: without the simulator, Bullet,
  # OSMesa, the benchmarks) and used from its devel and install spaces. A full build of its own
  # (ccache makes the next ones quicker): label `catkin`, `ctest -LE catkin` leaves it out.
  add_test(NAME catkin_workspace_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/catkin_workspace.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(catkin_workspace_build PROPERTIES TIMEOUT 3600 LABELS catkin
                       RESOURCE_LOCK ros_master)

  # The main job: sim.launch lands through the ROS nodes, its topics at their rates, its outcome
  # held to the contract.
  if(DECKLAND_WITH_SIM)
    add_test(NAME rostest_sim_launch_lands
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/sim_landing.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(rostest_sim_launch_lands PROPERTIES TIMEOUT 900 RESOURCE_LOCK ros_master)
    # ... and with pad_detector as the nodelet in a manager (sim.launch nodelet:=true).
    add_test(NAME rostest_sim_launch_lands_nodelet
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/sim_landing.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                     nodelet)
    set_tests_properties(rostest_sim_launch_lands_nodelet PROPERTIES TIMEOUT 900 RESOURCE_LOCK ros_master)
    # The same loop through MAVROS's interface (sim.launch autopilot:=mavros): it lands; a pilot's
    # takeover mid-descent; the give-up action through set_mode; the disarm only on the deck.
    foreach(_variant lands takeover give_up disarm)
      add_test(NAME rostest_sim_mavros_${_variant}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros/sim_mavros.sh ${CMAKE_BINARY_DIR}
                       ${PROJECT_SOURCE_DIR} ${_variant})
      set_tests_properties(rostest_sim_mavros_${_variant} PROPERTIES TIMEOUT 900
                           RESOURCE_LOCK ros_master)
    endforeach()
  else()
    deckland_add_skipped(rostest_sim_launch_not_run
      "rostest_sim_launch_lands not run: the simulator is not built (DECKLAND_WITH_SIM=OFF)")
  endif()
else()
  deckland_add_skipped(rostests_not_run
    "rostests not run: the ROS nodes are not built (DECKLAND_WITH_ROS=OFF): ros_package_found, test_ros_conversions, test_ros_mavros_msgs, catkin_workspace_build, rostest_*, ros_nodes_refuse_bad_parameters")
endif()
