<?xml version="1.0"?>
<!-- deckland on a real quad, next to a camera driver, a rangefinder driver and MAVROS (PX4).
     roslaunch deckland robot.launch image:=/camera/image_raw camera_info:=/camera/camera_info
     See docs/ros.md for offboard mode, the setpoint stream and the motor cut. sim.launch
     autopilot:=mavros runs this same file against deck_sim's MAVROS interface. -->
<launch>
  <arg name="image" default="/camera/image_raw"/>
  <arg name="camera_info" default="/camera/camera_info"/>
  <arg name="range" default="/rangefinder/range"/>
  <arg name="odometry" default="/mavros/local_position/odom"/>
  <!-- with MAVROS, which setpoint goes to the autopilot: "raw" (setpoint_raw: position, velocity
       feed-forward and yaw to /mavros/setpoint_raw/local) or "position" (setpoint to
       /mavros/setpoint_position/local: the feed-forward is lost, and the node warns) -->
  <arg name="setpoint_output" default="raw"/>
  <!-- true: the pad's pose also goes to /mavros/landing_target/pose (LANDING_TARGET), so that PX4's
       precision landing can land on deckland's perception (docs/ros.md) -->
  <arg name="landing_target" default="false"/>
  <arg name="setpoint" default="$(eval '/mavros/setpoint_position/local' if setpoint_output == 'position' else 'setpoint')"/>
  <!-- the autopilot interface: "mavros" (setpoint_raw, state, set_mode, the disarm command) or
       "direct" (setpoint, setpoint_velocity and motor_cut only) -->
  <arg name="autopilot" default="mavros"/>
  <arg name="setpoint_raw" default="$(eval '/mavros/setpoint_raw/local' if setpoint_output == 'raw' else 'setpoint_raw')"/>
  <arg name="mavros_state" default="/mavros/state"/>
  <arg name="set_mode" default="/mavros/set_mode"/>
  <arg name="cmd_arming" default="/mavros/cmd/arming"/>
  <arg name="cmd_command" default="/mavros/cmd/command"/>
  <!-- the motor cut through the autopilot: none (the motor_cut topic only: the node says so),
       disarm (cmd/command, forced, only when the landing conditions hold) or land_mode (AUTO.LAND) -->
  <arg name="motor_cut_action" default="none"/>
  <!-- landing publishes tf map -> base_link from the odometry, for rviz (MAVROS's px4 config sends
       none); the on-board nodes do not need it -->
  <arg name="publish_tf" default="false"/>
  <arg name="approximate_pad" default="/vessel/pad_position"/>
  <!-- touchdown confirmation (landing.touchdown_confirmation: multi_sensor): the autopilot's IMU
       (sensor_msgs/Imu, specific force in base_link) and its collective thrust relative to hover
       (geometry_msgs/Vector3Stamped, vector.z; from MAVROS, see docs/guidance.md) -->
  <arg name="imu" default="/mavros/imu/data"/>
  <arg name="thrust" default="/deckland/thrust"/>
  <arg name="pad" default="$(find deckland)/config/pad_real.yaml"/>
  <arg name="mission" default="$(find deckland)/config/land.mission"/>
  <arg name="landing_config" default="$(find deckland)/config/landing.yaml"/>
  <arg name="perception_config" default="$(find deckland)/config/perception.yaml"/>
  <arg name="mounts" default="$(find deckland)/config/mounts.yaml"/>
  <arg name="world_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <!-- pad_detector as a nodelet in `manager` (e.g. the camera driver's, for zero-copy images) -->
  <arg name="nodelet" default="false"/>
  <arg name="manager" default=""/>
  <!-- landing's step: "timer" (robot), or one per odometry message (lockstep with deck_sim) -->
  <arg name="trigger" default="timer"/>
  <arg name="required" default="false"/>

  <group ns="deckland">
    <remap from="image" to="$(arg image)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <remap from="range" to="$(arg range)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="setpoint" to="$(arg setpoint)"/>
    <remap from="approximate_pad" to="$(arg approximate_pad)"/>
    <remap from="imu" to="$(arg imu)"/>
    <remap from="thrust" to="$(arg thrust)"/>
    <remap from="setpoint_raw" to="$(arg setpoint_raw)"/>
    <remap from="landing_target" to="/mavros/landing_target/pose"/>
    <remap from="mavros_state" to="$(arg mavros_state)"/>
    <remap from="set_mode" to="$(arg set_mode)"/>
    <remap from="cmd/arming" to="$(arg cmd_arming)"/>
    <remap from="cmd/command" to="$(arg cmd_command)"/>
    <include file="$(find deckland)/launch/onboard.launch">
      <arg name="pad" value="$(arg pad)"/>
      <arg name="mission" value="$(arg mission)"/>
      <arg name="landing_config" value="$(arg landing_config)"/>
      <arg name="perception_config" value="$(arg perception_config)"/>
      <arg name="mounts" value="$(arg mounts)"/>
      <arg name="world_frame" value="$(arg world_frame)"/>
      <arg name="base_frame" value="$(arg base_frame)"/>
      <arg name="nodelet" value="$(arg nodelet)"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="trigger" value="$(arg trigger)"/>
      <arg name="required" value="$(arg required)"/>
      <arg name="autopilot" value="$(arg autopilot)"/>
      <arg name="publish_tf" value="$(arg publish_tf)"/>
      <arg name="motor_cut_action" value="$(eval motor_cut_action if autopilot == 'mavros' else '')"/>
      <arg name="setpoint_output" value="$(arg setpoint_output)"/>
      <arg name="landing_target" value="$(arg landing_target)"/>
    </include>
  </group>
</launch>
