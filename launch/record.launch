<!-- Records a run so it can be reported on later (rmse_report): every robot's pose, plan,
     reference, cmd_vel and the simulator's ground truth, /tf and /tf_static, the latched
     /scenario (the scenario's text and eta_d: the bag describes its own run) and
     /run_epoch, /clock, and with images:=true the cameras' frames. Included by sim.launch
     and testbed.launch with record:=true. The bag is <bag_dir>/<scenario name>_<date-time>.bag. -->
<launch>
  <arg name="scenario_name" default="mvpc_run"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="images" default="false"/>
  <!-- Every topic below is a regular expression (rosbag record -regex). -->
  <arg name="image_topics" value="$(eval '/[^/]+/image_raw(/compressed)?' if images else '')"/>
  <node pkg="rosbag" type="record" name="record" output="screen"
        args="-o $(arg bag_dir)/$(arg scenario_name) --regex '/robot_[0-9]+/(pose|plan|reference|cmd_vel|ground_truth)' /tf /tf_static /scenario /run_epoch /clock $(arg image_topics)"/>
</launch>
