<!-- The run in rviz (README, "Watching a run in rviz"), included by sim.launch and
     testbed.launch: visualiser_node publishes /visualisation/markers (paths, plans, bodies,
     d_safe discs, comm links, arena, reference tags, camera frusta); rviz:=true also opens
     rviz on config/rviz/testbed.rviz. Without rviz the markers serve an rviz started
     elsewhere (another PC) or a test. Needs the global scenario_file parameter. -->
<launch>
  <arg name="cameras" default="$(find mvpc_testbed)/config/sim_cameras.yaml"/>
  <arg name="reference_tags" default="$(find mvpc_testbed)/calibration/arena_tags.yaml"/>
  <arg name="rviz" default="false"/>

  <node pkg="mvpc_testbed" type="visualiser_node" name="visualiser" output="screen">
    <param name="cameras_file" value="$(arg cameras)"/>
    <param name="reference_tags_file" value="$(arg reference_tags)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find mvpc_testbed)/config/rviz/testbed.rviz"/>
</launch>
