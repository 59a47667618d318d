<?xml version="1.0"?>
<!-- The main job under test: sim.launch, plus a probe of the topics' rates. -->
<launch>
  <arg name="out_dir"/>
  <arg name="nodelet" default="false"/>
  <include file="$(find deckland)/launch/sim.launch">
    <arg name="out_dir" value="$(arg out_dir)"/>
    <arg name="nodelet" value="$(arg nodelet)"/>
    <!-- lockstep: a loaded machine makes a step slower, not late -->
    <arg name="step_timeout" value="10.0"/>
    <arg name="plots" value="false"/>
  </include>
  <node pkg="deckland" type="rate_probe.py" name="rate_probe" launch-prefix="/usr/bin/python3">
    <param name="out" value="$(arg out_dir)/rates.json"/>
  </node>
</launch>
