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

# Built as one package of a catkin workspace (catkin_make, catkin build) rather than on its own.
if(CATKIN_TOPLEVEL OR DEFINED CATKIN_DEVEL_PREFIX)
  set(DECKLAND_IN_CATKIN_WORKSPACE ON)
else()
  set(DECKLAND_IN_CATKIN_WORKSPACE OFF)
endif()

option(DECKLAND_WITH_ROS "Build the ROS 1 nodes (needs catkin and roscpp)" ON)
option(DECKLAND_WITH_SIM "Build the simulator and the benchmarks (needs Bullet and OSMesa)" ON)
# In a workspace the test suites are built only when asked for (-DDECKLAND_BUILD_TESTS=ON).
if(DECKLAND_IN_CATKIN_WORKSPACE)
  option(DECKLAND_BUILD_TESTS "Build the test suites" OFF)
else()
  option(DECKLAND_BUILD_TESTS "Build the test suites" ON)
endif()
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
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
# Where the command-line tools land in the build tree: build/bin (the ROS nodes go to catkin's
# devel/lib/deckland, where the tools get a link each, see below).
set(DECKLAND_TOOLS_DIR ${PROJECT_BINARY_DIR}/bin)

# Where config/ and the Python programs go. With ROS: the package's share and lib directories of
# catkin ($(find deckland)/config/..., `rosrun deckland <tool>`, roslaunch deckland <file>);
# catkin installs package.xml itself.
if(DECKLAND_WITH_ROS)
  set(DECKLAND_SHARE_DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
  set(DECKLAND_SCRIPTS_DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  set(DECKLAND_SHARE_DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland)
  set(DECKLAND_SCRIPTS_DESTINATION ${CMAKE_INSTALL_DATADIR}/deckland/scripts)
endif()

# --- the layers ----------------------------------------------------------------------------------
add_subdirectory(libdeckland)
add_subdirectory(tools)
if(DECKLAND_WITH_SIM)
  add_subdirectory(simulation)
  set_property(GLOBAL APPEND PROPERTY DECKLAND_TOOLS deckland_sim)
endif()
if(DECKLAND_WITH_ROS)
  add_subdirectory(ros)
endif()
if(DECKLAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
# The benchmarks fly simulated landings or compare with them: not part of an on-board build.
if(DECKLAND_WITH_SIM)
  add_subdirectory(bench)
endif()
if(DECKLAND_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- CMake package config: find_package(deckland) from the build tree and from an install -------
include(CMakePackageConfigHelpers)
set(DECKLAND_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/deckland)
configure_package_config_file(cmake/decklandConfig.cmake.in
  ${PROJECT_BINARY_DIR}/decklandConfig.cmake
  INSTALL_DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/decklandConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
export(EXPORT decklandTargets NAMESPACE deckland:: FILE ${PROJECT_BINARY_DIR}/decklandTargets.cmake)
install(EXPORT decklandTargets NAMESPACE deckland:: DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})
install(FILES ${PROJECT_BINARY_DIR}/decklandConfig.cmake ${PROJECT_BINARY_DIR}/decklandConfigVersion.cmake
        DESTINATION ${DECKLAND_CMAKE_INSTALL_DIR})

# --- data, launch files, tools: found from an install as from the source tree -------------------
# (The destinations are set before the subdirectories, whose programs find their data there.)
if(NOT DECKLAND_WITH_ROS)
  install(FILES package.xml DESTINATION ${DECKLAND_SHARE_DESTINATION})
endif()
install(DIRECTORY config/ DESTINATION ${DECKLAND_SHARE_DESTINATION}/config)
if(DECKLAND_WITH_ROS)
  install(DIRECTORY launch/ DESTINATION ${DECKLAND_SHARE_DESTINATION}/launch)
  # Each command-line tool (build/bin) also in the package's lib directory, for rosrun: a link in
  # the devel space, a copy in the install space (besides the one in bin/).
  get_property(_deckland_tools GLOBAL PROPERTY DECKLAND_TOOLS)
  set(_deckland_devel_bin ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  file(MAKE_DIRECTORY ${_deckland_devel_bin})
  foreach(_tool ${_deckland_tools})
    get_target_property(_tool_dir ${_tool} RUNTIME_OUTPUT_DIRECTORY)
    file(CREATE_LINK ${_tool_dir}/${_tool} ${_deckland_devel_bin}/${_tool} SYMBOLIC)
    install(TARGETS ${_tool} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endif()
# The Python programs users run: campaigns, plots, the contract checker.
install(PROGRAMS simulation/scripts/campaigns.py simulation/scripts/plot_run.py
                 simulation/scripts/search_table.py tools/check_contracts.py
        DESTINATION ${DECKLAND_SCRIPTS_DESTINATION})
install(FILES simulation/scripts/campaign_outcomes.py DESTINATION ${DECKLAND_SCRIPTS_DESTINATION})
