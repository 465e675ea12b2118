// Localisation accuracy on rendered frames (issue 5, must show): the synthetic overhead
// camera (projecting through OpenCV from the raw calibration) renders robots at known
// poses; TagDetector at decimation 1 and robotPoseFromTag through CameraModel recover
// them. One camera over a grid of 210 poses across the 4.5 m x 4.5 m arena, then two
// overlapping cameras fused with PoseFusion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/localisation/floor_pose.h"
#include "mvpc_testbed/localisation/fusion.h"
#include "mvpc_testbed/localisation/tag_detector.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace {

using namespace mvpc::localisation;
using mvpc::sim::OverheadCameraRenderer;
using mvpc::sim::RenderSettings;
using mvpc::sim::RobotView;
using mvpc::sim::TagTruth;

struct Camera {
  CameraIntrinsics intrinsics;
  CameraExtrinsics extrinsics;
};

// The testbed's camera (calibration/): 1280x720, f = 480 px, mild barrel distortion, 3 m
// above the arena's centre looking straight down.
Camera testbedCamera() {
  const std::string dir = std::string(MVPC_SOURCE_DIR) + "/calibration/";
  return {loadIntrinsics(dir + "overhead_intrinsics.yaml"),
          loadExtrinsics(dir + "overhead_extrinsics.yaml")};
}

// A second camera with the same lens, offset 0.45 m and 0.25 m, 0.1 m higher, tilted
// ~5 degrees and turned 3.4 degrees: its view overlaps most of the first's.
Camera offsetCamera() {
  Camera c = testbedCamera();
  c.intrinsics.camera_name = c.extrinsics.camera_name = "overhead_b";
  c.extrinsics.arena_from_optical.linear() =
      (Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(1, -1, -1).asDiagonal())
          .matrix();
  c.extrinsics.arena_from_optical.translation() = Eigen::Vector3d(2.7, 2.0, 3.1);
  return c;
}

// Imaging as a real camera would add it: slight optical blur and sensor noise, with the
// lens distortion of the intrinsics.
RenderSettings imaging() {
  RenderSettings s;
  s.distort = true;
  s.blur_sigma = 0.6;   // px
  s.noise_sigma = 2.0;  // grey levels
  return s;
}

constexpr int kColumns = 15, kRows = 14;  // 210 poses
constexpr int kFrames = 35;               // 6 robots per frame, >= 0.5 m apart

// Grid across the arena (x 0.35..4.15 m, y 0.45..4.05 m: every tag inside the testbed
// camera's 4.5 m-high view at the tag's 0.15 m height), headings by the golden angle so
// that they cover the circle evenly. Tags 12 cm, mounted off-centre and turned, so that
// undoing the mount is part of what is measured.
std::vector<RobotView> poseGrid() {
  std::vector<RobotView> robots;
  for (int j = 0; j < kRows; ++j) {
    for (int i = 0; i < kColumns; ++i) {
      const int k = j * kColumns + i;
      RobotView r;
      r.robot_id = k;
      r.pose = {0.35 + i * 3.8 / (kColumns - 1), 0.45 + j * 3.6 / (kRows - 1),
                std::remainder(k * 2.399963229728653, 2.0 * M_PI)};
      r.mount = {k, 0.12, 0.15, 0.02, -0.015, 0.1};  // id, size, height, x, y, yaw
      robots.push_back(r);
    }
  }
  return robots;
}

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

struct View {
  FloorPose pose;
  TagDetection detection;
  double corner_error_px = 0.0;  // RMS of the 4 detected corners vs the renderer's truth
};

// Per robot id: what this camera measured of it (absent when its tag was not wholly in
// view or not detected); `in_view` counts the tags the renderer reports wholly in view.
struct CameraRun {
  std::map<int, View> views;
  int in_view = 0;
};

CameraRun observe(const Camera& camera, const std::vector<RobotView>& grid) {
  OverheadCameraRenderer renderer(camera.intrinsics, camera.extrinsics, imaging(), {});
  const CameraModel model(camera.intrinsics, camera.extrinsics);
  DetectorSettings detector_settings;
  detector_settings.decimation = 1.0;
  TagDetector detector(detector_settings);
  CameraRun run;
  for (int frame = 0; frame < kFrames; ++frame) {
    std::vector<RobotView> robots;
    for (size_t k = frame; k < grid.size(); k += kFrames) robots.push_back(grid[k]);
    std::vector<TagTruth> truth;
    const cv::Mat image = renderer.render(robots, 1000 + frame, &truth);
    run.in_view += static_cast<int>(truth.size());
    std::map<int, const TagTruth*> truth_by_id;
    for (const TagTruth& t : truth) truth_by_id[t.id] = &t;
    for (const TagDetection& d : detector.detect(image)) {
      const auto t = truth_by_id.find(d.id);
      if (t == truth_by_id.end()) continue;  // partly in view: no truth to compare with
      const RobotView& robot = grid[t->second->robot_id];
      const std::optional<FloorPose> pose = robotPoseFromTag(model, d, robot.mount);
      if (!pose) continue;
      double squared = 0.0;
      for (int i = 0; i < 4; ++i) squared += (d.corners[i] - t->second->corners[i]).squaredNorm();
      run.views[robot.robot_id] = {*pose, d, std::sqrt(squared / 4.0)};
    }
  }
  return run;
}

