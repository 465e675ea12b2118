#include "mvpc_testbed/localisation/localiser.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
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
  long frames = 0;              // frames since the first (or the stamp went back): sweep position
  std::map<int, Track> tracks;  // by tag id
};

// Threads started once and kept: the calling thread and threads - 1 helpers, each with its
// own AprilTag detectors (a detector is not thread-safe), share out a frame's jobs (tracking
// windows and scan tiles) as they come.
class Localiser::WindowPool {
 public:
  enum class Kind { window, scan_tile };
  struct Job {
    Kind kind = Kind::window;
    cv::Rect region;
  };

  WindowPool(const DetectorSettings& settings, const TrackingSettings& tracking) {
    DetectorSettings window_settings = settings;
    window_settings.threads = 1;  // parallel across jobs, not inside one
    DetectorSettings scan_settings = window_settings;
    scan_settings.min_contrast = tracking.scan_min_contrast;
    for (int i = 0; i < tracking.threads; ++i)
      detectors_.push_back({std::make_unique<TagDetector>(window_settings),
                            std::make_unique<TagDetector>(scan_settings)});
    for (int i = 1; i < tracking.threads; ++i) helpers_.emplace_back([this, i] { serve(i); });
  }

  ~WindowPool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }

  // One result per job, in the jobs' order.
  std::vector<std::vector<TagDetection>> run(const cv::Mat& grey, const std::vector<Job>& jobs) {
    std::vector<std::vector<TagDetection>> found(jobs.size());
    if (jobs.empty()) return found;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      grey_ = &grey;
      jobs_ = &jobs;
      found_ = &found;
      next_ = 0;
      busy_ = helpers_.size();
      ++generation_;
    }
    wake_.notify_all();
    work(detectors_[0]);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
    return found;
  }

 private:
  struct Detectors {
    std::unique_ptr<TagDetector> window, scan;
  };

  void work(Detectors& detectors) {
    for (size_t i = next_++; i < jobs_->size(); i = next_++) {
      const Job& job = (*jobs_)[i];
      (*found_)[i] = job.kind == Kind::window ? detectors.window->detectInWindow(*grey_, job.region)
                                              : detectors.scan->detectInRegion(*grey_, job.region);
    }
  }

  void serve(int index) {
    uint64_t served = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || generation_ != served; });
        if (stopping_) return;
        served = generation_;
      }
      work(detectors_[index]);
      const std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::vector<Detectors> detectors_;  // [0]: the calling thread's
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  uint64_t generation_ = 0;  // one per run: wakes the helpers
  size_t busy_ = 0;          // helpers still working on this run
  bool stopping_ = false;
  // The current run's input and output, set under the mutex before the helpers wake.
  const cv::Mat* grey_ = nullptr;
  const std::vector<Job>* jobs_ = nullptr;
  std::vector<std::vector<TagDetection>>* found_ = nullptr;
  std::atomic<size_t> next_{0};
};

