<?xml version="1.0"?>
<!-- The whole closed loop in simulation: deck_sim (Bullet deck and quad, OSMesa camera,
     rangefinder, autopilot model) flies the same on-board nodes as robot.launch, on sim time.
       roslaunch deckland sim.launch                      # paper.yaml, headless
       roslaunch deckland sim.launch scenario:=$(rospack find deckland)/config/scenarios/rough.yaml rviz:=true
       roslaunch deckland sim.launch autopilot:=mavros    # through MAVROS's interface, robot.launch's wiring
     The launch ends when the episode does (landed, crashed, time limit); the outcome, trajectory,
     plots and camera frames go to out_dir.
     autopilot:=mavros: deck_sim speaks MAVROS's interface (mavros/state, setpoint_raw/local,
     set_mode, cmd/arming, cmd/command, local_position/odom, imu/data) with PX4's flight modes
     modelled; the on-board nodes run from robot.launch (namespace deckland) with its remaps, and
     sim_ground_station arms and switches to OFFBOARD as a pilot would. -->
<launch>
  <arg name="scenario" default="$(find deckland)/config/scenarios/paper.yaml"/>
  <arg name="seed" default="-1"/>           <!-- -1: the scenario's own seed -->
  <arg name="headless" default="true"/>     <!-- false: also show the debug image -->
  <arg name="rviz" default="false"/>
  <arg name="speed" default="0"/>           <!-- 0: as fast as the nodes keep up; 1: real time -->
  <arg name="step_timeout" default="1.0"/>  <!-- wall s deck_sim waits for the nodes at a step -->
  <arg name="out_dir" default="$(env PWD)/deckland_sim_out"/>
  <arg name="plots" default="true"/>
  <arg name="mission" default="$(find deckland)/config/land.mission"/>
  <arg name="pad" default="$(find deckland)/config/pad.yaml"/>
  <arg name="nodelet" default="false"/>     <!-- true: pad_detector as a nodelet in its own manager -->
  <arg name="landing_config" default="$(find deckland)/config/landing.yaml"/>
  <arg name="autopilot" default="direct"/>  <!-- direct, or mavros (MAVROS's interface) -->
  <!-- autopilot:=mavros: the ground station's scripted takeover (none unless takeover_state is
       given): when deckland/state first reports takeover_state, takeover_mode for takeover_s -->
  <arg name="takeover_state" default=""/>
  <arg name="takeover_mode" default="POSCTL"/>
  <arg name="takeover_s" default="2.0"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="deckland" type="deck_sim" name="deck_sim" required="true" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="step_timeout_s" value="$(arg step_timeout)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="plots" value="$(arg plots)"/>
    <param name="autopilot" value="$(arg autopilot)"/>
    <!-- through MAVROS the on-board nodes are robot.launch's, in /deckland -->
    <remap if="$(eval autopilot == 'mavros')" from="state" to="/deckland/state"/>
    <remap if="$(eval autopilot == 'mavros')" from="pad_detection" to="/deckland/pad_detection"/>
    <remap if="$(eval autopilot == 'mavros')" from="relative_height" to="/deckland/relative_height"/>
  </node>

  <include unless="$(eval autopilot == 'mavros')" file="$(find deckland)/launch/onboard.launch">
    <arg name="pad" value="$(arg pad)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="landing_config" value="$(arg landing_config)"/>
    <arg name="trigger" value="odometry"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
  </include>

  <group if="$(eval autopilot == 'mavros')">
    <!-- exactly the robot's wiring: MAVROS's names are robot.launch's defaults; the sensors are
         deck_sim's -->
    <include file="$(find deckland)/launch/robot.launch">
      <arg name="image" value="/image"/>
      <arg name="camera_info" value="/camera_info"/>
      <arg name="range" value="/range"/>
      <arg name="approximate_pad" value="/approximate_pad"/>
      <arg name="thrust" value="/thrust"/>
      <arg name="pad" value="$(arg pad)"/>
      <arg name="mission" value="$(arg mission)"/>
      <arg name="landing_config" value="$(arg landing_config)"/>
      <arg name="trigger" value="odometry"/>
      <arg name="nodelet" value="$(arg nodelet)"/>
      <!-- the simulated PX4 stops its motors through the disarm command, as a real one would -->
      <arg name="motor_cut_action" value="disarm"/>
      <arg name="publish_tf" value="true"/>
    </include>
    <node pkg="deckland" type="sim_ground_station" name="sim_ground_station" output="screen">
      <param name="takeover_state" value="$(arg takeover_state)"/>
      <param name="takeover_mode" value="$(arg takeover_mode)"/>
      <param name="takeover_s" value="$(arg takeover_s)"/>
    </node>
  </group>

  <node if="$(eval not headless)" pkg="image_view" type="image_view" name="debug_view">
    <remap from="image" to="debug_image"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find deckland)/config/deckland.rviz"/>
</launch>
