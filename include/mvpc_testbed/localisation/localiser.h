// Window tracking of the robots' tags, per camera: after an acquisition (a full-frame scan),
// each tracked tag is detected only in a small window around its predicted image position,
// at full resolution, windows spread over threads; the full frame is scanned again at a
// fixed interval (for lost and new tags) and at once whenever a tracked tag is missed.
// Poses come from robotPoseFromTag; fusing cameras is left to fusion. Not thread-safe: one
// frame at a time (it runs its own window threads).
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/localisation/observation.h"
#include "mvpc_testbed/localisation/tag_detector.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::localisation {

struct TrackingSettings {
  double full_scan_interval = 1.0;  // s of image time between full-frame scans
  // px added on every side of the predicted black square's box: the tag's white ring (one
  // cell, <= 4 px for tags up to 32 px), one 4 px AprilTag threshold tile of context (so the
  // window thresholds as the full frame does) and the prediction's error.
  double window_margin = 10.0;
  // Prediction: constant velocity from a tag's last two observations in this camera, used
  // when they are at most this far apart (s); otherwise the last pose is held.
  double max_velocity_gap = 0.5;
  // m/s: a faster apparent motion (a tag re-acquired after a jump, a misread) is not
  // extrapolated; the last pose is held instead.
  double max_speed = 2.0;
  int threads = 2;  // window detection threads, each with its own AprilTag detector
};

struct FrameStats {
  bool full_scan = false;    // the full frame was scanned (interval, miss, or first frame)
  int windows = 0;           // window detections run
  int tags_seen = 0;         // known tags observed in this frame
  std::vector<int> lost;     // tag ids tracked before this frame and not seen in it
  std::vector<int> unknown;  // tag ids seen in a full scan that belong to no robot
  double seconds = 0.0;      // wall-clock time of processFrame
};

struct LocalisedFrame {
  std::vector<RobotObservation> observations;  // one per robot seen, by robot id
  FrameStats stats;
};

class Localiser {
 public:
  // Throws std::invalid_argument on bad settings or two robots with the same tag id.
  Localiser(const scenario::Scenario& scenario, std::vector<CameraModel> cameras,
            const DetectorSettings& detector, const TrackingSettings& tracking);
  ~Localiser();
  Localiser(const Localiser&) = delete;
  Localiser& operator=(const Localiser&) = delete;

  // One frame (CV_8UC1, the camera's calibrated size) of `camera` (index into the cameras),
  // taken at `stamp` (s). A stamp not after the camera's previous one (a replay restarted)
  // drops that camera's tracks and scans the full frame.
  LocalisedFrame processFrame(int camera, const cv::Mat& grey, double stamp);

  // New settings from the next frame on; the tracks are kept. Throws std::invalid_argument
  // on bad settings, changing nothing.
  void setSettings(const DetectorSettings& detector, const TrackingSettings& tracking);
  const DetectorSettings& detectorSettings() const { return full_detector_->settings(); }
  const TrackingSettings& trackingSettings() const { return tracking_; }

  const std::vector<CameraModel>& cameras() const { return cameras_; }
  // Tag ids tracked in `camera` now.
  std::vector<int> trackedTags(int camera) const;

 private:
  struct Track;
  struct CameraState;
  class WindowPool;

  std::vector<TagDetection> fullScan(const cv::Mat& grey, FrameStats& stats);
  cv::Rect predictedWindow(int camera, const Track& track, double stamp) const;

  std::vector<CameraModel> cameras_;
  TrackingSettings tracking_;
  std::map<int, scenario::TagMount> mounts_;  // by tag id
  std::map<int, int> robot_of_tag_;           // tag id -> robot id
  std::unique_ptr<TagDetector> full_detector_;
  std::unique_ptr<WindowPool> windows_;
  std::vector<CameraState> states_;
};

}  // namespace mvpc::localisation
