// One pose per robot from any number of cameras: the latest view of each robot by each
// camera is kept; the fused pose is their inverse-variance weighted mean (weight
// 1 / expected_sigma^2; heading as a weighted circular mean), with views older than
// max_age dropped, so a robot leaving one camera's view continues from the others'.
#pragma once

#include <map>
#include <optional>
#include <utility>

#include "mvpc_testbed/localisation/observation.h"

namespace mvpc::localisation {

struct FusionSettings {
  // s, a view older than this (image stamp vs now) no longer counts. Views are not
  // extrapolated, so an older view lags a moving robot by speed * age: keep this about one
  // frame period (below it when all cameras share frame times, as in the simulator).
  double max_age = 0.05;
};

struct FusedPose {
  path::PlanarPose base_link;  // arena frame
  double stamp = 0.0;          // s, the newest contributing image's time
  double sigma = 0.0;          // m, 1 / sqrt(sum of weights): the combined expected sigma
  int views = 0;               // cameras that contributed
};

class PoseFusion {
 public:
  // Throws std::invalid_argument unless max_age > 0.
  explicit PoseFusion(const FusionSettings& settings = FusionSettings());

  // Keeps the observation as the view of (robot_id, camera) unless a newer one is kept.
  // Throws std::invalid_argument when its pose.expected_sigma is not > 0 (no weight).
  void add(const RobotObservation& observation);
  // The robot's fused pose from the views with now - stamp <= max_age; nullopt if none.
  std::optional<FusedPose> fused(int robot_id, double now) const;

  const FusionSettings& settings() const { return settings_; }
  // New settings from the next fused() on; the views are kept. Throws as the constructor.
  void setSettings(const FusionSettings& settings);

 private:
  FusionSettings settings_;
  std::map<std::pair<int, int>, RobotObservation> latest_;  // (robot, camera) -> view
};

}  // namespace mvpc::localisation
