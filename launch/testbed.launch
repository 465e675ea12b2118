<!-- The real-hardware stack: overhead camera -> localiser -> planner -> one follower per
     robot -> robot_<id>/cmd_vel, which each robot's driver subscribes to (geometry_msgs/Twist:
     linear.x m/s, angular.z rad/s; a driver should stop on its own when commands stop).
       roslaunch mvpc_testbed testbed.launch scenario:=FILE [cameras:=FILE] [device:=/dev/video0]
                 [mode:=centralised|distributed] [record:=true] [rviz:=true] [visualiser:=true]
                 [diagnostics:=true] [auto_start:=false] [hardware_camera:=true]
     Calibrate first: camera intrinsics with Debian's camera_calibration, then
     calibrate_arena for the extrinsics (README). The planner arms once every robot is seen
     near its start and starts on `rostopic pub -1 /start std_msgs/Empty` (auto_start:=true:
     once armed). Robots marked `virtual` in the scenario: launch/mixed.launch. More cameras:
     include camera.launch once per camera listed in `cameras`.
     Several PCs (README, "Several testbed PCs"): the camera and the localiser run on
     camera_pc (camera_pc:=ADDRESS camera_pc_user:=USER camera_pc_env_loader:=SCRIPT; default
     this PC), each robot's follower and distributed planner where machines:=FILE places
     it (config/machines.yaml: this PC), the planner, safety monitor and recorder here. -->
<launch>
  <arg name="scenario"/>
  <arg name="mode" default="centralised"/>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="camera" default="overhead"/>
  <arg name="device" default="0"/>
  <!-- false: no camera_node; the frames come from elsewhere (mixed.launch stand_in:=true) -->
  <arg name="hardware_camera" default="true"/>
  <arg name="auto_start" default="false"/>  <!-- true: start once armed, without /start -->
  <arg name="record" default="false"/>
  <arg name="localiser_settings" default="$(find mvpc_testbed)/config/localiser.yaml"/>
  <arg name="follower_settings" default="$(find mvpc_testbed)/config/follower.yaml"/>
  <arg name="planner_settings" default="$(find mvpc_testbed)/config/planner.yaml"/>
  <arg name="round" default=""/>  <!-- the round planner; empty: planner_settings' -->
  <arg name="machines" default="$(find mvpc_testbed)/config/machines.yaml"/>
  <arg name="camera_pc" default="localhost"/>
  <arg name="camera_pc_user" default=""/>
  <arg name="camera_pc_env_loader" default="$(find mvpc_testbed)/../../env.sh"/>
  <arg name="rviz" default="false"/>
  <arg name="visualiser" default="false"/>

  <param name="scenario_file" value="$(arg scenario)"/>
  <machine name="camera_pc" address="$(arg camera_pc)" user="$(arg camera_pc_user)"
           env-loader="$(arg camera_pc_env_loader)"/>

  <include if="$(arg hardware_camera)" file="$(find mvpc_testbed)/launch/camera.launch">
    <arg name="name" value="$(arg camera)"/>
    <arg name="device" value="$(arg device)"/>
    <arg name="machine" value="camera_pc"/>
  </include>

  <node pkg="mvpc_testbed" type="localiser_node" name="localiser" required="true" output="screen"
        machine="camera_pc">
    <param name="settings_file" value="$(arg localiser_settings)"/>
    <param name="cameras_file" value="$(arg cameras)"/>
    <param name="reference_tags_file" value="$(find mvpc_testbed)/calibration/arena_tags.yaml"/>
  </node>

  <node if="$(eval mode == 'centralised')" pkg="mvpc_testbed" type="planner_node"
        name="planner" required="true" output="screen">
    <rosparam file="$(arg planner_settings)" command="load"/>
    <param name="mode" value="centralised"/>
    <param if="$(eval round != '')" name="round" value="$(arg round)"/>
    <param name="auto_start" value="$(arg auto_start)"/>
  </node>

  <node pkg="mvpc_testbed" type="safety_monitor_node" name="safety_monitor" output="screen"/>

  <node pkg="mvpc_testbed" type="spawn_robot_nodes" name="robots" required="true" output="screen">
    <param name="follower_settings" value="$(arg follower_settings)"/>
    <param name="planner_settings" value="$(arg planner_settings)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="machines_file" value="$(arg machines)"/>
    <param name="planner_auto_start" value="$(arg auto_start)"/>
  </node>

  <include if="$(eval visualiser or rviz)" file="$(find mvpc_testbed)/launch/visualiser.launch">
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>

  <!-- Every node's /diagnostics, grouped on /diagnostics_agg. -->
  <arg name="diagnostics" default="true"/>
  <include if="$(arg diagnostics)" file="$(find mvpc_testbed)/launch/diagnostics.launch">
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
