# The package's own messages (included before catkin_package(), as catkin requires).
add_message_files(DIRECTORY msg FILES RelativeHeight.msg LandingStatus.msg PadDetection.msg)
generate_messages(DEPENDENCIES std_msgs)

# mavros_msgs, the messages and services of the autopilot through MAVROS (State, PositionTarget,
# LandingTarget, SetMode, CommandBool, CommandLong): MAVROS's own package where it is found
# (installed, or in the same workspace), otherwise the wire-compatible subset of ros/mavros_msgs,
# built here as a catkin package of its own. Either way the nodes include
# "mavros_msgs/PositionTarget.h" etc. and depend on the target mavros_msgs_generate_messages_cpp
# (a real one for ours or a workspace's, an empty one from an installed mavros_msgsConfig.cmake).
set(_deckland_own_mavros_msgs ${CMAKE_CURRENT_SOURCE_DIR}/ros/mavros_msgs)
set(_deckland_ignore_prefix_path ${CMAKE_IGNORE_PREFIX_PATH})
if("${mavros_msgs_SOURCE_DIR}" STREQUAL "${_deckland_own_mavros_msgs}")
  # An earlier configure of this tree built ours: its config in our devel space is not MAVROS's.
  unset(mavros_msgs_DIR CACHE)
  list(APPEND CMAKE_IGNORE_PREFIX_PATH ${CATKIN_DEVEL_PREFIX})
endif()
find_package(mavros_msgs QUIET)
set(CMAKE_IGNORE_PREFIX_PATH ${_deckland_ignore_prefix_path})
if(mavros_msgs_FOUND)
  message(STATUS "deckland: mavros_msgs ${mavros_msgs_VERSION} from ${mavros_msgs_DIR}")
  set(DECKLAND_MAVROS_MSGS_INCLUDE_DIRS ${mavros_msgs_INCLUDE_DIRS})
  set(DECKLAND_OWN_MAVROS_MSGS OFF)
else()
  message(STATUS "deckland: mavros_msgs not found: building the wire-compatible subset of ros/mavros_msgs")
  add_subdirectory(ros/mavros_msgs)
  set(DECKLAND_MAVROS_MSGS_INCLUDE_DIRS ${CATKIN_DEVEL_PREFIX}/include)
  set(DECKLAND_OWN_MAVROS_MSGS ON)
endif()
