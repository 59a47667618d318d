<?xml version="1.0"?>
<package format="3">
  <name>deckland</name>
  <version>0.1.0</version>
  <description>
    Autonomous landing of a multirotor on the moving, wave-driven deck of a surface vessel with
    on-board sensing only (downward camera with AprilTag pad, ultrasonic rangefinder, autopilot
    state): a ROS-free C++ library, ROS 1 nodes, and a Bullet/OSMesa simulator.
  </description>
  <maintainer email="deckland@example.org">deckland developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>tf2_eigen</depend>
  <depend>diagnostic_updater</depend>
  <depend>message_filters</depend>
  <depend>image_transport</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>visualization_msgs</depend>
  <!-- MAVROS's mavros_msgs where installed; otherwise deckland builds the wire-compatible subset
       of ros/mavros_msgs (same name, same MD5 sums) itself. -->
  <depend>mavros_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- rosdep keys (rosdistro's rosdep/base.yaml and python.yaml, or ROS packages) -->
  <depend>visp</depend>
  <depend>apriltag</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>libpng-dev</depend>
  <build_depend>cli11</build_depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <!-- the simulator only (-DDECKLAND_WITH_SIM=OFF builds without them) -->
  <depend>bullet</depend>
  <depend>libosmesa6-dev</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/ros/nodelet_plugins.xml"/>
  </export>

</package>
