<!-- Records a run: every robot's pose, plan, reference, cmd_vel and the simulator's
     ground truth, tf, the latched /scenario and /run_epoch. Included by sim.launch with
     record:=true. Bags go to bag_dir, named <prefix>_<date-time>.bag. -->
<launch>
  <arg name="bag_dir" default="$(env HOME)/.ros"/>
  <arg name="prefix" default="mvpc_run"/>
  <node pkg="rosbag" type="record" name="record" output="screen"
        args="-o $(arg bag_dir)/$(arg prefix) --regex '/robot_[0-9]+/(pose|plan|reference|cmd_vel|ground_truth)' /tf /tf_static /scenario /run_epoch /clock"/>
</launch>
