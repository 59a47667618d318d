# ROS 1 nodes: thin wrappers that convert messages, call libdeckland and publish.
# deckland_ros: the conversions (one file of free functions) shared by every node.
add_library(deckland_ros STATIC src/conversions.cpp)
target_include_directories(deckland_ros PUBLIC include ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(deckland_ros PUBLIC deckland::deckland ${catkin_LIBRARIES})
target_compile_options(deckland_ros PRIVATE -Wall -Wextra)
add_dependencies(deckland_ros ${PROJECT_NAME}_generate_messages_cpp)
target_sources(deckland_ros PRIVATE src/node_util.cpp src/sensor_conversions.cpp)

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
# Debian's nodelet and pluginlib come with ament-based CMake configs whose find_package() needs
# ament's Python modules, so the few libraries and headers are found directly.
find_library(DECKLAND_NODELET_LIB nodeletlib)
find_library(DECKLAND_CLASS_LOADER_LIB class_loader)
find_library(DECKLAND_CONSOLE_BRIDGE_LIB console_bridge)
# pluginlib's class_list_macros.hpp only (PLUGINLIB_EXPORT_CLASS is class_loader's registration).
find_path(DECKLAND_PLUGINLIB_INCLUDE_DIR pluginlib/class_list_macros.hpp PATH_SUFFIXES pluginlib)
find_path(DECKLAND_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(DECKLAND_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(DECKLAND_RCUTILS_INCLUDE_DIR rcutils/shared_library.h PATH_SUFFIXES rcutils)
foreach(_v DECKLAND_NODELET_LIB DECKLAND_CLASS_LOADER_LIB DECKLAND_CONSOLE_BRIDGE_LIB
           DECKLAND_PLUGINLIB_INCLUDE_DIR DECKLAND_CLASS_LOADER_INCLUDE_DIR
           DECKLAND_RCPPUTILS_INCLUDE_DIR DECKLAND_RCUTILS_INCLUDE_DIR)
  if(NOT ${_v})
    message(FATAL_ERROR "${_v} not found (Debian packages libnodeletlib-dev, pluginlib-dev, libclass-loader-dev)")
  endif()
endforeach()
add_library(deckland_nodelets SHARED src/pad_detector_nodelet.cpp)
target_include_directories(deckland_nodelets SYSTEM PRIVATE ${DECKLAND_PLUGINLIB_INCLUDE_DIR}
                           ${DECKLAND_CLASS_LOADER_INCLUDE_DIR} ${DECKLAND_RCPPUTILS_INCLUDE_DIR}
                           ${DECKLAND_RCUTILS_INCLUDE_DIR})
target_link_libraries(deckland_nodelets PRIVATE deckland_pad_detector ${DECKLAND_NODELET_LIB}
                      ${DECKLAND_CLASS_LOADER_LIB} ${DECKLAND_CONSOLE_BRIDGE_LIB})
target_compile_options(deckland_nodelets PRIVATE -Wall -Wextra)
install(TARGETS deckland_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/ros)
deckland_add_node(range_filter src/range_filter_node.cpp)
deckland_add_node(landing src/landing_node.cpp)
deckland_add_node(sensor_mounts src/sensor_mounts_node.cpp)

if(DECKLAND_WITH_SIM)
  deckland_add_node(deck_sim src/deck_sim_node.cpp)
  target_link_libraries(deck_sim PRIVATE deckland_sim_core)
endif()
