<?xml version="1.0"?>
<!-- The whole closed loop in simulation: deck_sim (Bullet deck and quad, OSMesa camera,
     rangefinder, autopilot model) flies the same on-board nodes as robot.launch, on sim time.
       roslaunch deckland sim.launch                      # paper.yaml, headless
       roslaunch deckland sim.launch scenario:=$(rospack find deckland)/config/scenarios/rough.yaml rviz:=true
     The launch ends when the episode does (landed, crashed, time limit); the outcome, trajectory,
     plots and camera frames go to out_dir. -->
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

  <param name="/use_sim_time" value="true"/>

  <node pkg="deckland" type="deck_sim" name="deck_sim" required="true" output="screen">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="step_timeout_s" value="$(arg step_timeout)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="plots" value="$(arg plots)"/>
  </node>

  <include file="$(find deckland)/launch/onboard.launch">
    <arg name="pad" value="$(arg pad)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="trigger" value="odometry"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
  </include>

  <node if="$(eval not headless)" pkg="image_view" type="image_view" name="debug_view">
    <remap from="image" to="debug_image"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find deckland)/config/deckland.rviz"/>
</launch>
