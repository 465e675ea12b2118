<!-- A camera and the localiser as nodelets in one manager, so each frame reaches the
     localiser as a shared pointer, never serialised (issue 17, item 3):
       roslaunch mvpc_testbed camera_localiser_nodelets.launch device:=/dev/video0
                 [name:=overhead intrinsics:=FILE width:=1280 height:=720 fps:=30]
       roslaunch mvpc_testbed camera_localiser_nodelets.launch video_file:=run.avi
       roslaunch mvpc_testbed camera_localiser_nodelets.launch sim:=true [rate:=1.0]
     The camera is camera_node's body (a V4L2 device or a video file, launch/camera.launch's
     arguments) or, with sim:=true, sim_node's (the simulator with its synthetic cameras of
     `cameras`; the robots stand still until something sends them cmd_vel, and only their
     ground truth is published besides the localiser's poses). The localiser reads
     `cameras` (its `name` must be the camera's) and `localiser_settings`, and publishes
     robot_<id>/pose and tf with the frames' stamps. The manager is `manager` (its
     num_worker_threads: nodelet's default, one per core).
     nodelets:=false runs the same bodies as separate nodes (camera_node or sim_node, and
     localiser_node), for comparison: bench/camera_latency measures both. -->
<launch>
  <arg name="scenario" default="$(find mvpc_testbed)/config/scenarios/five_robots.yaml"/>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="localiser_settings" default="$(find mvpc_testbed)/config/localiser.yaml"/>
  <arg name="nodelets" default="true"/>
  <!-- The camera: sim:=true, else a device or a video file. -->
  <arg name="sim" default="false"/>
  <arg name="sim_settings" default="$(find mvpc_testbed)/config/sim.yaml"/>
  <arg name="rate" default="1.0"/>
  <arg name="name" default="overhead"/>
  <arg name="device" default="0"/>
  <arg name="video_file" default=""/>
  <arg name="intrinsics" default="$(find mvpc_testbed)/calibration/$(arg name)_intrinsics.yaml"/>
  <arg name="width" default="1280"/>
  <arg name="height" default="720"/>
  <arg name="fps" default="30"/>

  <param name="use_sim_time" value="$(arg sim)"/>
  <param name="scenario_file" value="$(arg scenario)"/>

  <arg name="camera_type" value="$(eval 'SimNodelet' if sim else 'CameraNodelet')"/>
  <arg name="camera_node" value="$(eval 'sim_node' if sim else 'camera_node')"/>
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="manager" args="manager"
        required="true" output="screen"/>
  <node pkg="$(eval 'nodelet' if nodelets else 'mvpc_testbed')"
        type="$(eval 'nodelet' if nodelets else camera_node)"
        args="$(eval 'load mvpc_testbed/' + camera_type + ' manager' if nodelets else '')"
        name="$(eval 'sim' if sim else 'camera_' + name)" required="true" output="screen">
    <rosparam if="$(arg sim)" file="$(arg sim_settings)" command="load"/>
    <param if="$(arg sim)" name="rate" value="$(arg rate)"/>
    <param if="$(arg sim)" name="cameras_file" value="$(arg cameras)"/>
    <param if="$(arg sim)" name="publish_pose" value="false"/>
    <param unless="$(arg sim)" name="camera_name" value="$(arg name)"/>
    <param if="$(eval not sim and video_file == '')" name="device" value="$(arg device)"/>
    <param if="$(eval not sim and video_file != '')" name="video_file" value="$(arg video_file)"/>
    <param unless="$(arg sim)" name="intrinsics" value="$(arg intrinsics)"/>
    <param unless="$(arg sim)" name="width" value="$(arg width)"/>
    <param unless="$(arg sim)" name="height" value="$(arg height)"/>
    <param unless="$(arg sim)" name="fps" value="$(arg fps)"/>
  </node>
  <node pkg="$(eval 'nodelet' if nodelets else 'mvpc_testbed')"
        type="$(eval 'nodelet' if nodelets else 'localiser_node')"
        args="$(eval 'load mvpc_testbed/LocaliserNodelet manager' if nodelets else '')"
        name="localiser" required="true" output="screen">
    <param name="settings_file" value="$(arg localiser_settings)"/>
    <param name="cameras_file" value="$(arg cameras)"/>
  </node>
</launch>