namespace {

void validate(const TrackingSettings& s) {
  if (s.scan_sweep_frames < 1) throw std::invalid_argument("scan_sweep_frames: must be >= 1");
  if (s.scan_min_contrast < 0 || s.scan_min_contrast > 255)
    throw std::invalid_argument("scan_min_contrast: must be 0..255 grey levels");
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
  auto pool = std::make_unique<WindowPool>(detector, tracking);
  std::vector<std::vector<cv::Rect>> tiles;
  for (const CameraModel& camera : cameras_) tiles.push_back(scanTiles(camera, tracking));
  pool_ = std::move(pool);
  scan_tiles_ = std::move(tiles);
  detector_ = detector;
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

cv::Rect Localiser::widenedWindow(int camera, const Track& track, double stamp,
                                  const cv::Rect& window) const {
  if (window.empty()) return {};
  const double reach = tracking_.max_speed * (stamp - track.last.stamp);  // m
  const std::array<Eigen::Vector3d, 4> corners =
      tagCorners(mounts_.at(track.tag_id), track.last.base_link);
  const Eigen::Vector3d middle = (corners[0] + corners[1] + corners[2] + corners[3]) / 4;
  const CameraModel& model = cameras_[camera];
  const std::optional<Eigen::Vector2d> here = model.project(middle),
                                       there = model.project(middle + Eigen::Vector3d(reach, 0, 0));
  if (!here || !there) return {};
  const int grow = static_cast<int>(std::ceil((*there - *here).norm()));
  const cv::Rect image(0, 0, model.intrinsics().width, model.intrinsics().height);
  return cv::Rect(window.x - grow, window.y - grow, window.width + 2 * grow,
                  window.height + 2 * grow) &
         image;
}

// Tiles whose cores cut the image into a grid of scan_sweep_frames x threads cells, as
// near square as that count allows, each widened on every side by half the largest window
// a tag anywhere in the image needs: a tag whose window fits in the image lies wholly in the
// tile of the core holding its centre.
std::vector<cv::Rect> Localiser::scanTiles(const CameraModel& camera,
                                           const TrackingSettings& tracking) const {
  const int width = camera.intrinsics().width, height = camera.intrinsics().height;
  // The largest pixel extent of a tag, any heading, over a grid of image points.
  double tag_extent = 0.0;
  constexpr int kSamples = 9;
  for (const auto& [id, mount] : mounts_) {
    for (int i = 0; i < kSamples; ++i) {
      for (int j = 0; j < kSamples; ++j) {
        const Eigen::Vector2d pixel((width - 1) * i / (kSamples - 1.0),
                                    (height - 1) * j / (kSamples - 1.0));
        const std::optional<Eigen::Vector3d> middle = camera.intersectPlane(pixel, mount.height);
        if (!middle) continue;
        Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
        constexpr int kAngles = 16;
        for (int a = 0; a < kAngles; ++a) {
          const double angle = 2.0 * M_PI * a / kAngles, radius = mount.size * M_SQRT1_2;
          const std::optional<Eigen::Vector2d> p = camera.project(
              *middle + radius * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
          if (!p) continue;
          lo = lo.cwiseMin(*p), hi = hi.cwiseMax(*p);
        }
        if ((hi - lo).allFinite()) tag_extent = std::max(tag_extent, (hi - lo).maxCoeff());
      }
    }
  }
  const int overlap = static_cast<int>(std::ceil((tag_extent + 2.0 * tracking.window_margin) / 2));
  const int count = tracking.scan_sweep_frames * tracking.threads;
  int columns = count, rows = 1;
  for (int c = 1; c <= count; ++c) {
    if (count % c) continue;
    const auto squareness = [&](int cols) {
      return std::abs(std::log((double(width) / cols) / (double(height) * cols / count)));
    };
    if (squareness(c) < squareness(columns)) columns = c, rows = count / c;
  }
  std::vector<cv::Rect> tiles;
  const cv::Rect image(0, 0, width, height);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const cv::Point top_left(width * c / columns - overlap, height * r / rows - overlap);
      const cv::Point bottom_right(width * (c + 1) / columns + overlap,
                                   height * (r + 1) / rows + overlap);
      tiles.push_back(cv::Rect(top_left, bottom_right) & image);
    }
  }
  return tiles;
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
  // One run of the pool: a window per tracked tag, then this frame's scan tiles.
  using Job = WindowPool::Job;
  std::vector<Job> jobs;
  std::vector<int> window_ids;
  for (const auto& [id, track] : state.tracks) {
    window_ids.push_back(id);
    jobs.push_back({WindowPool::Kind::window, predictedWindow(camera, track, stamp)});
  }
  const std::vector<cv::Rect>& tiles = scan_tiles_[camera];
  const size_t per_frame = tiles.size() / tracking_.scan_sweep_frames;
  const size_t first_tile =
      state.frames == 0 ? 0 : state.frames % tracking_.scan_sweep_frames * per_frame;
  const size_t end_tile = state.frames == 0 ? tiles.size() : first_tile + per_frame;
  for (size_t t = first_tile; t < end_tile; ++t)
    jobs.push_back({WindowPool::Kind::scan_tile, tiles[t]});
  stats.full_scan = end_tile - first_tile == tiles.size();
  stats.scan_tiles = static_cast<int>(end_tile - first_tile);
  ++state.frames;
  const std::vector<std::vector<TagDetection>> found = pool_->run(grey, jobs);

  std::map<int, TagDetection> seen;  // by tag id
  for (size_t i = 0; i < window_ids.size(); ++i) {
    const cv::Rect& window = jobs[i].region;
    const Eigen::Vector2d middle(window.x + window.width / 2.0, window.y + window.height / 2.0);
    if (std::optional<TagDetection> d = pick(found[i], window_ids[i], middle))
      seen[window_ids[i]] = *d;
  }
  // A tracked tag its window missed (a misprediction, a jolt) is looked for once more, in
  // the window widened by as far as it can have gone at max_speed since it was last seen.
  std::vector<Job> widened;
  std::vector<int> widened_ids;
  for (size_t i = 0; i < window_ids.size(); ++i) {
    if (seen.count(window_ids[i])) continue;
    const cv::Rect window =
        widenedWindow(camera, state.tracks.at(window_ids[i]), stamp, jobs[i].region);
    if (window.empty()) continue;
    widened.push_back({WindowPool::Kind::window, window});
    widened_ids.push_back(window_ids[i]);
  }
  const std::vector<std::vector<TagDetection>> found_wider = pool_->run(grey, widened);
  for (size_t i = 0; i < widened_ids.size(); ++i) {
    const cv::Rect& window = widened[i].region;
    const Eigen::Vector2d middle(window.x + window.width / 2.0, window.y + window.height / 2.0);
    if (std::optional<TagDetection> d = pick(found_wider[i], widened_ids[i], middle))
      seen[widened_ids[i]] = *d;
  }
  // The scan's finds of tags no window saw, refined in full-resolution windows so that every
  // pose comes from a window detection. Tiles overlap: a find within 2 px of an earlier one
  // of its id is the same tag. Other finds of one id (a reflection, a misread, a lens
  // folding its image edge back) are tried clearest decode first; the first to give a pose
  // on the floor is kept.
  std::map<int, std::vector<TagDetection>> finds;  // by tag id
  std::set<int> unknown;
  for (size_t i = window_ids.size(); i < jobs.size(); ++i) {
    for (const TagDetection& d : found[i]) {
      if (!mounts_.count(d.id)) {
        unknown.insert(d.id);
        continue;
      }
      if (seen.count(d.id)) continue;
      std::vector<TagDetection>& same_id = finds[d.id];
      const bool repeated = std::any_of(same_id.begin(), same_id.end(), [&](const TagDetection& e) {
        return (e.centre - d.centre).norm() <= 2.0;
      });
      if (!repeated) same_id.push_back(d);
    }
  }
  stats.unknown.assign(unknown.begin(), unknown.end());
  std::vector<Job> refine;
  for (auto& [id, candidates] : finds) {
    std::sort(candidates.begin(), candidates.end(),
              [](const TagDetection& a, const TagDetection& b) {
                return a.decision_margin > b.decision_margin;
              });
    for (const TagDetection& d : candidates)
      refine.push_back({WindowPool::Kind::window, boxAround(d.corners, tracking_.window_margin)});
  }
  const std::vector<std::vector<TagDetection>> refined = pool_->run(grey, refine);
  size_t r = 0;
  for (const auto& [id, candidates] : finds) {
    for (const TagDetection& d : candidates) {
      const std::optional<TagDetection> window = pick(refined[r++], id, d.centre);
      if (!seen.count(id) && window && robotPoseFromTag(cameras_[camera], *window, mounts_.at(id)))
        seen[id] = *window;
    }
  }
  stats.windows = static_cast<int>(window_ids.size() + widened.size() + refine.size());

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
    else
      stats.found.push_back(id);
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
