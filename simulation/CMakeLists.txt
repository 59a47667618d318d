# The simulator: a user of libdeckland exactly like the robot (Bullet, OSMesa, sea and sensors).
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake has relative paths: use its pkg-config file.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)

# deckland_sim_core: sea, Bullet world, autopilot model, sensors, renderer, runs and campaigns.
add_library(deckland_sim_core STATIC
  src/scenario.cpp
  src/sea.cpp
  src/autopilot.cpp
  src/flight_modes.cpp
  src/world.cpp
  src/turbulence.cpp
  src/sensors.cpp
  src/rangefinder.cpp
  src/airframe.cpp
  src/navigation_errors.cpp
  src/navigation.cpp
  src/pad_scene.cpp
  src/distortion_map.cpp
  src/renderer.cpp
  src/data_dirs.cpp
)
target_include_directories(deckland_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(deckland_sim_core SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
target_compile_options(deckland_sim_core PRIVATE -Wall -Wextra)
target_compile_definitions(deckland_sim_core PRIVATE
  DECKLAND_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  DECKLAND_SIM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts"
  DECKLAND_BUILD_DIR="${PROJECT_BINARY_DIR}"
  DECKLAND_SHARE_DESTINATION="${DECKLAND_SHARE_DESTINATION}"
  DECKLAND_SCRIPTS_DESTINATION="${DECKLAND_SCRIPTS_DESTINATION}")
target_link_libraries(deckland_sim_core
  PUBLIC deckland::deckland
  PRIVATE yaml-cpp PkgConfig::BULLET ${OSMESA_LIBRARY} PNG::PNG nlohmann_json::nlohmann_json)
target_sources(deckland_sim_core PRIVATE src/scripted_pilot.cpp src/run.cpp src/campaign.cpp src/claim.cpp
                                         src/campaign_files.cpp
                                         src/library_pilot.cpp)

# deckland_sim: the command of docs/architecture.md, beside the other tools.
add_executable(deckland_sim deckland_sim_main.cpp)
target_link_libraries(deckland_sim PRIVATE deckland_sim_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(deckland_sim PRIVATE -Wall -Wextra)
set_target_properties(deckland_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DECKLAND_TOOLS_DIR})
install(TARGETS deckland_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
