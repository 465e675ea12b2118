<!-- One robot's follower on a testbed PC:
       roslaunch mvpc_testbed follower.launch robot_id:=3 scenario:=FILE [settings:=FILE]
     Node robot_<id>/follower: /robot_<id>/{pose, plan} -> /robot_<id>/{cmd_vel, reference}.
     Without roslaunch: rosrun mvpc_testbed follower_node _robot_id:=3 _scenario_file:=FILE
     (defaults for every setting). -->
<launch>
  <arg name="robot_id"/>
  <arg name="scenario" default="$(find mvpc_testbed)/config/scenarios/five_robots.yaml"/>
  <arg name="settings" default="$(find mvpc_testbed)/config/follower.yaml"/>
  <group ns="robot_$(arg robot_id)">
    <node pkg="mvpc_testbed" type="follower_node" name="follower" required="true"
          output="screen">
      <rosparam file="$(arg settings)" command="load"/>
      <param name="robot_id" value="$(arg robot_id)"/>
      <param name="scenario_file" value="$(arg scenario)"/>
    </node>
  </group>
</launch>
