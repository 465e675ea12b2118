<!-- The planner on a testbed PC:
       centralised, all robots:   roslaunch mvpc_testbed planner.launch scenario:=FILE
       distributed, one robot:    roslaunch mvpc_testbed planner.launch scenario:=FILE
                                            mode:=distributed robot_id:=3
     It arms once every robot has a fresh pose near its start and starts on /start
     (rostopic pub -1 /start std_msgs/Empty) unless auto_start:=true. -->
<launch>
  <arg name="scenario"/>
  <arg name="mode" default="centralised"/>
  <arg name="robot_id" default="-1"/>
  <arg name="auto_start" default="false"/>
  <arg name="settings" default="$(find mvpc_testbed)/config/planner.yaml"/>
  <arg name="round" default=""/>  <!-- empty: the settings file's -->
  <param name="scenario_file" value="$(arg scenario)"/>
  <group ns="$(eval '/' if mode == 'centralised' else 'robot_' + str(robot_id))">
    <node pkg="mvpc_testbed" type="planner_node" name="planner" required="true" output="screen">
      <rosparam file="$(arg settings)" command="load"/>
      <param name="mode" value="$(arg mode)"/>
      <param name="robot_id" value="$(arg robot_id)"/>
      <param name="auto_start" value="$(arg auto_start)"/>
      <param if="$(eval round != '')" name="round" value="$(arg round)"/>
    </node>
  </group>
</launch>
