// camera_node, localiser_node and sim_node (with its synthetic cameras) as nodelets
// (nodelet_plugins.xml): one process, a nodelet manager, can run a camera and the
// localiser, whose frames then pass as shared pointers instead of being serialised
// (launch/camera_localiser_nodelets.launch, sim.launch nodelets:=true). Each runs its
// node's body (node_bodies.h) on the nodelet's handles: the same parameters, topics and
// statuses, its callbacks one at a time on the nodelet's own queue, as in the node.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "node_bodies.h"

namespace mvpc::ros_adapters {

template <std::shared_ptr<void> (*make)(ros::NodeHandle&, ros::NodeHandle&)>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      body_ = make(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {  // as runNode: the manager reports the load failed
      NODELET_FATAL("%s: refusing to start: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::shared_ptr<void> body_;
};

using CameraNodelet = NodeletOf<makeCameraNode>;
using LocaliserNodelet = NodeletOf<makeLocaliserNode>;
using SimNodelet = NodeletOf<makeSimNode>;

}  // namespace mvpc::ros_adapters

PLUGINLIB_EXPORT_CLASS(mvpc::ros_adapters::CameraNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(mvpc::ros_adapters::LocaliserNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(mvpc::ros_adapters::SimNodelet, nodelet::Nodelet)
