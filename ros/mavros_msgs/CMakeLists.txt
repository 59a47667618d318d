# mavros_msgs, the wire-compatible subset (package.xml). deckland adds this directory only when
# find_package(mavros_msgs) finds no real one; it can also be built on its own in a workspace.
cmake_minimum_required(VERSION 3.16)
project(mavros_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

add_message_files(DIRECTORY msg FILES State.msg PositionTarget.msg LandingTarget.msg)
add_service_files(DIRECTORY srv FILES SetMode.srv CommandBool.srv CommandLong.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
