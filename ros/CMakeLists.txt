# ROS 1 nodes: thin wrappers that convert messages, call libdeckland and publish.
# deckland_ros: the conversions (one file of free functions) shared by every node.
add_library(deckland_ros STATIC src/conversions.cpp)
target_include_directories(deckland_ros PUBLIC include ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(deckland_ros PUBLIC deckland::deckland ${catkin_LIBRARIES})
target_compile_options(deckland_ros PRIVATE -Wall -Wextra)
add_dependencies(deckland_ros ${PROJECT_NAME}_generate_messages_cpp)
target_sources(deckland_ros PRIVATE src/node_util.cpp)

# deckland_add_node(name source): a node in devel/lib/deckland (rosrun deckland <name>).
function(deckland_add_node name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE deckland_ros)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

deckland_add_node(pad_detector src/pad_detector_node.cpp)
deckland_add_node(range_filter src/range_filter_node.cpp)
deckland_add_node(landing src/landing_node.cpp)
deckland_add_node(sensor_mounts src/sensor_mounts_node.cpp)

if(DECKLAND_WITH_SIM)
  deckland_add_node(deck_sim src/deck_sim_node.cpp)
  target_link_libraries(deck_sim PRIVATE deckland_sim_core)
endif()
