# ROS 1 nodes: thin wrappers that convert messages, call libdeckland and publish.
# deckland_ros: the conversions (one file of free functions) shared by every node.
add_library(deckland_ros STATIC src/conversions.cpp)
target_include_directories(deckland_ros PUBLIC include ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(deckland_ros PUBLIC deckland::deckland ${catkin_LIBRARIES})
target_compile_options(deckland_ros PRIVATE -Wall -Wextra)
add_dependencies(deckland_ros ${PROJECT_NAME}_generate_messages_cpp)
