<!-- Recorded footage in, poses out:
       roslaunch mvpc_testbed replay.launch bag:=RUN.bag [scenario:=FILE] [cameras:=FILE]
       roslaunch mvpc_testbed replay.launch video:=RUN.mp4 camera:=overhead [scenario:=FILE]
     A bag of image topics plays with `rosbag play -\-clock` (sim time: the poses carry the
     images' stamps); a video file plays through camera_node at its recorded frame rate.
     The localiser queues every frame (queue_size), so none is dropped as long as it keeps
     up on average. With record:=true the poses and tf are recorded to
     <bag_dir>/<prefix>_<date-time>.bag. -->
<launch>
  <arg name="bag" default=""/>
  <arg name="video" default=""/>
  <arg name="camera" default="overhead"/>
  <arg name="scenario" default="$(find mvpc_testbed)/config/scenarios/five_robots.yaml"/>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="intrinsics" default="$(find mvpc_testbed)/calibration/overhead_intrinsics.yaml"/>
  <arg name="localiser_settings" default="$(find mvpc_testbed)/config/localiser.yaml"/>
  <arg name="play_rate" default="1.0"/>
  <arg name="play_delay" default="2.0"/>
  <arg name="record" default="false"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="prefix" default="mvpc_replay"/>
  <!-- Topics to play (default: all). A whole run's recording also holds the poses made
       live: play only the cameras' topics so the new poses are not mixed with them, e.g.
       topics:="/overhead/image_raw /overhead/camera_info". -->
  <arg name="topics" default=""/>
  <arg name="topics_option" value="$(eval '--topics ' + topics if topics else '')"/>

  <param name="scenario_file" value="$(arg scenario)"/>
  <param name="use_sim_time" value="$(eval bag != '')"/>

  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="play" required="true"
        args="--clock -d $(arg play_delay) -r $(arg play_rate) $(arg bag) $(arg topics_option)"/>
  <node if="$(eval video != '')" pkg="mvpc_testbed" type="camera_node" name="camera"
        required="true" output="screen">
    <param name="camera_name" value="$(arg camera)"/>
    <param name="video_file" value="$(arg video)"/>
    <param name="intrinsics" value="$(arg intrinsics)"/>
  </node>

  <node pkg="mvpc_testbed" type="localiser_node" name="localiser" required="true" output="screen">
    <param name="settings_file" value="$(arg localiser_settings)"/>
    <param name="cameras_file" value="$(arg cameras)"/>
    <param name="queue_size" value="100000"/>
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="record_poses" output="screen"
        args="-o $(arg bag_dir)/$(arg prefix) --regex '/robot_[0-9]+/pose' /tf /tf_static /clock"/>
</launch>
