<?xml version="1.0"?>
<!-- deckland on a real quad, next to a camera driver, a rangefinder driver and MAVROS (PX4).
     roslaunch deckland robot.launch image:=/camera/image_raw camera_info:=/camera/camera_info
     See docs/ros.md for offboard mode, the setpoint stream and the motor cut. -->
<launch>
  <arg name="image" default="/camera/image_raw"/>
  <arg name="camera_info" default="/camera/camera_info"/>
  <arg name="range" default="/rangefinder/range"/>
  <arg name="odometry" default="/mavros/local_position/odom"/>
  <arg name="setpoint" default="/mavros/setpoint_position/local"/>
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

  <group ns="deckland">
    <remap from="image" to="$(arg image)"/>
    <remap from="camera_info" to="$(arg camera_info)"/>
    <remap from="range" to="$(arg range)"/>
    <remap from="odometry" to="$(arg odometry)"/>
    <remap from="setpoint" to="$(arg setpoint)"/>
    <remap from="approximate_pad" to="$(arg approximate_pad)"/>
    <remap from="imu" to="$(arg imu)"/>
    <remap from="thrust" to="$(arg thrust)"/>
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
    </include>
  </group>
</launch>
