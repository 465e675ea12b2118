// Re-acquisition on rendered frames (issue 17, must show): robots drive to and fro under
// the synthetic overhead camera; one robot's tag is hidden for 3 frames, during which the
// robot is carried to another place, then shown for 10, six times over. Every frame the
// hidden robot has no pose (lost at once, never a stale pose), every other robot keeps its
// pose from its window, and the hidden one is found again within the bound the issue sets
// (6 frames at 1280x720 with 5 robots, 15 at 1920x1080 with 50) and within one sweep of
// the scan. The scan is spread over frames as tiles, so what is found when depends on the
// frames only: no timing enters the test.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/localisation/localiser.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace loc = mvpc::localisation;
using mvpc::path::PlanarPose;
using mvpc::sim::RobotView;

namespace {

// The testbed's camera (calibration/: 1280x720, f = 480 px, mild barrel distortion, 3 m
// above the arena's centre looking down), or the same lens on a 1.5 times finer sensor:
// 12 cm tags are about 20 px at 1280x720 and 30 px at 1920x1080.
struct Camera {
  loc::CameraIntrinsics intrinsics;
  loc::CameraExtrinsics extrinsics;
};

Camera testbedCamera(double scale) {
  const std::string dir = std::string(MVPC_SOURCE_DIR) + "/calibration/";
  Camera c{loc::loadIntrinsics(dir + "overhead_intrinsics.yaml"),
           loc::loadExtrinsics(dir + "overhead_extrinsics.yaml")};
  c.intrinsics.width = static_cast<int>(std::lround(c.intrinsics.width * scale));
  c.intrinsics.height = static_cast<int>(std::lround(c.intrinsics.height * scale));
  // Pixel centres at integers: the optical centre (cx + 0.5) scales, not cx.
  c.intrinsics.camera_matrix.topRows<2>() *= scale;
  c.intrinsics.camera_matrix(0, 2) += 0.5 * (scale - 1.0);
  c.intrinsics.camera_matrix(1, 2) += 0.5 * (scale - 1.0);
  return c;
}

// A place in view (x, y in 0.35..4.15 m) at least 0.45 m from every robot's centre.
PlanarPose clearPlace(const std::vector<PlanarPose>& others, std::mt19937& rng) {
  std::uniform_real_distribution<double> where(0.35, 4.15), angle(-M_PI, M_PI);
  for (;;) {
    const PlanarPose p{where(rng), where(rng), angle(rng)};
    bool clear = true;
    for (const PlanarPose& o : others) clear = clear && std::hypot(o.x - p.x, o.y - p.y) >= 0.45;
    if (clear) return p;
  }
}

struct Case {
  int width, height, robots, bound;
};

class Reacquisition : public ::testing::TestWithParam<Case> {};

TEST_P(Reacquisition, HiddenTagIsLostAtOnceAndFoundWithinTheBound) {
  const Case c = GetParam();
  const Camera camera = testbedCamera(c.width / 1280.0);
  ASSERT_EQ(camera.intrinsics.height, c.height);
  mvpc::sim::RenderSettings render;
  render.blur_sigma = 0.5;
  render.noise_sigma = 2.0;
  const mvpc::sim::OverheadCameraRenderer renderer(camera.intrinsics, camera.extrinsics, render,
                                                   mvpc::scenario::Arena{});
  std::mt19937 rng(17);
  std::vector<PlanarPose> centres;
  while (static_cast<int>(centres.size()) < c.robots) centres.push_back(clearPlace(centres, rng));
  mvpc::scenario::Scenario scenario;
  std::vector<RobotView> views;
  for (int i = 0; i < c.robots; ++i) {
    RobotView v;
    v.robot_id = i + 1;
    v.mount = {i, 0.12, 0.15, 0.02, -0.015, 0.1};  // id, size, height, x, y, yaw
    views.push_back(v);
    mvpc::scenario::Robot robot;
    robot.id = v.robot_id;
    robot.tag = v.mount;
    scenario.robots.push_back(robot);
  }
  const loc::TrackingSettings tracking;
  ASSERT_LE(tracking.scan_sweep_frames, c.bound);
  loc::Localiser localiser(scenario, {loc::CameraModel(camera.intrinsics, camera.extrinsics)},
                           loc::DetectorSettings{}, tracking);

  // Robot 1 hidden on frames 13 k + 1 .. 13 k + 3: it reappears on frames 13 k + 4, at every
  // phase of a 6-frame sweep over k = 0..5 (13 = 1 mod 6).
  constexpr int kCycle = 13, kHidden = 3, kCycles = 6;
  const auto hidden = [](int frame) {
    const int phase = frame % kCycle;
    return phase >= 1 && phase <= kHidden;
  };
  int reappeared = -1;  // frame robot 1 became visible again, while not yet found
  int refound = 0;
  for (int k = 0; k < kCycle * kCycles; ++k) {
    if (k % kCycle == 1) {  // carried elsewhere while its tag is hidden
      std::vector<PlanarPose> others(centres.begin() + 1, centres.end());
      centres[0] = clearPlace(others, rng);
    }
    const double t = k / 60.0;
    for (int i = 0; i < c.robots; ++i) {  // 0.1 m to and fro along the heading, 0.25 m/s peak
      const double along = 0.1 * std::sin(2.5 * t + i);
      views[i].pose = {centres[i].x + along * std::cos(centres[i].yaw),
                       centres[i].y + along * std::sin(centres[i].yaw),
                       centres[i].yaw + 0.2 * std::sin(0.5 * t + i)};
      views[i].tag_visible = !(i == 0 && hidden(k));
    }
    const loc::LocalisedFrame out =
        localiser.processFrame(0, renderer.render(views, static_cast<unsigned>(k)), t);
    std::map<int, const loc::RobotObservation*> by_robot;
    for (const loc::RobotObservation& o : out.observations) by_robot[o.robot_id] = &o;
    for (int i = 1; i < c.robots; ++i) {  // the others: on time, from their windows
      ASSERT_TRUE(by_robot.count(i + 1)) << "frame " << k << ": robot " << i + 1 << " not seen";
      EXPECT_NEAR(by_robot[i + 1]->pose.base_link.x, views[i].pose.x, 0.005);
      EXPECT_NEAR(by_robot[i + 1]->pose.base_link.y, views[i].pose.y, 0.005);
    }
    if (hidden(k)) {
      EXPECT_FALSE(by_robot.count(1)) << "frame " << k << ": a pose for a hidden tag";
      if (k % kCycle == 1) {
        EXPECT_EQ(out.stats.lost, std::vector<int>{0}) << "frame " << k;
      }
      continue;
    }
    if (k % kCycle == kHidden + 1) reappeared = k;
    if (reappeared < 0) {
      EXPECT_TRUE(by_robot.count(1)) << "frame " << k << ": robot 1 lost while in view";
      continue;
    }
    if (!by_robot.count(1)) {
      ASSERT_LT(k - reappeared + 1, c.bound) << "not found by frame " << k;
      continue;
    }
    EXPECT_LE(k - reappeared + 1, tracking.scan_sweep_frames) << "frame " << k;
    EXPECT_EQ(out.stats.found, std::vector<int>{0}) << "frame " << k;
    EXPECT_NEAR(by_robot[1]->pose.base_link.x, views[0].pose.x, 0.005) << "frame " << k;
    EXPECT_NEAR(by_robot[1]->pose.base_link.y, views[0].pose.y, 0.005) << "frame " << k;
    reappeared = -1;
    ++refound;
  }
  EXPECT_EQ(refound, kCycles);
}

INSTANTIATE_TEST_SUITE_P(Issue17, Reacquisition,
                         ::testing::Values(Case{1280, 720, 5, 6}, Case{1920, 1080, 50, 15}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::to_string(info.param.width) + "x" +
                                  std::to_string(info.param.height) + "_" +
                                  std::to_string(info.param.robots) + "robots";
                         });

}  // namespace
