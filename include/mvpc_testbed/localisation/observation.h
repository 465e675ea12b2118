// One robot seen by one camera in one frame: what the localiser's tracking produces and
// the multi-camera fusion combines.
#pragma once

#include "mvpc_testbed/localisation/floor_pose.h"

namespace mvpc::localisation {

struct RobotObservation {
  int robot_id = -1;
  int camera = -1;     // index into the localiser's cameras
  double stamp = 0.0;  // s, the image's time (never the receive time)
  FloorPose pose;
  TagDetection detection;
};

}  // namespace mvpc::localisation
