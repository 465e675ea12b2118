// The nodes that also run as nodelets (nodelets.cpp, nodelet_plugins.xml): each one's body
// is built from its node handles by one function here, which the node's main
// (<name>_main.cpp, through runNode) and its nodelet both call. The body keeps what it
// needs alive and stops its threads when released. Each throws ParameterError (or the
// loaders' errors) naming what is wrong.
#pragma once

#include <ros/node_handle.h>

#include <memory>

namespace mvpc::ros_adapters {

// camera_node: a V4L2 device or a video file -> <camera>/image_raw and camera_info.
std::shared_ptr<void> makeCameraNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
// localiser_node: the cameras' frames -> robot_<id>/pose and tf.
std::shared_ptr<void> makeLocaliserNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);
// sim_node: the simulated robots, /clock, ground truth and the synthetic cameras.
std::shared_ptr<void> makeSimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh);

}  // namespace mvpc::ros_adapters
