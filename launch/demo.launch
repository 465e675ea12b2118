<!-- The headless demo (scripts/testbed demo, and closed-loop): sim.launch plus a monitor
     that prints the per-robot arrival and tracking error and the run's minimum pairwise
     distance, then ends the launch (with an error once sim_time_limit s have passed since
     the run's epoch). -->
<launch>
  <arg name="scenario" default="$(find mvpc_testbed)/config/scenarios/five_robots.yaml"/>
  <arg name="mode" default="centralised"/>
  <arg name="rate" default="1.0"/>
  <arg name="localiser" default="false"/>
  <arg name="record" default="false"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="sim_time_limit" default="300"/>
  <include file="$(find mvpc_testbed)/launch/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="localiser" value="$(arg localiser)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag_dir" value="$(arg bag_dir)"/>
  </include>
  <node pkg="mvpc_testbed" type="run_monitor_node" name="run_monitor" required="true"
        output="screen">
    <param name="sim_time_limit" value="$(arg sim_time_limit)"/>
  </node>
</launch>
