// Arena calibration on rendered frames (issue 5, must show): the synthetic overhead camera
// renders calibration/arena_tags.yaml's reference tags from a known camera pose;
// calibrateArena recovers that pose from TagDetector's corners within 5 mm and 0.2
// degrees, and refuses, naming how many tags it saw, when too few are in view.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>

#include "mvpc_testbed/localisation/arena_calibration.h"
#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/localisation/tag_detector.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace {

using namespace mvpc::localisation;
using mvpc::sim::OverheadCameraRenderer;
using mvpc::sim::RenderSettings;

const std::string kCalibration = std::string(MVPC_SOURCE_DIR) + "/calibration/";

// Not the file's straight-down pose: 6 cm and 7 cm off the centre, 5 cm low, tilted about
// 1.5 degrees and turned 2 degrees, so a solver that returned the nominal pose would fail.
CameraExtrinsics knownPose() {
  CameraExtrinsics ex;
  ex.camera_name = "overhead";
  ex.arena_from_optical.linear() = (Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(-0.015, Eigen::Vector3d::UnitY()) *
                                    Eigen::Vector3d(1, -1, -1).asDiagonal())
                                       .matrix();
  ex.arena_from_optical.translation() = Eigen::Vector3d(2.31, 2.18, 2.95);
  return ex;
}

RenderSettings imaging() {
  RenderSettings s;
  s.blur_sigma = 0.6;   // px
  s.noise_sigma = 2.0;  // grey levels
  return s;
}

// Detections in `images` frames of the reference tags, each frame with its own noise.
std::vector<std::vector<TagDetection>> detectReferenceTags(
    const CameraIntrinsics& intrinsics, const std::vector<mvpc::scenario::TagMount>& tags,
    int images, size_t* in_view) {
  OverheadCameraRenderer renderer(intrinsics, knownPose(), imaging(), {}, tags);
  TagDetector detector{DetectorSettings()};
  std::vector<std::vector<TagDetection>> detections;
  for (int i = 0; i < images; ++i) {
    std::vector<mvpc::sim::TagTruth> truth;
    detections.push_back(detector.detect(renderer.render({}, 50 + i, &truth)));
    *in_view = truth.size();
  }
  return detections;
}

TEST(CalibrateRendered, RecoversTheKnownCameraPose) {
  const CameraIntrinsics intrinsics = loadIntrinsics(kCalibration + "overhead_intrinsics.yaml");
  const ArenaTags reference = loadArenaTags(kCalibration + "arena_tags.yaml");
  size_t in_view = 0;
  const auto detections = detectReferenceTags(intrinsics, reference.tags, 3, &in_view);
  EXPECT_EQ(in_view, reference.tags.size());  // the pose was chosen to see all of them
  for (const auto& image : detections) EXPECT_EQ(image.size(), reference.tags.size());

  const ArenaCalibration result = calibrateArena(detections, reference, intrinsics);
  ASSERT_TRUE(result.accepted) << result.reason;
  EXPECT_EQ(result.tags.size(), reference.tags.size());
  const Eigen::Isometry3d truth = knownPose().arena_from_optical;
  const Eigen::Isometry3d& solved = result.extrinsics.arena_from_optical;
  const double position_error = (solved.translation() - truth.translation()).norm();
  const double angle_error =
      Eigen::AngleAxisd(truth.linear().transpose() * solved.linear()).angle();
  std::printf(
      "calibrate on rendered frames (%zu tags, 3 images): position error %.3f mm, "
      "rotation error %.4f deg, reprojection RMS %.3f px\n",
      result.tags.size(), 1e3 * position_error, angle_error * 180.0 / M_PI,
      result.extrinsics.reprojection_rms_px);
  EXPECT_LE(position_error, 0.005);
  EXPECT_LE(angle_error, 0.2 * M_PI / 180.0);
}

TEST(CalibrateRendered, RefusesWithTooFewReferenceTagsNamingHowManyItSaw) {
  const CameraIntrinsics intrinsics = loadIntrinsics(kCalibration + "overhead_intrinsics.yaml");
  const ArenaTags reference = loadArenaTags(kCalibration + "arena_tags.yaml");
  ASSERT_GE(reference.tags.size(), 2u);
  // Only the first reference tag is on the floor in this rendering.
  size_t in_view = 0;
  const auto detections = detectReferenceTags(intrinsics, {reference.tags.front()}, 1, &in_view);
  ASSERT_EQ(in_view, 1u);
  ASSERT_EQ(detections.front().size(), 1u);
  const ArenaCalibration result = calibrateArena(detections, reference, intrinsics);
  EXPECT_FALSE(result.accepted);
  EXPECT_NE(result.reason.find("saw 1"), std::string::npos) << result.reason;
}

// The tool itself, on image files: the full frame is calibrated and written; a frame with
// one reference tag makes it exit non-zero saying how many it saw, writing nothing.
TEST(CalibrateRendered, ToolWritesExtrinsicsOrRefusesWithTheCount) {
  const CameraIntrinsics intrinsics = loadIntrinsics(kCalibration + "overhead_intrinsics.yaml");
  const ArenaTags reference = loadArenaTags(kCalibration + "arena_tags.yaml");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("calibrate_tool_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto renderFile = [&](const std::vector<mvpc::scenario::TagMount>& tags,
                              const std::string& name) {
    OverheadCameraRenderer renderer(intrinsics, knownPose(), imaging(), {}, tags);
    const std::string file = (dir / name).string();
    cv::imwrite(file, renderer.render({}, 7));
    return file;
  };
  const std::string all = renderFile(reference.tags, "all.png");
  const std::string one = renderFile({reference.tags.front()}, "one.png");
  // The tool sits next to the test binaries in the devel space.
  const std::string tool =
      (std::filesystem::canonical("/proc/self/exe").parent_path() / "calibrate_arena").string();
  const auto run = [&](const std::string& image, const std::string& out, std::string* text) {
    const std::string log = (dir / "log.txt").string();
    const std::string command =
        tool + " --intrinsics " + kCalibration + "overhead_intrinsics.yaml --tags " + kCalibration +
        "arena_tags.yaml --out " + out + " " + image + " > " + log + " 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream in(log);
    *text = std::string(std::istreambuf_iterator<char>(in), {});
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string text;
  const std::string good_out = (dir / "good_extrinsics.yaml").string();
  EXPECT_EQ(run(all, good_out, &text), 0) << text;
  const CameraExtrinsics written = loadExtrinsics(good_out);
  EXPECT_LE(
      (written.arena_from_optical.translation() - knownPose().arena_from_optical.translation())
          .norm(),
      0.005);
  const std::string bad_out = (dir / "bad_extrinsics.yaml").string();
  EXPECT_EQ(run(one, bad_out, &text), 1) << text;
  EXPECT_NE(text.find("saw 1"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(bad_out));
  std::filesystem::remove_all(dir);
}

}  // namespace
