<?xml version="1.0"?>
<package format="3">
  <name>mavros_msgs</name>
  <version>1.21.0</version>
  <description>
    A wire-compatible subset of MAVROS's mavros_msgs for robots without MAVROS: State,
    PositionTarget, LandingTarget and the services SetMode, CommandBool and CommandLong, with the
    same fields, constants and MD5 sums as mavros_msgs 1.21.0, so that deckland's nodes talk to a
    running MAVROS. deckland builds it only when the real mavros_msgs is not found; where MAVROS
    is installed, its package is used instead.
  </description>
  <maintainer email="deckland@example.org">deckland developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
