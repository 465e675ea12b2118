<!-- The whole loop on simulated truth, for any scenario file:
       roslaunch mvpc_testbed sim.launch scenario:=/path/to/scenario.yaml
                 mode:=centralised|distributed rate:=1.0 record:=false localiser:=false
                 diagnostics:=true
     sim_node (robots, /clock) -> pose -> planner_node(s) -> plan -> follower_node per
     robot -> cmd_vel -> sim_node. The run starts as soon as every robot is at its start.
     localiser:=true closes the loop through the cameras instead of the simulator's truth:
     sim_node renders the cameras of `cameras` -> localiser_node -> robot_<id>/pose. Every
     robot is simulated alike here, a robot marked `virtual` too (its tag is rendered and
     localised); virtual robots beside real ones: launch/mixed.launch.
     nodelets:=true (with localiser:=true) runs the simulator and the localiser as nodelets
     in one manager, `sim_manager`: the frames pass as pointers, not serialised.
     Fault injection (the fault_*.test rostests): planner_respawn:=true restarts a planner
     that dies (it resumes the run) instead of ending the launch; link_relays:=true routes
     every plan and cmd_vel through link_relay_node, degraded on /sim/links_degraded.
     rviz:=true opens rviz on the run (launch/visualiser.launch); visualiser:=true only
     publishes its markers, for an rviz elsewhere or a test. -->
<launch>
  <arg name="scenario" default="$(find mvpc_testbed)/config/scenarios/five_robots.yaml"/>
  <arg name="mode" default="centralised"/>
  <arg name="rate" default="1.0"/>
  <arg name="record" default="false"/>
  <arg name="sim_settings" default="$(find mvpc_testbed)/config/sim.yaml"/>
  <arg name="follower_settings" default="$(find mvpc_testbed)/config/follower.yaml"/>
  <arg name="planner_settings" default="$(find mvpc_testbed)/config/planner.yaml"/>
  <arg name="round" default=""/>  <!-- the round planner; empty: planner_settings' -->
  <!-- s without a pose before a robot drops out; empty: planner_settings' -->
  <arg name="drop_timeout" default=""/>
  <arg name="localiser" default="false"/>
  <arg name="nodelets" default="false"/>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="localiser_settings" default="$(find mvpc_testbed)/config/localiser.yaml"/>
  <arg name="planner_respawn" default="false"/>
  <arg name="link_relays" default="false"/>
  <arg name="rviz" default="false"/>
  <arg name="visualiser" default="false"/>

  <param name="use_sim_time" value="true"/>
  <param name="scenario_file" value="$(arg scenario)"/>

  <!-- The manager is not niced as localiser_node is: the simulator, the clock source,
       runs in it too. -->
  <arg name="in_manager" value="$(eval localiser and nodelets)"/>
  <node if="$(arg in_manager)" pkg="nodelet" type="nodelet" name="sim_manager" args="manager"
        required="true" output="screen"/>
  <node pkg="$(eval 'nodelet' if in_manager else 'mvpc_testbed')"
        type="$(eval 'nodelet' if in_manager else 'sim_node')"
        args="$(eval 'load mvpc_testbed/SimNodelet sim_manager' if in_manager else '')"
        name="sim" required="true" output="screen">
    <rosparam file="$(arg sim_settings)" command="load"/>
    <param name="rate" value="$(arg rate)"/>
    <param if="$(arg localiser)" name="cameras_file" value="$(arg cameras)"/>
    <param if="$(arg localiser)" name="publish_pose" value="false"/>
  </node>

  <!-- Niced: on one PC the localiser's full-frame scans must not starve the followers'
       control loop (a stop due at the pose timeout was 50 ms late without it). -->
  <node if="$(arg localiser)" pkg="$(eval 'nodelet' if in_manager else 'mvpc_testbed')"
        type="$(eval 'nodelet' if in_manager else 'localiser_node')"
        args="$(eval 'load mvpc_testbed/LocaliserNodelet sim_manager' if in_manager else '')"
        name="localiser" required="true" output="screen"
        launch-prefix="$(eval '' if in_manager else 'nice -n 5')">
    <param name="settings_file" value="$(arg localiser_settings)"/>
    <param name="cameras_file" value="$(arg cameras)"/>
    <param name="robots" value="all"/>  <!-- every robot is simulated, virtual or not -->
  </node>

  <node if="$(eval mode == 'centralised')" pkg="mvpc_testbed" type="planner_node"
        name="planner" required="$(eval not planner_respawn)" respawn="$(arg planner_respawn)"
        respawn_delay="5" output="screen">
    <rosparam file="$(arg planner_settings)" command="load"/>
    <param name="mode" value="centralised"/>
    <param if="$(eval round != '')" name="round" value="$(arg round)"/>
    <param if="$(eval drop_timeout != '')" name="drop_timeout" value="$(arg drop_timeout)"/>
    <param name="auto_start" value="true"/>
  </node>
  <node pkg="mvpc_testbed" type="safety_monitor_node" name="safety_monitor" output="screen"/>

  <node pkg="mvpc_testbed" type="spawn_robot_nodes" name="robots" required="true"
        output="screen">
    <param name="follower_settings" value="$(arg follower_settings)"/>
    <param name="planner_settings" value="$(arg planner_settings)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="planner_auto_start" value="true"/>
    <param name="link_relays" value="$(arg link_relays)"/>
    <param name="planner_respawn" value="$(arg planner_respawn)"/>
    <param if="$(eval drop_timeout != '')" name="planner_drop_timeout" value="$(arg drop_timeout)"/>
  </node>

  <include if="$(eval visualiser or rviz)" file="$(find mvpc_testbed)/launch/visualiser.launch">
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <!-- Every node's /diagnostics, grouped on /diagnostics_agg. -->
  <arg name="diagnostics" default="true"/>
  <include if="$(arg diagnostics)" file="$(find mvpc_testbed)/launch/diagnostics.launch">
    <arg name="localisation" value="$(arg localiser)"/>
    <arg name="visualisation" value="$(eval visualiser or rviz)"/>
  </include>

  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="record_images" default="false"/>
  <arg name="record_split_seconds" default="0"/>
  <include if="$(arg record)" file="$(find mvpc_testbed)/launch/record.launch">
    <arg name="scenario_name" value="$(eval scenario.split('/')[-1].rsplit('.', 1)[0])"/>
    <arg name="bag_dir" value="$(arg bag_dir)"/>
    <arg name="images" value="$(arg record_images)"/>
    <arg name="split_seconds" value="$(arg record_split_seconds)"/>
  </include>
</launch>
