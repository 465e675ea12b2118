<!-- One overhead camera on a testbed PC (V4L2 device or video file):
       roslaunch mvpc_testbed camera.launch name:=overhead device:=/dev/video0
                 intrinsics:=$(rospack find mvpc_testbed)/calibration/overhead_intrinsics.yaml
     Publishes /<name>/image_raw (mono8) and /<name>/camera_info. Include it once per
     camera; `name` must match the camera list the localiser reads. machine:=NAME runs it on
     a <machine> the including launch file declares (testbed.launch's camera_pc). -->
<launch>
  <arg name="name" default="overhead"/>
  <arg name="device" default="0"/>
  <arg name="video_file" default=""/>
  <arg name="intrinsics" default="$(find mvpc_testbed)/calibration/$(arg name)_intrinsics.yaml"/>
  <arg name="width" default="1280"/>
  <arg name="height" default="720"/>
  <arg name="fps" default="30"/>
  <arg name="machine" default=""/>
  <node pkg="mvpc_testbed" type="camera_node" name="camera_$(arg name)" required="true"
        output="screen" machine="$(arg machine)">
    <param name="camera_name" value="$(arg name)"/>
    <param if="$(eval video_file == '')" name="device" value="$(arg device)"/>
    <param unless="$(eval video_file == '')" name="video_file" value="$(arg video_file)"/>
    <param name="intrinsics" value="$(arg intrinsics)"/>
    <param name="width" value="$(arg width)"/>
    <param name="height" value="$(arg height)"/>
    <param name="fps" value="$(arg fps)"/>
  </node>
</launch>
