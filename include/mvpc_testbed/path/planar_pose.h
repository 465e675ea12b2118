// A pose on the arena floor: what the localiser measures, the simulator integrates and the
// follower tracks.
#pragma once

namespace mvpc::path {

struct PlanarPose {
  double x = 0.0, y = 0.0;  // m, arena frame
  double yaw = 0.0;         // rad, heading of base_link x about arena z
};

}  // namespace mvpc::path
