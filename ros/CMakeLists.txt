# ROS 1 nodes: thin wrappers that convert messages, call libdeckland and publish.
# deckland_ros: the conversions (one file of free functions) shared by every node.
# Its users (every node) get the headers generated from msg/ and mavros_msgs (ros/messages.cmake)
# built before them.
add_library(deckland_ros STATIC src/conversions.cpp)
target_include_directories(deckland_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(deckland_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS}
                           ${DECKLAND_MAVROS_MSGS_INCLUDE_DIRS})
target_link_libraries(deckland_ros PUBLIC deckland::deckland ${catkin_LIBRARIES})
target_compile_options(deckland_ros PRIVATE -Wall -Wextra)
add_dependencies(deckland_ros ${PROJECT_NAME}_generate_messages_cpp mavros_msgs_generate_messages_cpp)
target_sources(deckland_ros PRIVATE src/node_util.cpp src/sensor_conversions.cpp src/offboard_gate.cpp)

# deckland_add_node(name source): a node in devel/lib/deckland (rosrun deckland <name>).
function(deckland_add_node name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE deckland_ros)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# pad_detector: one class (PadDetector) for the node and the nodelet deckland/PadDetectorNodelet.
add_library(deckland_pad_detector STATIC src/pad_detector.cpp)
find_library(DECKLAND_IMAGE_TRANSPORT_LIB image_transport REQUIRED)  # libimage-transport-dev
target_link_libraries(deckland_pad_detector PUBLIC deckland_ros ${DECKLAND_IMAGE_TRANSPORT_LIB})
target_compile_options(deckland_pad_detector PRIVATE -Wall -Wextra)
deckland_add_node(pad_detector src/pad_detector_node.cpp)
target_link_libraries(pad_detector PRIVATE deckland_pad_detector)

# Nodelets: devel/lib/libdeckland_nodelets.so, declared in nodelet_plugins.xml (exported in
# package.xml), so `rosrun nodelet nodelet standalone deckland/PadDetectorNodelet` finds it.
#
# nodelet and pluginlib the catkin way (ROS Noetic's packages), unless pluginlib's CMake config is
# ament's: Debian's nodelet and pluginlib come with ament-based configs whose find_package() needs
# ament's Python modules in the interpreter CMake picks (and then fails the configure, past any
# QUIET), so there the few libraries and headers are found directly.
function(deckland_find_nodelet_catkin)
  set(_pluginlib_config "")
  foreach(_prefix ${CMAKE_PREFIX_PATH} ${CMAKE_SYSTEM_PREFIX_PATH})
    foreach(_dir share/pluginlib/cmake lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/pluginlib lib/cmake/pluginlib)
      if(NOT _pluginlib_config AND EXISTS ${_prefix}/${_dir}/pluginlibConfig.cmake)
        set(_pluginlib_config ${_prefix}/${_dir}/pluginlibConfig.cmake)
      endif()
    endforeach()
  endforeach()
  set(DECKLAND_NODELET_FOUND FALSE PARENT_SCOPE)
  if(NOT _pluginlib_config)
    return()
  endif()
  file(READ ${_pluginlib_config} _config)
  if(_config MATCHES "ament_cmake")
    return()
  endif()
  find_package(catkin QUIET COMPONENTS nodelet pluginlib)
  if(catkin_FOUND)
    set(DECKLAND_NODELET_FOUND TRUE PARENT_SCOPE)
    set(DECKLAND_NODELET_INCLUDE_DIRS ${catkin_INCLUDE_DIRS} PARENT_SCOPE)
    set(DECKLAND_NODELET_LIBRARIES ${catkin_LIBRARIES} PARENT_SCOPE)
  endif()
endfunction()
deckland_find_nodelet_catkin()
if(DECKLAND_NODELET_FOUND)
  message(STATUS "deckland: nodelet and pluginlib found with catkin")
else()
  message(STATUS "deckland: nodelet and pluginlib: Debian's layout")
  find_library(DECKLAND_NODELET_LIB nodeletlib)
  find_library(DECKLAND_CLASS_LOADER_LIB class_loader)
  find_library(DECKLAND_CONSOLE_BRIDGE_LIB console_bridge)
  # pluginlib's class_list_macros.hpp only (PLUGINLIB_EXPORT_CLASS is class_loader's registration).
  find_path(DECKLAND_PLUGINLIB_INCLUDE_DIR pluginlib/class_list_macros.hpp PATH_SUFFIXES pluginlib)
  find_path(DECKLAND_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
  foreach(_v DECKLAND_NODELET_LIB DECKLAND_CLASS_LOADER_LIB DECKLAND_CONSOLE_BRIDGE_LIB
             DECKLAND_PLUGINLIB_INCLUDE_DIR DECKLAND_CLASS_LOADER_INCLUDE_DIR)
    if(NOT ${_v})
      message(FATAL_ERROR "${_v} not found (Debian packages libnodeletlib-dev, pluginlib-dev, libclass-loader-dev)")
    endif()
  endforeach()
  set(DECKLAND_NODELET_INCLUDE_DIRS ${DECKLAND_PLUGINLIB_INCLUDE_DIR} ${DECKLAND_CLASS_LOADER_INCLUDE_DIR})
  # Debian's class_loader and pluginlib headers include rcpputils and rcutils, where installed.
  find_path(DECKLAND_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
  find_path(DECKLAND_RCUTILS_INCLUDE_DIR rcutils/shared_library.h PATH_SUFFIXES rcutils)
  foreach(_v DECKLAND_RCPPUTILS_INCLUDE_DIR DECKLAND_RCUTILS_INCLUDE_DIR)
    if(${_v})
      list(APPEND DECKLAND_NODELET_INCLUDE_DIRS ${${_v}})
    endif()
  endforeach()
  set(DECKLAND_NODELET_LIBRARIES ${DECKLAND_NODELET_LIB} ${DECKLAND_CLASS_LOADER_LIB}
                                 ${DECKLAND_CONSOLE_BRIDGE_LIB})
endif()
add_library(deckland_nodelets SHARED src/pad_detector_nodelet.cpp)
target_include_directories(deckland_nodelets SYSTEM PRIVATE ${DECKLAND_NODELET_INCLUDE_DIRS})
target_link_libraries(deckland_nodelets PRIVATE deckland_pad_detector ${DECKLAND_NODELET_LIBRARIES})
target_compile_options(deckland_nodelets PRIVATE -Wall -Wextra)
install(TARGETS deckland_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/ros)
deckland_add_node(range_filter src/range_filter_node.cpp)
# landing's side of MAVROS: setpoint_raw, the flight mode, the hand-back and the motor cut.
add_library(deckland_mavros_link STATIC src/mavros_link.cpp)
target_link_libraries(deckland_mavros_link PUBLIC deckland_ros)
target_compile_options(deckland_mavros_link PRIVATE -Wall -Wextra)
deckland_add_node(landing src/landing_node.cpp)
target_link_libraries(landing PRIVATE deckland_mavros_link)
deckland_add_node(sensor_mounts src/sensor_mounts_node.cpp)

if(DECKLAND_WITH_SIM)
  deckland_add_node(deck_sim src/deck_sim_node.cpp)
  target_sources(deck_sim PRIVATE src/sim_mavros.cpp)
  target_link_libraries(deck_sim PRIVATE deckland_sim_core)
  # The pilot at the ground station for deck_sim's MAVROS interface (sim.launch autopilot:=mavros).
  deckland_add_node(sim_ground_station src/sim_ground_station_node.cpp)
endif()
