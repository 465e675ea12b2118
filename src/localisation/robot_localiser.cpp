#include "mvpc_testbed/localisation/robot_localiser.h"

namespace mvpc::localisation {

RobotLocaliser::RobotLocaliser(const scenario::Scenario& scenario, std::vector<CameraModel> cameras,
                               const DetectorSettings& detector, const TrackingSettings& tracking,
                               const FusionSettings& fusion)
    : tracker_(scenario, std::move(cameras), detector, tracking), fusion_(fusion) {}

void RobotLocaliser::setSettings(const DetectorSettings& detector, const TrackingSettings& tracking,
                                 const FusionSettings& fusion) {
  fusion_.setSettings(fusion);
  tracker_.setSettings(detector, tracking);
}

std::vector<LocalisedRobot> RobotLocaliser::processFrame(int camera, const cv::Mat& grey,
                                                         double stamp, FrameStats* stats) {
  LocalisedFrame frame = tracker_.processFrame(camera, grey, stamp);
  for (const RobotObservation& obs : frame.observations) fusion_.add(obs);
  std::vector<LocalisedRobot> robots;
  for (const RobotObservation& obs : frame.observations) {
    const auto fused = fusion_.fused(obs.robot_id, stamp);
    if (fused) robots.push_back({obs.robot_id, *fused});
  }
  if (stats != nullptr) *stats = std::move(frame.stats);
  return robots;
}

}  // namespace mvpc::localisation