struct Rms {
  double squared_position = 0.0, squared_heading = 0.0, squared_corner = 0.0;
  int n = 0;
  void add(const mvpc::path::PlanarPose& estimate, const mvpc::path::PlanarPose& truth,
           double corner_error_px = 0.0) {
    squared_position += std::pow(estimate.x - truth.x, 2) + std::pow(estimate.y - truth.y, 2);
    squared_heading += std::pow(wrap(estimate.yaw - truth.yaw), 2);
    squared_corner += corner_error_px * corner_error_px;
    ++n;
  }
  double position() const { return std::sqrt(squared_position / n); }
  double heading() const { return std::sqrt(squared_heading / n); }
  double corner() const { return std::sqrt(squared_corner / n); }
};

class LocalisationAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    grid_ = new std::vector<RobotView>(poseGrid());
    testbed_ = new CameraRun(observe(testbedCamera(), *grid_));
    offset_ = new CameraRun(observe(offsetCamera(), *grid_));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete testbed_;
    delete offset_;
  }
  static std::vector<RobotView>* grid_;
  static CameraRun* testbed_;
  static CameraRun* offset_;
};
std::vector<RobotView>* LocalisationAccuracy::grid_ = nullptr;
CameraRun* LocalisationAccuracy::testbed_ = nullptr;
CameraRun* LocalisationAccuracy::offset_ = nullptr;

TEST_F(LocalisationAccuracy, OneCameraOverAGridOfPosesAcrossTheArena) {
  // Every grid pose was chosen inside the view: all 210 tags wholly visible and detected.
  EXPECT_EQ(testbed_->in_view, kColumns * kRows);
  EXPECT_EQ(static_cast<int>(testbed_->views.size()), kColumns * kRows);
  ASSERT_GE(testbed_->views.size(), 200u);
  Rms rms;
  double worst_position = 0.0;
  for (const auto& [id, view] : testbed_->views) {
    const mvpc::path::PlanarPose& truth = (*grid_)[id].pose;
    rms.add(view.pose.base_link, truth, view.corner_error_px);
    worst_position = std::max(worst_position, std::hypot(view.pose.base_link.x - truth.x,
                                                         view.pose.base_link.y - truth.y));
  }
  std::printf(
      "one camera, %d poses: position RMS %.3f mm (max %.3f mm), heading RMS %.3f deg, "
      "corner RMS %.3f px\n",
      rms.n, 1e3 * rms.position(), 1e3 * worst_position, rms.heading() * 180.0 / M_PI,
      rms.corner());
  RecordProperty("position_rms_mm", std::to_string(1e3 * rms.position()));
  RecordProperty("heading_rms_deg", std::to_string(rms.heading() * 180.0 / M_PI));
  EXPECT_LE(rms.position(), 0.002);
  EXPECT_LE(rms.heading(), 0.5 * M_PI / 180.0);
  // The detector finds the corners where the renderer put them: a half-pixel convention
  // slip on either side would make this ~0.6 px.
  EXPECT_LE(rms.corner(), 0.3);
}

TEST_F(LocalisationAccuracy, TwoOverlappingCamerasFuseNoWorseThanTheBetterOne) {
  Rms testbed, offset, fused;
  for (const auto& [id, a] : testbed_->views) {
    const auto b = offset_->views.find(id);
    if (b == offset_->views.end()) continue;
    PoseFusion fusion;
    RobotObservation view_a{id, 0, 1.0, a.pose, a.detection};
    RobotObservation view_b{id, 1, 1.0, b->second.pose, b->second.detection};
    fusion.add(view_a);
    fusion.add(view_b);
    const std::optional<FusedPose> pose = fusion.fused(id, 1.0);
    ASSERT_TRUE(pose.has_value());
    EXPECT_EQ(pose->views, 2);
    const mvpc::path::PlanarPose& truth = (*grid_)[id].pose;
    testbed.add(a.pose.base_link, truth);
    offset.add(b->second.pose.base_link, truth);
    fused.add(pose->base_link, truth);
  }
  std::printf(
      "two cameras, %d poses seen by both: position RMS testbed %.3f mm, offset %.3f mm, "
      "fused %.3f mm; heading RMS %.3f / %.3f / %.3f deg\n",
      fused.n, 1e3 * testbed.position(), 1e3 * offset.position(), 1e3 * fused.position(),
      testbed.heading() * 180.0 / M_PI, offset.heading() * 180.0 / M_PI,
      fused.heading() * 180.0 / M_PI);
  ASSERT_GE(fused.n, 150);  // most of the grid is in both views
  EXPECT_LE(fused.position(), std::min(testbed.position(), offset.position()));
  EXPECT_LE(fused.heading(), std::min(testbed.heading(), offset.heading()));
}

}  // namespace
