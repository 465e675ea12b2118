// bench_localiser [--frames N] [--margin PX] [--degraded-frames M]
// Times the AprilTag localiser on frames of the synthetic overhead camera (sim module): one
// camera 3 m above the centre of the 4.5 m x 4.5 m arena looking straight down, 160 px/m on
// the floor at 1280x720 (focal 480 px; 720 px at 1920x1080), tag36h11 12 cm tags at 0.15 m,
// robots at random poses (>= 0.4 m apart) driving to and fro at up to 0.25 m/s, 60 Hz
// frames with blur 0.5 px and sensor noise 2 grey levels. Robot 1's tag is hidden for 20
// frames in every 61 (from frame 30 on), so that the run has losses and re-acquisitions at
// every phase of the scan's sweep.
// First the machine: cores and load average (before and after: other processes on the
// cores show in every timing). For 5 and 50 robots at both sizes it prints, as median, p99
// and max per frame: full-frame AprilTag at decimation 1 and 2 (2 threads, every 10th
// frame); the localiser over ALL frames (its scan tiles beside the windows, the first frame
// scanning every tile, re-acquisitions included), its frames with a re-acquisition, and the
// same frames through a localiser whose scan is all but off (tracking only); each with the
// share of robots found and the position RMS against the renderer's truth, and the
// localiser's CPU time per frame (all its threads). Then the re-acquisition delay (frames
// from the tag's first visible frame to its first pose, 1 = at once) and how closely a
// tracking window's corners match full-frame decimation 1 on the same frame. Last, single
// frames with no prior (a new localiser per frame) under degradations applied with plain
// OpenCV to rendered 1280x720 frames (20 robots each): motion blur along a random direction,
// a bar across one side of every tag, a 2:1 lighting gradient, vignetting, and a lens with
// k1 = -0.3 rendered and calibrated; the localiser beside AprilTag's own full-frame
// detection (decimation 1): share of robots found, position and heading RMS, false
// detections (a pose over 5 cm off, or a tag id on no robot). Built with the project, never
// run as a test.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/localisation/localiser.h"
#include "mvpc_testbed/sim/overhead_camera.h"

using namespace mvpc;
using Clock = std::chrono::steady_clock;
using eval::percentile;

