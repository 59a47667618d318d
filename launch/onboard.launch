<?xml version="1.0"?>
<!-- The on-board nodes of deckland, shared by robot.launch and sim.launch:
     pad_detector (camera -> pad_pose, tf camera_optical -> pad), range_filter (range ->
     relative_height), landing (mission + state machine -> setpoint, motor_cut, state), and the
     sensors' static mounting on base_link. Topics are relative: remap them in the including file. -->
<launch>
  <arg name="pad" default="$(find deckland)/config/pad.yaml"/>
  <arg name="mission" default="$(find deckland)/config/land.mission"/>
  <arg name="landing_config" default="$(find deckland)/config/landing.yaml"/>
  <arg name="perception_config" default="$(find deckland)/config/perception.yaml"/>
  <arg name="mounts" default="$(find deckland)/config/mounts.yaml"/>
  <arg name="world_frame" default="map"/>
  <arg name="base_frame" default="base_link"/>
  <arg name="required" default="false"/>
  <!-- landing's control step: "timer" at its rate (robot), or one per odometry message (lockstep
       with deck_sim) -->
  <arg name="trigger" default="timer"/>
  <!-- pad_detector as a node (false) or as the nodelet deckland/PadDetectorNodelet (true), loaded
       into `manager`: give the camera driver's nodelet manager for zero-copy images, or leave it
       empty to start one (deckland_manager) -->
  <arg name="nodelet" default="false"/>
  <arg name="manager" default=""/>
  <!-- the autopilot interface of landing: "direct" (setpoint, setpoint_velocity, motor_cut) or
       "mavros" (also setpoint_raw, mavros_state, set_mode, cmd/command: see docs/ros.md) -->
  <arg name="autopilot" default="direct"/>
  <!-- landing publishes tf world_frame -> base_frame from its odometry (where nothing else does,
       e.g. MAVROS with local_position/tf/send false) -->
  <arg name="publish_tf" default="false"/>
  <!-- landing's ~motor_cut_action ("": the node's default; "disarm": cmd/command on the deck) -->
  <arg name="motor_cut_action" default=""/>
  <!-- landing's ~setpoint_output with MAVROS: "raw" (setpoint_raw carries the feed-forward) or
       "position" (setpoint only: the node warns that the feed-forward is lost) -->
  <arg name="setpoint_output" default="raw"/>
  <!-- landing also publishes the pad's pose in the world on landing_target (for PX4's precland) -->
  <arg name="landing_target" default="false"/>

  <node pkg="deckland" type="sensor_mounts" name="sensor_mounts" required="$(arg required)">
    <rosparam command="load" file="$(arg mounts)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
  </node>

  <node unless="$(arg nodelet)" pkg="deckland" type="pad_detector" name="pad_detector"
        required="$(arg required)">
    <param name="pad" value="$(arg pad)"/>
    <param name="perception_config" value="$(arg perception_config)"/>
  </node>
  <arg name="manager_used" value="$(eval manager if manager else 'deckland_manager')"/>
  <group if="$(arg nodelet)">
    <node if="$(eval manager == '')" pkg="nodelet" type="nodelet" name="deckland_manager"
          args="manager" required="$(arg required)"/>
    <node pkg="nodelet" type="nodelet" name="pad_detector" required="$(arg required)"
          args="load deckland/PadDetectorNodelet $(arg manager_used)">
      <param name="pad" value="$(arg pad)"/>
      <param name="perception_config" value="$(arg perception_config)"/>
    </node>
  </group>

  <node pkg="deckland" type="range_filter" name="range_filter" required="$(arg required)">
    <param name="landing_config" value="$(arg landing_config)"/>
  </node>

  <node pkg="deckland" type="landing" name="landing" required="$(arg required)">
    <param name="landing_config" value="$(arg landing_config)"/>
    <param name="mission" value="$(arg mission)"/>
    <param name="trigger" value="$(arg trigger)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="autopilot" value="$(arg autopilot)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="setpoint_output" value="$(arg setpoint_output)"/>
    <param name="landing_target" value="$(arg landing_target)"/>
    <param if="$(eval motor_cut_action != '')" name="motor_cut_action"
           value="$(arg motor_cut_action)"/>
  </node>
</launch>
