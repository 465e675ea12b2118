#include "mvpc_testbed/localisation/localiser.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

namespace mvpc::localisation {

struct Localiser::Track {
  int tag_id = -1;
  struct Sample {
    double stamp = 0.0;
    path::PlanarPose base_link;  // arena frame
  };
  Sample last;
  std::optional<Sample> previous;
};

struct Localiser::CameraState {
  std::optional<double> last_stamp;
  std::optional<double> last_full_scan;
  std::map<int, Track> tracks;  // by tag id
};

// One AprilTag detector per thread (a detector is not thread-safe); the windows of a frame
// are shared out as they come, the calling thread working too.
class Localiser::WindowPool {
 public:
  WindowPool(const DetectorSettings& settings, int threads) {
    DetectorSettings window_settings = settings;
    window_settings.threads = 1;  // parallel across windows, not inside one
    for (int i = 0; i < threads; ++i)
      detectors_.push_back(std::make_unique<TagDetector>(window_settings));
  }

  std::vector<std::vector<TagDetection>> run(const cv::Mat& grey,
                                             const std::vector<cv::Rect>& windows) {
    std::vector<std::vector<TagDetection>> found(windows.size());
    std::atomic<size_t> next{0};
    const auto work = [&](TagDetector& detector) {
      for (size_t i = next++; i < windows.size(); i = next++)
        found[i] = detector.detectInWindow(grey, windows[i]);
    };
    const size_t helpers = std::min(detectors_.size(), windows.size());
    std::vector<std::thread> threads;
    for (size_t i = 1; i < helpers; ++i) threads.emplace_back(work, std::ref(*detectors_[i]));
    work(*detectors_[0]);
    for (std::thread& t : threads) t.join();
    return found;
  }

