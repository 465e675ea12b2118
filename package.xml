<?xml version="1.0"?>
<package format="3">
  <name>mvpc_testbed</name>
  <version>0.1.0</version>
  <description>
    Hardware-in-the-loop testbed for multi-robot path coordination under
    communication-connectivity constraints: receding-horizon MINLP planner (Ipopt),
    AprilTag overhead-camera localiser, PID trajectory followers, simulator and RMSE
    post-processing.
  </description>
  <maintainer email="mvpc-testbed@example.org">mvpc_testbed maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- ROS nodes (src/ros) -->
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>rosbag</depend>
  <test_depend>roslaunch</test_depend>
  <depend>topic_tools</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <!-- Diagnostics: every node's status on /diagnostics, aggregated by the launch files -->
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <depend>dynamic_reconfigure</depend>
  <!-- camera_node, localiser_node and sim_node also as nodelets (nodelet_plugins.xml) -->
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <!-- launch/visualiser.launch rviz:=true (Debian's rviz: scripts/testbed's screenshot list) -->
  <exec_depend>rviz</exec_depend>

  <!-- ROS-free core -->
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <depend>coinor-libipopt-dev</depend>
  <depend>coinor-libbonmin-dev</depend>
  <!-- the certified suite reference's MILP (eval/reference.h) -->
  <depend>coinor-libcbc-dev</depend>
  <depend>liblapack-dev</depend>
  <depend>libblas-dev</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
