<!-- The package's nodelets (src/ros/nodelets.cpp), each the body of the node of its name:
     same parameters, topics and diagnostics. -->
<library path="lib/libmvpc_nodelets">
  <class name="mvpc_testbed/CameraNodelet" type="mvpc::ros_adapters::CameraNodelet"
         base_class_type="nodelet::Nodelet">
    <description>camera_node: a V4L2 camera or a video file to /CAMERA/image_raw.</description>
  </class>
  <class name="mvpc_testbed/LocaliserNodelet" type="mvpc::ros_adapters::LocaliserNodelet"
         base_class_type="nodelet::Nodelet">
    <description>localiser_node: the cameras' frames to robot poses and tf.</description>
  </class>
  <class name="mvpc_testbed/SimNodelet" type="mvpc::ros_adapters::SimNodelet"
         base_class_type="nodelet::Nodelet">
    <description>sim_node: simulated robots, /clock, ground truth and synthetic cameras.</description>
  </class>
</library>
