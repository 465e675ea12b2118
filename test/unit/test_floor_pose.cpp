// Robot pose from one tag detection: synthetic corners, placed by hand from a known robot
// pose and tag mount and projected through a CameraModel (with the shipped lens
// distortion), give the pose back exactly; headings at +-pi wrap; an off-centre, rotated
// mount is undone; the expected sigma is the pixel's floor footprint. And the real
// detector on the AprilTag library's own bitmap, drawn pixel-aligned, confirms the corner
// order and the pixel convention the fit assumes.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <random>

#include "mvpc_testbed/localisation/floor_pose.h"

using namespace mvpc::localisation;
using mvpc::path::PlanarPose;
using mvpc::scenario::TagMount;

namespace {
const std::string kSource = MVPC_SOURCE_DIR;

CameraModel overheadCamera() {
  return CameraModel(loadIntrinsics(kSource + "/calibration/overhead_intrinsics.yaml"),
                     loadExtrinsics(kSource + "/calibration/overhead_extrinsics.yaml"));
}

// The tag's corners in the arena, written out independently of the code under test: the
// tag centre is base + R(yaw) (mx, my); the tag frame is turned by yaw + myaw; its corners
// in TagDetection order are bottom-left, bottom-right, top-right, top-left of the bitmap
// seen from above, i.e. (-h, -h), (h, -h), (h, h), (-h, h) in the tag frame.
std::array<Eigen::Vector3d, 4> cornersByHand(const PlanarPose& robot, const TagMount& m) {
  const double cx = robot.x + std::cos(robot.yaw) * m.x - std::sin(robot.yaw) * m.y;
  const double cy = robot.y + std::sin(robot.yaw) * m.x + std::cos(robot.yaw) * m.y;
  const double a = robot.yaw + m.yaw, h = m.size / 2.0;
  const double local[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i] = Eigen::Vector3d(cx + std::cos(a) * local[i][0] - std::sin(a) * local[i][1],
                             cy + std::sin(a) * local[i][0] + std::cos(a) * local[i][1], m.height);
  }
  return out;
}

TagDetection detect(const CameraModel& camera, const PlanarPose& robot, const TagMount& m) {
  TagDetection d;
  d.id = m.id;
  const std::array<Eigen::Vector3d, 4> corners = cornersByHand(robot, m);
  for (int i = 0; i < 4; ++i) d.corners[i] = *camera.project(corners[i]);
  d.centre = (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]) / 4.0;
  return d;
}

double angleError(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }
}  // namespace

TEST(FloorPose, TagCornerLayoutMatchesTheDocumentedOrder) {
  const std::array<Eigen::Vector2d, 4> c = tagCornersInTagFrame(0.12);
  EXPECT_EQ(c[0], Eigen::Vector2d(-0.06, -0.06));
  EXPECT_EQ(c[1], Eigen::Vector2d(0.06, -0.06));
  EXPECT_EQ(c[2], Eigen::Vector2d(0.06, 0.06));
  EXPECT_EQ(c[3], Eigen::Vector2d(-0.06, 0.06));
  const TagMount m{7, 0.1, 0.2, 0.05, -0.03, 0.7};
  const PlanarPose robot{1.3, 2.9, -2.4};
  const std::array<Eigen::Vector3d, 4> mine = tagCorners(m, robot);
  const std::array<Eigen::Vector3d, 4> hand = cornersByHand(robot, m);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR((mine[i] - hand[i]).norm(), 0.0, 1e-15) << i;
}

// An upright tag (yaw 0) under the overhead camera (image up = arena +y) appears upright:
// AprilTag's p[0] is then its bottom-left corner in the image (largest v, smallest u), as
// for a tag held in front of a camera.
TEST(FloorPose, CornerOrderAsSeenInTheImage) {
  const CameraModel camera = overheadCamera();
  const TagDetection d = detect(camera, {1.0, 1.0, 0.0}, TagMount{0, 0.12, 0.15, 0, 0, 0});
  EXPECT_LT(d.corners[0].x(), d.corners[1].x());  // bottom-left left of bottom-right
  EXPECT_GT(d.corners[0].y(), d.corners[3].y());  // bottom row below the top row
  EXPECT_GT(d.corners[1].y(), d.corners[2].y());
  EXPECT_LT(d.corners[3].x(), d.corners[2].x());
}