namespace {

constexpr double kFrameRate = 60.0;  // Hz
constexpr double kSpeed = 0.25;      // m/s, the fastest robot of five_robots.yaml

struct Camera {
  localisation::CameraIntrinsics intrinsics;
  localisation::CameraExtrinsics extrinsics;
};

Camera downwardCamera(int width, int height) {
  Camera c;
  const double f = 480.0 * height / 720.0;
  c.intrinsics.camera_name = c.extrinsics.camera_name = "overhead";
  c.intrinsics.width = width;
  c.intrinsics.height = height;
  c.intrinsics.camera_matrix << f, 0, (width - 1) / 2.0, 0, f, (height - 1) / 2.0, 0, 0, 1;
  c.intrinsics.distortion = {0, 0, 0, 0, 0};
  Eigen::Matrix3d arena_from_optical;  // optical x = arena x, y = -arena y, z down
  arena_from_optical << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  c.extrinsics.arena_from_optical.linear() = arena_from_optical;
  c.extrinsics.arena_from_optical.translation() = Eigen::Vector3d(2.25, 2.25, 3.0);
  return c;
}

// Each robot drives back and forth along its heading (0.1 m each way, up to 0.25 m/s) and
// sways its heading, so that it stays clear of its neighbours and in view.
struct Robot {
  sim::RobotView view;
  path::PlanarPose centre;
  double phase = 0.0;  // rad
};

constexpr double kAmplitude = 0.1;             // m
constexpr double kRate = kSpeed / kAmplitude;  // rad/s

std::vector<Robot> placeRobots(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> where(0.35, 4.15), angle(-M_PI, M_PI);
  std::vector<Robot> robots;
  while (static_cast<int>(robots.size()) < count) {
    const path::PlanarPose p{where(rng), where(rng), angle(rng)};
    bool clear = true;
    for (const Robot& r : robots)
      clear = clear && std::hypot(r.centre.x - p.x, r.centre.y - p.y) >= 0.4;
    if (!clear) continue;
    Robot r;
    r.centre = r.view.pose = p;
    r.phase = angle(rng);
    r.view.robot_id = static_cast<int>(robots.size()) + 1;
    r.view.mount.id = static_cast<int>(robots.size());
    r.view.mount.size = 0.12;
    r.view.mount.height = 0.15;
    robots.push_back(r);
  }
  return robots;
}

void moveTo(std::vector<Robot>& robots, double t) {
  for (Robot& r : robots) {
    const double along = kAmplitude * std::sin(kRate * t + r.phase);
    r.view.pose.x = r.centre.x + along * std::cos(r.centre.yaw);
    r.view.pose.y = r.centre.y + along * std::sin(r.centre.yaw);
    r.view.pose.yaw = r.centre.yaw + 0.2 * std::sin(0.5 * t + r.phase);
  }
}

struct Sample {
  std::vector<double> ms;
  double cpu_ms = 0.0;  // summed over the frames
  double sum_sq = 0.0;
  long poses = 0, expected = 0;
  void addPose(const path::PlanarPose& estimate, const path::PlanarPose& truth) {
    sum_sq += std::pow(estimate.x - truth.x, 2) + std::pow(estimate.y - truth.y, 2);
    ++poses;
  }
};

void printRow(const std::string& label, const Sample& s) {
  if (s.ms.empty()) {
    std::printf("  %-32s %8s\n", label.c_str(), "(none)");
    return;
  }
  std::printf("  %-32s %8.2f %8.2f %8.2f %6zu %9.1f %9.2f", label.c_str(), percentile(s.ms, 0.5),
              percentile(s.ms, 0.99), *std::max_element(s.ms.begin(), s.ms.end()), s.ms.size(),
              s.expected ? 100.0 * s.poses / s.expected : 0.0,
              s.poses ? 1e3 * std::sqrt(s.sum_sq / s.poses) : -1.0);
  if (s.cpu_ms > 0.0) std::printf(" %9.2f", s.cpu_ms / s.ms.size());
  std::printf("\n");
}

double millisecondsSince(Clock::time_point begin) {
  return std::chrono::duration<double, std::milli>(Clock::now() - begin).count();
}

// CPU time of the whole process (every thread), ms.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

std::string loadAverage() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

// Robot 1's tag: hidden on frames 30 + 61 k .. 49 + 61 k.
bool tagHidden(int frame) { return frame >= 30 && (frame - 30) % 61 < 20; }

void runCase(int width, int height, int robot_count, int frames, double margin) {
  const Camera camera = downwardCamera(width, height);
  sim::RenderSettings render;
  render.blur_sigma = 0.5;
  render.noise_sigma = 2.0;
  const scenario::Arena arena;
  const sim::OverheadCameraRenderer renderer(camera.intrinsics, camera.extrinsics, render, arena);
  const localisation::CameraModel model(camera.intrinsics, camera.extrinsics);

  std::vector<Robot> robots = placeRobots(robot_count, 7);
  scenario::Scenario sc;
  for (const Robot& r : robots) {
    scenario::Robot robot;
    robot.id = r.view.robot_id;
    robot.tag = r.view.mount;
    sc.robots.push_back(robot);
  }
  std::map<int, const scenario::TagMount*> mount_of_tag;
  for (const scenario::Robot& r : sc.robots) mount_of_tag[r.tag.id] = &r.tag;

  localisation::DetectorSettings decimation1, decimation2;
  decimation2.decimation = 2.0;
  localisation::TagDetector raw1(decimation1), raw2(decimation2);
  localisation::TrackingSettings tracking;
  tracking.window_margin = margin;
  localisation::Localiser localiser(sc, {model}, decimation1, tracking);
  localisation::TrackingSettings tracking_only = tracking;
  tracking_only.scan_sweep_frames = 100000;  // after the first frame, tiles of a few pixels
  localisation::Localiser tracker(sc, {model}, decimation1, tracking_only);

  Sample raw_1, raw_2, all, reacquiring, tracked;
  std::vector<double> delays;  // frames from the hidden tag's return to its first pose
  int returned = -1;           // frame the hidden tag came back, while not yet found
  double worst_window_px = 0.0;
  long compared = 0, within = 0;  // tags compared, and with all corners within 0.05 px
  constexpr int kRawEvery = 10;   // full-frame raw detection on every 10th frame (slow)
  for (int k = 0; k < frames; ++k) {
    moveTo(robots, k / kFrameRate);
    std::vector<sim::RobotView> views;
    for (const Robot& r : robots) views.push_back(r.view);
    views[0].tag_visible = !tagHidden(k);
    const cv::Mat image = renderer.render(views, static_cast<unsigned>(k));
    std::map<int, path::PlanarPose> truth;  // by robot id
    for (const Robot& r : robots) truth[r.view.robot_id] = r.view.pose;
    const long expected = robot_count - (views[0].tag_visible ? 0 : 1);

    const double cpu_before = processCpuMs();
    const localisation::LocalisedFrame out = localiser.processFrame(0, image, k / kFrameRate);
    const double cpu = processCpuMs() - cpu_before;
    bool robot1_seen = false;
    for (Sample* s : {&all, out.stats.found.empty() || k == 0 ? nullptr : &reacquiring}) {
      if (s == nullptr) continue;
      s->ms.push_back(1e3 * out.stats.seconds);
      s->cpu_ms += cpu;
      s->expected += expected;
      for (const localisation::RobotObservation& o : out.observations)
        s->addPose(o.pose.base_link, truth.at(o.robot_id));
    }
    for (const localisation::RobotObservation& o : out.observations)
      robot1_seen = robot1_seen || o.robot_id == 1;
    if (k > 0 && !tagHidden(k) && tagHidden(k - 1)) returned = k;
    if (returned >= 0 && robot1_seen) {
      delays.push_back(k - returned + 1);
      returned = -1;
    }

    const double cpu_tracker = processCpuMs();
    const localisation::LocalisedFrame only = tracker.processFrame(0, image, k / kFrameRate);
    if (k > 0) {
      tracked.ms.push_back(1e3 * only.stats.seconds);
      tracked.cpu_ms += processCpuMs() - cpu_tracker;
      tracked.expected += expected;
      for (const localisation::RobotObservation& o : only.observations)
        tracked.addPose(o.pose.base_link, truth.at(o.robot_id));
    }

    if (k % kRawEvery == 0) {
      for (auto [detector, sample] : {std::pair{&raw1, &raw_1}, std::pair{&raw2, &raw_2}}) {
        const Clock::time_point begin = Clock::now();
        const std::vector<localisation::TagDetection> found = detector->detect(image);
        sample->ms.push_back(millisecondsSince(begin));
        sample->expected += expected;
        for (const localisation::TagDetection& d : found) {
          const auto mount = mount_of_tag.find(d.id);
          if (mount == mount_of_tag.end()) continue;
          const auto pose = localisation::robotPoseFromTag(model, d, *mount->second);
          if (pose) sample->addPose(pose->base_link, truth.at(d.id + 1));
          if (detector != &raw1 || out.stats.full_scan) continue;
          for (const localisation::RobotObservation& o : out.observations) {
            if (o.detection.id != d.id) continue;
            double worst = 0.0;
            for (int c = 0; c < 4; ++c)
              worst = std::max(worst, (o.detection.corners[c] - d.corners[c]).norm());
            worst_window_px = std::max(worst_window_px, worst);
            ++compared;
            if (worst <= 0.05) ++within;
          }
        }
      }
    }
  }
  std::printf(
      "\n%dx%d, %d robots, %d frames at %.0f Hz, window margin %.0f px, scan sweep %d frames"
      " (%d tiles a frame)\n",
      width, height, robot_count, frames, kFrameRate, margin, tracking.scan_sweep_frames,
      tracking.threads);
  std::printf("  %-32s %8s %8s %8s %6s %9s %9s %9s\n", "per frame", "median", "p99", "max",
              "frames", "found %", "pos RMS", "CPU");
  std::printf("  %-32s %8s %8s %8s %6s %9s %9s %9s\n", "", "ms", "ms", "ms", "", "", "mm", "ms");
  printRow("full frame, decimation 1", raw_1);
  printRow("full frame, decimation 2", raw_2);
  printRow("localiser, ALL frames", all);
  printRow("localiser, re-acquisition frames", reacquiring);
  printRow("tracking only (scan all but off)", tracked);
  if (delays.empty())
    std::printf("  re-acquisition: none\n");
  else
    std::printf("  re-acquisition of the hidden tag: %zu times, median %.0f, max %.0f frames\n",
                delays.size(), percentile(delays, 0.5),
                *std::max_element(delays.begin(), delays.end()));
  std::printf("  windows vs full frame (dec 1): %ld of %ld tags within 0.05 px, largest %.4f px\n",
              within, compared, worst_window_px);
}

// A uniform motion blur of `length_px` along a random direction: the kernel is the segment,
// splatted bilinearly from 64 points per pixel of length.
void motionBlur(cv::Mat& image, double length_px, std::mt19937& rng) {
  const double angle = std::uniform_real_distribution<double>(0.0, M_PI)(rng);
  const int size = 2 * static_cast<int>(std::ceil(length_px / 2)) + 3;
  cv::Mat kernel = cv::Mat::zeros(size, size, CV_64F);
  const int points = 64 * static_cast<int>(std::ceil(length_px));
  for (int i = 0; i < points; ++i) {
    const double along = length_px * ((i + 0.5) / points - 0.5);
    const double x = size / 2 + along * std::cos(angle), y = size / 2 + along * std::sin(angle);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    kernel.at<double>(y0, x0) += (1 - fx) * (1 - fy);
    kernel.at<double>(y0, x0 + 1) += fx * (1 - fy);
    kernel.at<double>(y0 + 1, x0) += (1 - fx) * fy;
    kernel.at<double>(y0 + 1, x0 + 1) += fx * fy;
  }
  kernel /= cv::sum(kernel)[0];
  cv::filter2D(image, image, -1, kernel);
}

// A dark bar (a cable, an arm) 20 % of a side wide, across the middle of one side of every
// tag, from outside its white ring to 30 % of the way in.
void occlusionBar(cv::Mat& image, const std::vector<sim::TagTruth>& tags, std::mt19937&) {
  for (const sim::TagTruth& t : tags) {
    const Eigen::Vector2d a = t.corners[0], b = t.corners[1];
    const Eigen::Vector2d middle = (a + b) / 2, along = (b - a) / 2 * 0.2,
                          inward = (t.centre - middle) * 0.6, outward = -(t.centre - middle) * 0.4;
    std::vector<cv::Point> bar;
    for (const Eigen::Vector2d& p :
         std::array<Eigen::Vector2d, 4>{middle - along + outward, middle + along + outward,
                                        middle + along + inward, middle - along + inward})
      bar.emplace_back(cvRound(p.x()), cvRound(p.y()));
    cv::fillConvexPoly(image, bar, cv::Scalar(45), cv::LINE_AA);
  }
}

// Light falling linearly from full at the left edge to half at the right.
void lightingGradient(cv::Mat& image, const std::vector<sim::TagTruth>&, std::mt19937&) {
  cv::Mat gain(image.size(), CV_32F);
  for (int c = 0; c < image.cols; ++c) gain.col(c).setTo(1.0 - 0.5 * c / (image.cols - 1.0));
  cv::Mat lit;
  image.convertTo(lit, CV_32F);
  cv::multiply(lit, gain, lit);
  lit.convertTo(image, CV_8U);
}

// cos^4 falloff of a lens whose half-diagonal is seen at 40 degrees: 0.34 in the corners.
void vignetting(cv::Mat& image, const std::vector<sim::TagTruth>&, std::mt19937&) {
  const double half_diagonal = std::hypot(image.cols, image.rows) / 2;
  const double f = half_diagonal / std::tan(40.0 * M_PI / 180.0);
  cv::Mat gain(image.size(), CV_32F);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      gain.at<float>(r, c) = static_cast<float>(std::pow(
          std::cos(std::atan(std::hypot(c - image.cols / 2.0, r - image.rows / 2.0) / f)), 4));
  cv::Mat lit;
  image.convertTo(lit, CV_32F);
  cv::multiply(lit, gain, lit);
  lit.convertTo(image, CV_8U);
}

struct Accuracy {
  long found = 0, expected = 0, false_detections = 0;
  double sum_sq_position = 0.0, sum_sq_heading = 0.0;
  // `truth`: every robot's pose; `counted`: the robots whose tag is to be found.
  void add(int robot_id, const path::PlanarPose& estimate,
           const std::map<int, path::PlanarPose>& truth, const std::set<int>& counted) {
    const auto t = truth.find(robot_id);
    const double off = t == truth.end()
                           ? INFINITY
                           : std::hypot(estimate.x - t->second.x, estimate.y - t->second.y);
    if (off > 0.05) {
      ++false_detections;
      return;
    }
    if (!counted.count(robot_id)) return;  // right, but not asked for
    ++found;
    sum_sq_position += off * off;
    sum_sq_heading += std::pow(std::remainder(estimate.yaw - t->second.yaw, 2 * M_PI), 2);
  }
  void print(const char* who) const {
    std::printf(" %-9s %6.1f %7.3f %7.3f %5ld", who, expected ? 100.0 * found / expected : 0.0,
                found ? 1e3 * std::sqrt(sum_sq_position / found) : -1.0,
                found ? std::sqrt(sum_sq_heading / found) * 180 / M_PI : -1.0, false_detections);
  }
};

void runDegradations(int frames) {
  constexpr int kRobots = 20;
  struct Row {
    std::string label;
    double k1;  // rendered and calibrated
    std::function<void(cv::Mat&, const std::vector<sim::TagTruth>&, std::mt19937&)> degrade;
  };
  const auto blur = [](double px) {
    return [px](cv::Mat& image, const std::vector<sim::TagTruth>&, std::mt19937& rng) {
      motionBlur(image, px, rng);
    };
  };
  // Degradations applied with OpenCV to the rendered frame; `tags` are its truth.
  const std::vector<Row> rows = {
      {"clean", 0.0, nullptr},
      {"motion blur 2 px", 0.0, blur(2)},
      {"motion blur 4 px (1.6 cells)", 0.0, blur(4)},
      {"motion blur 5 px", 0.0, blur(5)},
      {"motion blur 8 px (3.2 cells)", 0.0, blur(8)},
      {"bar over 20 % of one side", 0.0, occlusionBar},
      {"lighting gradient 2:1", 0.0, lightingGradient},
      {"vignetting (cos^4, 40 deg)", 0.0, vignetting},
      {"k1 = -0.3, calibrated", -0.3, nullptr},
  };
  std::printf("\nsingle frames, no prior: 1280x720, %d robots a frame, %d frames a row\n", kRobots,
              frames);
  std::printf("  %-30s %-9s %6s %7s %7s %5s %-9s %6s %7s %7s %5s\n", "", "", "found", "pos",
              "heading", "false", "", "found", "pos", "heading", "false");
  std::printf("  %-30s %-9s %6s %7s %7s %5s %-9s %6s %7s %7s %5s\n", "", "", "%", "mm", "deg", "",
              "", "%", "mm", "deg", "");
  for (const Row& row : rows) {
    Camera camera = downwardCamera(1280, 720);
    camera.intrinsics.distortion = {row.k1, 0, 0, 0, 0};
    sim::RenderSettings render;
    render.blur_sigma = 0.5;
    render.noise_sigma = 2.0;
    const sim::OverheadCameraRenderer renderer(camera.intrinsics, camera.extrinsics, render,
                                               scenario::Arena{});
    const localisation::CameraModel model(camera.intrinsics, camera.extrinsics);
    localisation::TagDetector apriltag(localisation::DetectorSettings{});
    Accuracy by_localiser, by_apriltag;
    std::mt19937 rng(5);
    for (int f = 0; f < frames; ++f) {
      std::vector<Robot> robots = placeRobots(kRobots, 100 + f);
      scenario::Scenario sc;
      std::vector<sim::RobotView> views;
      std::map<int, path::PlanarPose> truth;  // by robot id
      std::map<int, int> robot_of_tag;
      for (const Robot& r : robots) {
        views.push_back(r.view);
        scenario::Robot robot;
        robot.id = r.view.robot_id;
        robot.tag = r.view.mount;
        sc.robots.push_back(robot);
        robot_of_tag[r.view.mount.id] = r.view.robot_id;
      }
      std::vector<sim::TagTruth> tags;
      cv::Mat image = renderer.render(views, static_cast<unsigned>(f), &tags);
      // Counted: tags wholly in view and, with distortion, inside the radius where the lens
      // maps one to one (r^2 < 1 / (3 |k1|); beyond it the polynomial folds back).
      std::set<int> counted;
      for (const sim::RobotView& v : views) truth[v.robot_id] = v.pose;
      const Eigen::Isometry3d optical_from_arena = camera.extrinsics.arena_from_optical.inverse();
      for (const sim::TagTruth& t : tags) {
        bool inside = true;
        for (double cx : {-0.5, 0.5}) {
          for (double cy : {-0.5, 0.5}) {
            const Eigen::Vector3d p = optical_from_arena * t.arena_from_tag *
                                      Eigen::Vector3d(cx * t.size, cy * t.size, 0);
            const double r2 = (p.x() * p.x() + p.y() * p.y()) / (p.z() * p.z());
            inside = inside && (row.k1 == 0.0 || r2 < 1.0 / (3.0 * std::abs(row.k1)));
          }
        }
        if (inside) counted.insert(t.robot_id);
      }
      if (row.degrade) row.degrade(image, tags, rng);
      by_localiser.expected += static_cast<long>(counted.size());
      by_apriltag.expected += static_cast<long>(counted.size());
      localisation::Localiser localiser(sc, {model}, localisation::DetectorSettings{},
                                        localisation::TrackingSettings{});
      const localisation::LocalisedFrame out = localiser.processFrame(0, image, 0.0);
      for (const localisation::RobotObservation& o : out.observations)
        by_localiser.add(o.robot_id, o.pose.base_link, truth, counted);
      by_localiser.false_detections += static_cast<long>(out.stats.unknown.size());
      for (const localisation::TagDetection& d : apriltag.detect(image)) {
        const auto robot = robot_of_tag.find(d.id);
        if (robot == robot_of_tag.end()) {
          ++by_apriltag.false_detections;
          continue;
        }
        if (const auto pose =
                localisation::robotPoseFromTag(model, d, sc.robots[robot->second - 1].tag))
          by_apriltag.add(robot->second, pose->base_link, truth, counted);
      }
    }
    std::printf("  %-30s", row.label.c_str());
    by_localiser.print("localiser");
    by_apriltag.print("AprilTag");
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300;          // per timing case (0: none)
  int degraded_frames = 10;  // per degradation (0: none)
  double margin = localisation::TrackingSettings{}.window_margin;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc) {
      frames = std::stoi(argv[++i]);
    } else if (arg == "--margin" && i + 1 < argc) {
      margin = std::stod(argv[++i]);
    } else if (arg == "--degraded-frames" && i + 1 < argc) {
      degraded_frames = std::stoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: bench_localiser [--frames N] [--margin PX] [--degraded-frames M]\n");
      return 2;
    }
  }
  std::printf("machine: %u cores, load average %s (1, 5, 15 min)\n",
              std::thread::hardware_concurrency(), loadAverage().c_str());
  try {
    if (frames > 0)
      for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
        for (int robots : {5, 50}) runCase(w, h, robots, frames, margin);
    if (degraded_frames > 0) runDegradations(degraded_frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_localiser: %s\n", e.what());
    return 1;
  }
  std::printf("\nload average at the end: %s\n", loadAverage().c_str());
  return 0;
}
