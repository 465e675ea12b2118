// The viz core's primitives -> rviz markers (visualiser_node).
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

#include "mvpc_testbed/viz/scene.h"

namespace mvpc::ros_adapters {

// One marker per primitive (frame arena, stamped with the primitive's stamp) after a
// DELETEALL stamped `now`: rviz then shows exactly this scene, and what is gone since the
// last one (a link, a stale robot) vanishes.
visualization_msgs::MarkerArray toMarkerArray(const std::vector<viz::Primitive>& primitives,
                                              const ros::Time& now);

}  // namespace mvpc::ros_adapters
