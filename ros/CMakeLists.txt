# ROS 1 nodes: thin wrappers that convert messages, call libdeckland and publish.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
