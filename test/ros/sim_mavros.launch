<?xml version="1.0"?>
<!-- sim.launch through MAVROS's interface (autopilot:=mavros), for test/ros/sim_mavros.sh. -->
<launch>
  <arg name="out_dir"/>
  <arg name="scenario" default="$(find deckland)/config/scenarios/paper.yaml"/>
  <arg name="landing_config" default="$(find deckland)/config/landing.yaml"/>
  <arg name="takeover_state" default=""/>
  <arg name="takeover_s" default="2.0"/>
  <include file="$(find deckland)/launch/sim.launch">
    <arg name="autopilot" value="mavros"/>
    <arg name="out_dir" value="$(arg out_dir)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="landing_config" value="$(arg landing_config)"/>
    <arg name="takeover_state" value="$(arg takeover_state)"/>
    <arg name="takeover_s" value="$(arg takeover_s)"/>
    <!-- lockstep: a loaded machine makes a step slower, not late -->
    <arg name="step_timeout" value="10.0"/>
    <arg name="plots" value="false"/>
  </include>
</launch>