TEST(FloorPose, RecoversRobotPosesExactly) {
  const CameraModel camera = overheadCamera();
  const TagMount centred{0, 0.12, 0.15, 0.0, 0.0, 0.0};
  const TagMount offset{1, 0.12, 0.2, 0.05, -0.03, 0.7};  // off-centre and rotated
  const PlanarPose poses[] = {{2.25, 2.25, 0.0}, {0.4, 0.5, 0.3},         {4.1, 0.6, -1.2},
                              {3.9, 3.8, 2.5},   {0.5, 3.9, -2.9},        {1.7, 2.8, 1.5707963},
                              {3.0, 1.2, M_PI},  {2.0, 1.0, -M_PI + 1e-9}};
  for (const TagMount& m : {centred, offset}) {
    for (const PlanarPose& truth : poses) {
      const std::optional<FloorPose> p = robotPoseFromTag(camera, detect(camera, truth, m), m);
      ASSERT_TRUE(p);
      EXPECT_NEAR(p->base_link.x, truth.x, 1e-9) << m.id << " " << truth.x << "," << truth.y;
      EXPECT_NEAR(p->base_link.y, truth.y, 1e-9) << m.id << " " << truth.x << "," << truth.y;
      EXPECT_LT(angleError(p->base_link.yaw, truth.yaw), 1e-9) << truth.yaw;
      EXPECT_LE(std::abs(p->base_link.yaw), M_PI);  // wrapped
      EXPECT_LT(p->residual_rms, 1e-9);
      // The tag's own pose: centre base + R(yaw) (mx, my), heading yaw + myaw.
      EXPECT_NEAR(p->tag.x, truth.x + std::cos(truth.yaw) * m.x - std::sin(truth.yaw) * m.y, 1e-9);
      EXPECT_NEAR(p->tag.y, truth.y + std::sin(truth.yaw) * m.x + std::cos(truth.yaw) * m.y, 1e-9);
      EXPECT_LT(angleError(p->tag.yaw, truth.yaw + m.yaw), 1e-9);
    }
  }
}

TEST(FloorPose, HeadingWrapsAtPlusMinusPi) {
  const CameraModel camera = overheadCamera();
  const TagMount m{0, 0.12, 0.15, 0.0, 0.0, 0.0};
  for (double yaw : {M_PI - 1e-7, -M_PI + 1e-7}) {
    const std::optional<FloorPose> p =
        robotPoseFromTag(camera, detect(camera, {1.5, 2.0, yaw}, m), m);
    ASSERT_TRUE(p);
    // The same side of pi as the truth (no 2 pi jump), to 1e-9.
    EXPECT_NEAR(p->base_link.yaw, yaw, 1e-9);
  }
  // A mount yaw that carries the tag heading past pi: base = tag - mount, wrapped.
  const TagMount turned{0, 0.12, 0.15, 0.0, 0.0, 3.0};
  const std::optional<FloorPose> p =
      robotPoseFromTag(camera, detect(camera, {1.5, 2.0, 1.0}, turned), turned);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->base_link.yaw, 1.0, 1e-9);
  EXPECT_NEAR(p->tag.yaw, 4.0 - 2.0 * M_PI, 1e-9);  // 1 + 3 wrapped into (-pi, pi]
}

TEST(FloorPose, ExpectedSigmaIsThePixelFootprint) {
  const CameraModel camera = overheadCamera();
  const TagMount m{0, 0.12, 0.15, 0.0, 0.0, 0.0};
  // Straight below the camera: 2.85 m away, f = 480 px, so one pixel is 2.85 / 480 m.
  const std::optional<FloorPose> below =
      robotPoseFromTag(camera, detect(camera, {2.25, 2.25, 0.4}, m), m);
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->expected_sigma, 2.85 / 480.0, 1e-12);
  // At (4.25, 2.25): distance sqrt(2^2 + 2.85^2) = 3.4818 m, cos(incidence) = 2.85 / 3.4818;
  // footprint sqrt((d / f) (d / (f cos))) = d / (f sqrt(cos)).
  const std::optional<FloorPose> side =
      robotPoseFromTag(camera, detect(camera, {4.25, 2.25, 0.4}, m), m);
  ASSERT_TRUE(side);
  const double d = std::hypot(2.0, 2.85);
  EXPECT_NEAR(side->expected_sigma, d / (480.0 * std::sqrt(2.85 / d)), 1e-12);
}

TEST(FloorPose, PixelNoiseGivesFootprintSizedErrors) {
  const CameraModel camera = overheadCamera();
  const TagMount m{0, 0.12, 0.15, 0.0, 0.0, 0.0};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);  // px per corner coordinate
  double squared = 0.0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    const PlanarPose truth{0.5 + 3.5 * (k % 20) / 19.0, 0.5 + 3.5 * (k / 20) / 9.0, 0.1 * k};
    TagDetection d = detect(camera, truth, m);
    for (Eigen::Vector2d& c : d.corners) c += Eigen::Vector2d(noise(rng), noise(rng));
    const FloorPose p = *robotPoseFromTag(camera, d, m);
    squared += std::pow(p.base_link.x - truth.x, 2) + std::pow(p.base_link.y - truth.y, 2);
    EXPECT_GT(p.residual_rms, 0.0);
  }
  // The centre is the mean of 4 corners: per axis 0.2 px / sqrt(4) * ~6 mm/px ~ 0.6 mm, so
  // about 0.85 mm in 2-D; 2 mm is far beyond that, 0.3 mm far below.
  const double rms = std::sqrt(squared / n);
  EXPECT_LT(rms, 2e-3);
  EXPECT_GT(rms, 3e-4);
}

