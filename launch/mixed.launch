<!-- A mixed run (issue 18): the scenario's real robots through the testbed chain
     (launch/testbed.launch: overhead camera -> localiser -> robot_<id>/pose), beside the
     robots it marks `virtual: true`, which a sim_node (sim_virtual) simulates, publishing
     their robot_<id>/pose, base_link tf and ground_truth directly (no camera). Planner,
     followers, safety monitor, recorder and rmse_report treat both kinds alike: the same
     topics and frames.
       roslaunch mvpc_testbed mixed.launch scenario:=FILE [cameras:=FILE] [device:=/dev/video0]
                 [mode:=centralised|distributed] [record:=true] [auto_start:=false]
                 [stand_in:=false] [rviz:=true] [visualiser:=true] [diagnostics:=true]
     Time: real robots can be neither sped up nor driven by a simulated clock, so a mixed run
     keeps wall time at rate 1: /use_sim_time false, no /clock. rate:=R with R != 1, or
     use_sim_time:=true, are refused by the sim_nodes with a message (run_clock.h), which
     ends the launch.
     stand_in:=true runs without hardware: a second sim_node (sim_real) simulates the real
     robots and renders the synthetic cameras of `cameras` from them, which the localiser
     reads in place of camera.launch's device (mixed_five_robots.test). The two simulators
     are separate processes; each publishes only its own robots' ground truth. -->
<launch>
  <arg name="scenario"/>
  <arg name="mode" default="centralised"/>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="device" default="0"/>
  <arg name="record" default="false"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="auto_start" default="false"/>
  <arg name="stand_in" default="false"/>
  <arg name="sim_settings" default="$(find mvpc_testbed)/config/sim.yaml"/>
  <arg name="planner_settings" default="$(find mvpc_testbed)/config/planner.yaml"/>
  <arg name="follower_settings" default="$(find mvpc_testbed)/config/follower.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="visualiser" default="false"/>
  <arg name="diagnostics" default="true"/>
  <!-- Only to be refused when changed: a mixed run keeps wall time at rate 1. -->
  <arg name="rate" default="1.0"/>
  <arg name="use_sim_time" default="false"/>

  <param name="use_sim_time" value="$(arg use_sim_time)"/>

  <include file="$(find mvpc_testbed)/launch/testbed.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="device" value="$(arg device)"/>
    <arg name="hardware_camera" value="$(eval not stand_in)"/>
    <arg name="auto_start" value="$(arg auto_start)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag_dir" value="$(arg bag_dir)"/>
    <arg name="planner_settings" value="$(arg planner_settings)"/>
    <arg name="follower_settings" value="$(arg follower_settings)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="visualiser" value="$(arg visualiser)"/>
    <arg name="diagnostics" value="$(arg diagnostics)"/>
  </include>

  <node pkg="mvpc_testbed" type="sim_node" name="sim_virtual" required="true" output="screen">
    <rosparam file="$(arg sim_settings)" command="load"/>
    <param name="robots" value="virtual"/>
    <param name="rate" value="$(arg rate)"/>
  </node>

  <node if="$(arg stand_in)" pkg="mvpc_testbed" type="sim_node" name="sim_real" required="true"
        output="screen">
    <rosparam file="$(arg sim_settings)" command="load"/>
    <param name="robots" value="real"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="cameras_file" value="$(arg cameras)"/>
    <param name="publish_pose" value="false"/>
  </node>
</launch>