 private:
  std::vector<std::unique_ptr<TagDetector>> detectors_;
};

namespace {

void validate(const TrackingSettings& s) {
  if (!(s.full_scan_interval >= 0.0))
    throw std::invalid_argument("full_scan_interval: must be >= 0 s");
  if (!(s.window_margin >= 0.0)) throw std::invalid_argument("window_margin: must be >= 0 px");
  if (!(s.max_velocity_gap >= 0.0)) throw std::invalid_argument("max_velocity_gap: must be >= 0 s");
  if (!(s.max_speed >= 0.0)) throw std::invalid_argument("max_speed: must be >= 0 m/s");
  if (s.threads < 1) throw std::invalid_argument("threads: must be >= 1");
}

// The window a detection occupies, plus `margin` px.
cv::Rect boxAround(const std::array<Eigen::Vector2d, 4>& corners, double margin) {
  Eigen::Vector2d lo = corners[0], hi = corners[0];
  for (const Eigen::Vector2d& c : corners) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const cv::Point top_left(static_cast<int>(std::floor(lo.x() - margin)),
                           static_cast<int>(std::floor(lo.y() - margin)));
  const cv::Point bottom_right(static_cast<int>(std::ceil(hi.x() + margin)) + 1,
                               static_cast<int>(std::ceil(hi.y() + margin)) + 1);
  return cv::Rect(top_left, bottom_right);
}

// The detection of `id` in `found` nearest `near` (a window may catch a neighbour's tag).
std::optional<TagDetection> pick(const std::vector<TagDetection>& found, int id,
                                 const Eigen::Vector2d& near) {
  std::optional<TagDetection> best;
  for (const TagDetection& d : found) {
    if (d.id != id) continue;
    if (!best || (d.centre - near).norm() < (best->centre - near).norm()) best = d;
  }
  return best;
}

}  // namespace

Localiser::Localiser(const scenario::Scenario& scenario, std::vector<CameraModel> cameras,
                     const DetectorSettings& detector, const TrackingSettings& tracking)
    : cameras_(std::move(cameras)) {
  for (const scenario::Robot& robot : scenario.robots) {
    if (!robot_of_tag_.emplace(robot.tag.id, robot.id).second)
      throw std::invalid_argument("robots " + std::to_string(robot_of_tag_[robot.tag.id]) +
                                  " and " + std::to_string(robot.id) + " share tag id " +
                                  std::to_string(robot.tag.id));
    mounts_[robot.tag.id] = robot.tag;
  }
  setSettings(detector, tracking);
  states_.resize(cameras_.size());
}

void Localiser::setSettings(const DetectorSettings& detector, const TrackingSettings& tracking) {
  validate(tracking);
  // Detectors take their settings when made: new ones, made before anything is replaced so
  // that bad settings (an exception) leave the localiser as it was.
  auto full_detector = std::make_unique<TagDetector>(detector);
  auto windows = std::make_unique<WindowPool>(detector, tracking.threads);
  full_detector_ = std::move(full_detector);
  windows_ = std::move(windows);
  tracking_ = tracking;
}

Localiser::~Localiser() = default;

std::vector<int> Localiser::trackedTags(int camera) const {
  std::vector<int> ids;
  for (const auto& [id, track] : states_.at(camera).tracks) ids.push_back(id);
  return ids;
}

cv::Rect Localiser::predictedWindow(int camera, const Track& track, double stamp) const {
  path::PlanarPose robot = track.last.base_link;
  if (track.previous) {
    const double gap = track.last.stamp - track.previous->stamp;
    const path::PlanarPose& before = track.previous->base_link;
    const double step = std::hypot(robot.x - before.x, robot.y - before.y);
    if (gap > 0.0 && gap <= tracking_.max_velocity_gap && step <= tracking_.max_speed * gap) {
      const double ahead = (stamp - track.last.stamp) / gap;
      robot.x += ahead * (robot.x - before.x);
      robot.y += ahead * (robot.y - before.y);
      robot.yaw += ahead * std::remainder(robot.yaw - before.yaw, 2.0 * M_PI);
    }
  }
  const CameraModel& model = cameras_[camera];
  std::array<Eigen::Vector2d, 4> corners;
  const std::array<Eigen::Vector3d, 4> arena = tagCorners(mounts_.at(track.tag_id), robot);
  for (int k = 0; k < 4; ++k) {
    const std::optional<Eigen::Vector2d> pixel = model.project(arena[k]);
    if (!pixel) return {};
    corners[k] = *pixel;
  }
  const cv::Rect image(0, 0, model.intrinsics().width, model.intrinsics().height);
  return boxAround(corners, tracking_.window_margin) & image;
}

std::vector<TagDetection> Localiser::fullScan(const cv::Mat& grey, FrameStats& stats) {
  stats.full_scan = true;
  std::vector<TagDetection> found = full_detector_->detect(grey);
  if (full_detector_->settings().decimation <= 1.0) return found;
  // Decimation only finds the tags: their corners come from full-resolution windows, so every
  // frame has decimation-1 accuracy.
  std::vector<TagDetection> kept;
  std::vector<cv::Rect> windows;
  for (const TagDetection& d : found) {
    if (mounts_.count(d.id))
      windows.push_back(boxAround(d.corners, tracking_.window_margin));
    else
      kept.push_back(d);  // to be reported as unknown; no pose is made from it
  }
  stats.windows += static_cast<int>(windows.size());
  const std::vector<std::vector<TagDetection>> refined = windows_->run(grey, windows);
  size_t w = 0;
  for (const TagDetection& d : found) {
    if (!mounts_.count(d.id)) continue;
    if (std::optional<TagDetection> r = pick(refined[w++], d.id, d.centre)) kept.push_back(*r);
  }
  return kept;
}

LocalisedFrame Localiser::processFrame(int camera, const cv::Mat& grey, double stamp) {
  const auto started = std::chrono::steady_clock::now();
  if (camera < 0 || camera >= static_cast<int>(cameras_.size()))
    throw std::out_of_range("Localiser: no camera " + std::to_string(camera));
  if (grey.type() != CV_8UC1)
    throw std::invalid_argument("Localiser: frame must be CV_8UC1 (8-bit grey)");
  const CameraIntrinsics& intrinsics = cameras_[camera].intrinsics();
  if (grey.cols != intrinsics.width || grey.rows != intrinsics.height)
    throw std::invalid_argument("Localiser: camera " + intrinsics.camera_name +
                                " is calibrated for " + std::to_string(intrinsics.width) + "x" +
                                std::to_string(intrinsics.height) + ", frame is " +
                                std::to_string(grey.cols) + "x" + std::to_string(grey.rows));

  CameraState& state = states_[camera];
  if (state.last_stamp && stamp <= *state.last_stamp) state = CameraState{};
  state.last_stamp = stamp;

  LocalisedFrame result;
  FrameStats& stats = result.stats;
  std::map<int, TagDetection> seen;  // by tag id
  std::set<int> missed;              // tracked tags their windows did not find
  bool scan =
      !state.last_full_scan || stamp - *state.last_full_scan >= tracking_.full_scan_interval;
  if (!scan && !state.tracks.empty()) {
    std::vector<int> ids;
    std::vector<cv::Rect> windows;
    for (const auto& [id, track] : state.tracks) {
      ids.push_back(id);
      windows.push_back(predictedWindow(camera, track, stamp));
    }
    stats.windows = static_cast<int>(windows.size());
    const std::vector<std::vector<TagDetection>> found = windows_->run(grey, windows);
    for (size_t i = 0; i < ids.size(); ++i) {
      const Eigen::Vector2d middle(windows[i].x + windows[i].width / 2.0,
                                   windows[i].y + windows[i].height / 2.0);
      if (std::optional<TagDetection> d = pick(found[i], ids[i], middle))
        seen[ids[i]] = *d;
      else
        missed.insert(ids[i]);
    }
    scan = scan || !missed.empty();  // a tracked tag was missed: look for it everywhere, now
  }
  if (scan) {
    seen.clear();
    std::set<int> unknown;
    for (const TagDetection& d : fullScan(grey, stats)) {
      if (!mounts_.count(d.id)) {
        unknown.insert(d.id);
        continue;
      }
      // The same id twice (a reflection, a misread): keep the clearer decode.
      auto [it, inserted] = seen.emplace(d.id, d);
      if (!inserted && d.decision_margin > it->second.decision_margin) it->second = d;
    }
    stats.unknown.assign(unknown.begin(), unknown.end());
    state.last_full_scan = stamp;
  }

  std::map<int, Track> tracks;
  for (const auto& [id, detection] : seen) {
    const std::optional<FloorPose> pose =
        robotPoseFromTag(cameras_[camera], detection, mounts_.at(id));
    if (!pose) continue;
    RobotObservation observation;
    observation.robot_id = robot_of_tag_.at(id);
    observation.camera = camera;
    observation.stamp = stamp;
    observation.pose = *pose;
    observation.detection = detection;
    result.observations.push_back(observation);
    Track track;
    track.tag_id = id;
    track.last = {stamp, pose->base_link};
    if (auto old = state.tracks.find(id); old != state.tracks.end())
      track.previous = old->second.last;
    tracks[id] = track;
  }
  for (const auto& [id, track] : state.tracks)
    if (!tracks.count(id)) stats.lost.push_back(id);
  state.tracks = std::move(tracks);
  std::sort(
      result.observations.begin(), result.observations.end(),
      [](const RobotObservation& a, const RobotObservation& b) { return a.robot_id < b.robot_id; });
  stats.tags_seen = static_cast<int>(result.observations.size());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace mvpc::localisation