TEST(FloorPose, NulloptWhenARayMissesThePlane) {
  CameraExtrinsics level;  // looking along arena x, 1 m up (as in test_camera_model)
  level.camera_name = "side";
  level.arena_from_optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  level.arena_from_optical.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const CameraModel camera(loadIntrinsics(kSource + "/calibration/overhead_intrinsics.yaml"),
                           level);
  TagDetection d;
  d.corners = {Eigen::Vector2d(600, 100), Eigen::Vector2d(620, 100), Eigen::Vector2d(620, 80),
               Eigen::Vector2d(600, 80)};  // above the horizon
  EXPECT_FALSE(robotPoseFromTag(camera, d, TagMount{0, 0.12, 0.15, 0, 0, 0}));
}

// The library's tag36h11 bitmap (10 x 10 cells with the white border), upscaled by whole
// pixels and pasted pixel-aligned, so the black square's edges lie exactly on pixel
// boundaries: at 4 px per cell, pasted at column 600, row 300, the square covers pixels
// 604..635 x 304..335, i.e. OpenCV coordinates [603.5, 635.5] x [303.5, 335.5], centre
// (619.5, 319.5), 32 px wide. Through a pinhole 3 m above the floor (f = 480 px, image
// centre over arena (2.25, 2.25), image up = arena +y), one pixel is 3 / 480 = 6.25 mm:
// the tag is 0.2 m, its centre at arena (2.25 - 20 * 6.25 mm, 2.25 + 40 * 6.25 mm) =
// (2.125, 2.5). Upright in the image its heading is 0; turned a quarter clockwise in the
// image (bitmap top towards image right = arena +x), tag y = arena +x, heading -pi/2.
TEST(FloorPose, RealDetectionOfAPixelAlignedTag) {
  apriltag_family_t* family = tag36h11_create();
  image_u8_t* bitmap = apriltag_to_image(family, 7);
  const cv::Mat cells(bitmap->height, bitmap->width, CV_8UC1, bitmap->buf, bitmap->stride);
  cv::Mat upright;
  cv::resize(cells, upright, cv::Size(), 4, 4, cv::INTER_NEAREST);
  // Debian's libapriltag does not export image_u8_destroy; it frees exactly these two.
  std::free(bitmap->buf);
  std::free(bitmap);
  tag36h11_destroy(family);

  CameraIntrinsics intrinsics;
  intrinsics.camera_name = "pinhole";
  intrinsics.width = 1280;
  intrinsics.height = 720;
  intrinsics.camera_matrix << 480.0, 0.0, 639.5, 0.0, 480.0, 359.5, 0.0, 0.0, 1.0;
  CameraExtrinsics extrinsics;
  extrinsics.camera_name = "pinhole";
  extrinsics.arena_from_optical.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  extrinsics.arena_from_optical.translation() = Eigen::Vector3d(2.25, 2.25, 3.0);
  const CameraModel camera(intrinsics, extrinsics);
  const TagMount floor_tag{7, 0.2, 0.0, 0.0, 0.0, 0.0};
  DetectorSettings settings;
  settings.refine_edges = false;  // on a perfect step edge the quad fit alone is exact
  TagDetector detector(settings);

  for (const bool turned : {false, true}) {
    cv::Mat tag = upright;
    if (turned) cv::rotate(upright, tag, cv::ROTATE_90_CLOCKWISE);
    cv::Mat image(720, 1280, CV_8UC1, cv::Scalar(128));
    tag.copyTo(image(cv::Rect(600, 300, tag.cols, tag.rows)));
    const std::vector<TagDetection> found = detector.detect(image);
    ASSERT_EQ(found.size(), 1u);
    ASSERT_EQ(found[0].id, 7);
    // corners[0] is the bitmap's bottom-left: image (603.5, 335.5) upright; turned, the
    // bitmap's bottom-left lands at the image's top-left (603.5, 303.5).
    const Eigen::Vector2d bottom_left =
        turned ? Eigen::Vector2d(603.5, 303.5) : Eigen::Vector2d(603.5, 335.5);
    EXPECT_LT((found[0].corners[0] - bottom_left).norm(), 0.05) << found[0].corners[0].transpose();
    const std::optional<FloorPose> p = robotPoseFromTag(camera, found[0], floor_tag);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->tag.x, 2.125, 3e-4);  // 0.05 px ~ 0.3 mm
    EXPECT_NEAR(p->tag.y, 2.5, 3e-4);
    EXPECT_LT(angleError(p->tag.yaw, turned ? -M_PI / 2.0 : 0.0), 2e-3);
    EXPECT_LT(p->residual_rms, 3e-4);
  }
}
