# libdeckland: the ROS-free core. Nothing here may include ROS, Bullet or OpenGL.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(apriltag REQUIRED)
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_visual_features visp_vs)

# One source list per component, so that parallel work touches separate lines.
set(DECKLAND_CORE_SOURCES
  src/input_error.cpp
  src/types.cpp
  src/landing_pipeline.cpp
  src/guidance_chain.cpp
)
set(DECKLAND_CONFIG_SOURCES
  src/config/yaml_fields.cpp
  src/config/landing_config.cpp
  src/config/landing_tables.cpp
  src/config/height_check_table.cpp
  src/config/estimation_tables.cpp
)
set(DECKLAND_PERCEPTION_SOURCES
  src/perception/tag_family.cpp
  src/perception/pad_layout.cpp
  src/perception/camera_model.cpp
  src/perception/planar_pose.cpp
  src/perception/tag_detector.cpp
  src/perception/shared_tag_family.cpp
  src/perception/pad_estimator.cpp
  src/perception/pad_tracker.cpp
  src/perception/synthetic_view.cpp
)
set(DECKLAND_ESTIMATION_SOURCES
  src/estimation/range_filter.cpp
  src/estimation/deck_predictor.cpp
  src/estimation/deck_predictor_harmonic.cpp
  src/estimation/deck_predictor_resonator.cpp
  src/estimation/deck_estimator.cpp
  src/estimation/latency.cpp
  src/estimation/vehicle_track.cpp
  src/estimation/range_stage.cpp
  src/estimation/missing_velocity.cpp
  src/estimation/pad_motion.cpp
  src/estimation/pad_in_world.cpp
  src/estimation/touchdown_detector.cpp
)
set(DECKLAND_GUIDANCE_SOURCES
  src/guidance/laws.cpp
  src/guidance/pbvs.cpp
  src/guidance/transitions.cpp
  src/guidance/state_machine.cpp
  src/guidance/state_machine_setpoints.cpp
  src/guidance/state_machine_authority.cpp
  src/guidance/touchdown_confirmation.cpp
  src/guidance/height_check.cpp
  src/guidance/calm_window_planner.cpp
  src/guidance/mission.cpp
)

add_library(deckland SHARED
  ${DECKLAND_CORE_SOURCES}
  ${DECKLAND_CONFIG_SOURCES}
  ${DECKLAND_PERCEPTION_SOURCES}
  ${DECKLAND_ESTIMATION_SOURCES}
  ${DECKLAND_GUIDANCE_SOURCES}
)
add_library(deckland::deckland ALIAS deckland)
set_target_properties(deckland PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                          EXPORT_NAME deckland)
target_include_directories(deckland
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_options(deckland PRIVATE -Wall -Wextra)
# Public headers use Eigen only; ViSP, AprilTag and yaml-cpp stay behind the library's ABI.
target_link_libraries(deckland
  PUBLIC Eigen3::Eigen
  PRIVATE ${VISP_LIBRARIES} yaml-cpp apriltag::apriltag)
target_include_directories(deckland SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})

install(TARGETS deckland EXPORT decklandTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/deckland DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
