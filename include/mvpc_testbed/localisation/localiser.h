// Window tracking of the robots' tags, per camera: each tracked tag is detected only in a
// small window around its predicted image position, at full resolution. Lost and new tags
// are looked for by a scan spread over frames: the image is cut into overlapping tiles
// (every tag lies wholly inside one) and each frame scans a few of them beside its windows,
// on the same threads, so no frame waits for a whole-frame scan and the result depends on
// the frames only, not on timing. The scan's finds are merged with the window detections
// (a tag seen in its window keeps that detection), refined in full-resolution windows. A
// tracked tag its window misses is looked for once more in a window widened by how far it
// can have gone; one that this and the frame's tiles miss is reported lost in that frame.
// Poses come from robotPoseFromTag; fusing cameras is left to fusion. Not thread-safe: one
// frame at a time (it runs its own threads, started once and kept across frames).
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
  // The scan for lost and new tags: the image is cut into scan_sweep_frames x threads tiles
  // and every frame scans `threads` of them (one per thread), so a sweep of the whole image
  // takes this many frames and a tag that comes into view is found at most this many frames
  // later. A camera's first frame (and one after its stamp went back) scans every tile.
  int scan_sweep_frames = 6;
  // Grey levels: the scan does not segment image parts whose local contrast (a 4x4 px
  // tile's 12x12 px neighbourhood, AprilTag's min_white_black_diff) stays below this. A
  // printed tag spans about 200 levels (ink 25, paper 235) in full light, so 40 keeps tags
  // lit at a fifth of that while a floor's fine texture and sensor noise are skipped, which
  // is most of a scan's time (a rendered 1280x720 frame on one thread: 141 ms at 5, 12.5 ms
  // at 40). Window detections keep AprilTag's own 5.
  int scan_min_contrast = 40;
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
  int threads = 2;  // window and scan-tile threads, each with its own AprilTag detectors
};

struct FrameStats {
  bool full_scan = false;    // every scan tile was scanned (a camera's first frame)
  int scan_tiles = 0;        // scan tiles scanned in this frame
  int windows = 0;           // window detections run (tracked, widened, the scan's finds)
  int tags_seen = 0;         // known tags observed in this frame
  std::vector<int> found;    // tag ids not tracked before this frame, found by its scan
  std::vector<int> lost;     // tag ids tracked before this frame and not seen in it
  std::vector<int> unknown;  // tag ids seen by this frame's scan that belong to no robot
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
  const DetectorSettings& detectorSettings() const { return detector_; }
  const TrackingSettings& trackingSettings() const { return tracking_; }

  const std::vector<CameraModel>& cameras() const { return cameras_; }
  // Tag ids tracked in `camera` now.
  std::vector<int> trackedTags(int camera) const;

 private:
  struct Track;
  struct CameraState;
  class WindowPool;

  cv::Rect predictedWindow(int camera, const Track& track, double stamp) const;
  // `window` widened on every side by the image length of max_speed times the time since
  // the track was last seen (measured at the tag's last position, along arena x).
  cv::Rect widenedWindow(int camera, const Track& track, double stamp,
                         const cv::Rect& window) const;
  std::vector<cv::Rect> scanTiles(const CameraModel& camera,
                                  const TrackingSettings& tracking) const;

  std::vector<CameraModel> cameras_;
  DetectorSettings detector_;
  TrackingSettings tracking_;
  std::map<int, scenario::TagMount> mounts_;  // by tag id
  std::map<int, int> robot_of_tag_;           // tag id -> robot id
  std::unique_ptr<WindowPool> pool_;
  std::vector<std::vector<cv::Rect>> scan_tiles_;  // per camera, in sweep order
  std::vector<CameraState> states_;
};

}  // namespace mvpc::localisation
