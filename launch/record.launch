<!-- Records a run so it can be reported on later (rmse_report): every robot's pose, plan,
     reference, cmd_vel and the simulator's ground truth, /tf and /tf_static, the latched
     /scenario (mvpc_testbed/ScenarioInfo: the scenario's text, the eta_d in force and the
     planner's settings: the bag describes its own run) and
     /run_epoch, /clock, and with images:=true the cameras' frames. Included by sim.launch
     and testbed.launch with record:=true. The bag is <bag_dir>/<scenario name>_<date-time>.bag.
     split_seconds:=S (S > 0) splits it every S seconds into <...>_0.bag, <...>_1.bag, ...,
     each starting with the latched /scenario and /run_epoch again; rmse_report takes all
     the parts. A long run needs it: rosbag record holds a bag's whole index in memory
     until the bag is closed (0.45 MB a minute for 20 robots). -->
<launch>
  <arg name="scenario_name" default="mvpc_run"/>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="images" default="false"/>
  <arg name="split_seconds" default="0"/>
  <arg name="split_options"
       value="$(eval '--split --duration=%d --repeat-latched' % int(split_seconds) if float(split_seconds) > 0 else '')"/>
  <!-- Every topic below is a regular expression (rosbag record -regex). -->
  <arg name="image_topics" value="$(eval '/[^/]+/image_raw(/compressed)?' if images else '')"/>
  <node pkg="rosbag" type="record" name="record" output="screen"
        args="-o $(arg bag_dir)/$(arg scenario_name) $(arg split_options) --regex '/robot_[0-9]+/(pose|plan|reference|cmd_vel|ground_truth)' /tf /tf_static /scenario /run_epoch /clock $(arg image_topics)"/>
</launch>
