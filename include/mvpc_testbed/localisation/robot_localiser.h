// The localiser as the node and the offline tool both run it: tag tracking per camera
// (Localiser), then every robot seen in the frame gets its pose fused over the cameras'
// current views (PoseFusion). One code path, so a replay through the node and
// localise_frames on the same frames give the same poses.
#pragma once

#include <vector>

#include "mvpc_testbed/localisation/fusion.h"
#include "mvpc_testbed/localisation/localiser.h"

namespace mvpc::localisation {

struct LocalisedRobot {
  int robot_id = -1;
  FusedPose pose;  // stamped with the frame's time
};

class RobotLocaliser {
 public:
  RobotLocaliser(const scenario::Scenario& scenario, std::vector<CameraModel> cameras,
                 const DetectorSettings& detector, const TrackingSettings& tracking,
                 const FusionSettings& fusion);

  // The robots seen in this frame of `camera`, by robot id, each with its fused pose at
  // the frame's `stamp`; `stats` (optional) receives the tracking statistics.
  std::vector<LocalisedRobot> processFrame(int camera, const cv::Mat& grey, double stamp,
                                           FrameStats* stats = nullptr);
  const std::vector<CameraModel>& cameras() const { return tracker_.cameras(); }
  // New settings from the next frame on (Localiser::setSettings, PoseFusion::setSettings);
  // valid ones (checkLocaliserConfig), or it may throw half-way.
  void setSettings(const DetectorSettings& detector, const TrackingSettings& tracking,
                   const FusionSettings& fusion);
  const Localiser& tracker() const { return tracker_; }
  const PoseFusion& fusion() const { return fusion_; }

 private:
  Localiser tracker_;
  PoseFusion fusion_;
};

}  // namespace mvpc::localisation
