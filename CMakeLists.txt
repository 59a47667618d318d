cmake_minimum_required(VERSION 3.16)
project(deckland VERSION 0.1.0 LANGUAGES C CXX)

# --- build settings ------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No -ffast-math anywhere: the estimators rely on NaN and Inf checks.

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(DECKLAND_WITH_ROS "Build the ROS 1 nodes (needs Debian's catkin and roscpp)" ON)
option(DECKLAND_WITH_SIM "Build the simulator (needs Bullet and OSMesa)" ON)
option(DECKLAND_BUILD_TESTS "Build the test suites" ON)
option(DECKLAND_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DECKLAND_FUZZ "Add the libFuzzer targets of fuzz/ (clang; build --target deckland_fuzzers)" OFF)

if(DECKLAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- Python: catkin's configure needs an interpreter with catkin_pkg ------------------------------
# The python3 on PATH may be a separate interpreter without Debian's ROS modules, so pick one that
# can import catkin_pkg ourselves; plain `cmake -S . -B build` has to work.
include(cmake/FindCatkinPython.cmake)
deckland_choose_python()

# --- catkin (ROS 1), optional --------------------------------------------------------------------
set(DECKLAND_ROS_COMPONENTS roscpp std_msgs sensor_msgs geometry_msgs nav_msgs tf2 tf2_ros
    tf2_geometry_msgs tf2_eigen diagnostic_updater message_filters message_generation)
if(DECKLAND_WITH_ROS)
  find_package(catkin QUIET COMPONENTS ${DECKLAND_ROS_COMPONENTS})
  if(NOT catkin_FOUND)
    message(WARNING "catkin or a ROS package was not found: building without the ROS nodes "
                    "(install ros-base-dev and the packages of scripts/deps, or set -DDECKLAND_WITH_ROS=OFF)")
    set(DECKLAND_WITH_ROS OFF)
  endif()
endif()

include(GNUInstallDirs)
if(DECKLAND_WITH_ROS)
  include(ros/messages.cmake)
  # The core library exports its own CMake config (deckland::deckland); catkin's would clash.
  catkin_package(SKIP_CMAKE_CONFIG_GENERATION SKIP_PKG_CONFIG_GENERATION
                 CATKIN_DEPENDS message_runtime roscpp std_msgs sensor_msgs geometry_msgs nav_msgs)
else()
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
# Where the command-line tools land in the build tree (catkin puts them in devel/lib/deckland).
set(DECKLAND_TOOLS_DIR ${CMAKE_BINARY_DIR}/bin)

# --- the layers ----------------------------------------------------------------------------------
add_subdirectory(libdeckland)
add_subdirectory(tools)
if(DECKLAND_WITH_SIM)
  add_subdirectory(simulation)
endif()
if(DECKLAND_WITH_ROS)
  add_subdirectory(ros)
endif()
if(DECKLAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
add_subdirectory(bench)
if(DECKLAND_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- CMake package config: find_package(deckland) from the build tree and from an install -------
include(CMakePackageConfigHelpers)
set(DECKLAND_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/deckland)
configure_package_config_file(cmake/decklandConfig.cmake.in
  ${CMAKE_BINARY_DIR}/decklandConfig.cmake
  INSTALL_DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/decklandConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
export(EXPORT decklandTargets NAMESPACE deckland:: FILE ${CMAKE_BINARY_DIR}/decklandTargets.cmake)
install(EXPORT decklandTargets NAMESPACE deckland:: DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})
install(FILES ${CMAKE_BINARY_DIR}/decklandConfig.cmake ${CMAKE_BINARY_DIR}/decklandConfigVersion.cmake
        DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland/config)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland)
