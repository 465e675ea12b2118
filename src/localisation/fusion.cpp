#include "mvpc_testbed/localisation/fusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvpc::localisation {

PoseFusion::PoseFusion(const FusionSettings& settings) { setSettings(settings); }

void PoseFusion::setSettings(const FusionSettings& settings) {
  if (!(settings.max_age > 0.0)) {
    throw std::invalid_argument("PoseFusion: max_age must be > 0, got " +
                                std::to_string(settings.max_age));
  }
  settings_ = settings;
}

void PoseFusion::add(const RobotObservation& observation) {
  if (!(observation.pose.expected_sigma > 0.0)) {
    throw std::invalid_argument("PoseFusion: robot " + std::to_string(observation.robot_id) +
                                " camera " + std::to_string(observation.camera) +
                                ": expected_sigma must be > 0");
  }
  const auto key = std::make_pair(observation.robot_id, observation.camera);
  const auto it = latest_.find(key);
  if (it == latest_.end()) {
    latest_.emplace(key, observation);
  } else if (observation.stamp >= it->second.stamp) {
    it->second = observation;
  }
}

std::optional<FusedPose> PoseFusion::fused(int robot_id, double now) const {
  double weights = 0.0, x = 0.0, y = 0.0, sin_yaw = 0.0, cos_yaw = 0.0;
  FusedPose result;
  for (auto it = latest_.lower_bound({robot_id, std::numeric_limits<int>::min()});
       it != latest_.end() && it->first.first == robot_id; ++it) {
    const RobotObservation& view = it->second;
    if (now - view.stamp > settings_.max_age) continue;
    const double sigma = view.pose.expected_sigma;
    const double w = 1.0 / (sigma * sigma);
    const path::PlanarPose& p = view.pose.base_link;
    weights += w;
    x += w * p.x;
    y += w * p.y;
    sin_yaw += w * std::sin(p.yaw);
    cos_yaw += w * std::cos(p.yaw);
    result.stamp = result.views == 0 ? view.stamp : std::max(result.stamp, view.stamp);
    ++result.views;
  }
  if (result.views == 0) return std::nullopt;
  result.base_link = {x / weights, y / weights, std::atan2(sin_yaw, cos_yaw)};
  result.sigma = 1.0 / std::sqrt(weights);
  return result;
}

}  // namespace mvpc::localisation
