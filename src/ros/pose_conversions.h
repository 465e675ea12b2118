// Planar robot poses on the arena floor <-> geometry_msgs. Poses from the network are
// validated: a NaN, an infinite value, a non-unit quaternion or the wrong frame is
// rejected with a reason, never used.
#pragma once

#include <geometry_msgs/PoseStamped.h>

#include <string>

#include "mvpc_testbed/path/planar_pose.h"

namespace mvpc::ros_adapters {

using path::PlanarPose;

geometry_msgs::PoseStamped toPoseMsg(const PlanarPose& pose, const ros::Time& stamp,
                                     const std::string& frame = "arena");

// False (and *error says why) unless the message is a finite pose in `frame` with a
// unit quaternion (within 1e-3) and a non-zero stamp. Roll and pitch are ignored.
bool fromPoseMsg(const geometry_msgs::PoseStamped& msg, PlanarPose* pose, std::string* error,
                 const std::string& frame = "arena");

}  // namespace mvpc::ros_adapters
