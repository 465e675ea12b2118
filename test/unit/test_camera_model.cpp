// The camera model against projections worked out by hand (pinhole, plumb_bob), OpenCV's
// own projection, the undistortion round trip over the whole image, ray-plane
// intersections, the AprilTag pixel convention, and the calibration file loaders (the
// shipped files, a save/load round trip, and one bad file per rule).
#include <gtest/gtest.h>

#include "expect_refused.h"

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>

#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/localisation/tag_detector.h"

using namespace mvpc::localisation;

namespace {
const std::string kSource = MVPC_SOURCE_DIR;

CameraIntrinsics pinhole(double fx, double fy) {
  CameraIntrinsics c;
  c.camera_name = "test";
  c.width = 1280;
  c.height = 720;
  c.camera_matrix << fx, 0.0, 639.5, 0.0, fy, 359.5, 0.0, 0.0, 1.0;
  c.distortion = {0.0, 0.0, 0.0, 0.0, 0.0};
  return c;
}

// Optical centre 3 m above (2.25, 2.25), looking straight down: optical x = arena x,
// optical y = arena -y, optical z = arena -z (calibration/overhead_extrinsics.yaml).
CameraExtrinsics overhead() {
  CameraExtrinsics e;
  e.camera_name = "test";
  e.arena_from_optical.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  e.arena_from_optical.translation() = Eigen::Vector3d(2.25, 2.25, 3.0);
  return e;
}
}  // namespace

TEST(CameraModel, PinholeProjectionByHand) {
  // Optical frame = arena frame. Point (0.3, -0.2, 2.0):
  //   u = 480 * 0.3 / 2 + 639.5 = 711.5,  v = 470 * (-0.2) / 2 + 359.5 = 312.5.
  const CameraModel camera(pinhole(480.0, 470.0), CameraExtrinsics());
  const Eigen::Vector2d p = camera.projectOptical(Eigen::Vector3d(0.3, -0.2, 2.0));
  EXPECT_NEAR(p.x(), 711.5, 1e-12);
  EXPECT_NEAR(p.y(), 312.5, 1e-12);
  // Its undistorted normalised coordinates are (0.3 / 2, -0.2 / 2).
  const Eigen::Vector2d n = camera.undistort(Eigen::Vector2d(711.5, 312.5));
  EXPECT_NEAR(n.x(), 0.15, 1e-14);
  EXPECT_NEAR(n.y(), -0.1, 1e-14);
}

TEST(CameraModel, ProjectsArenaPointsThroughTheExtrinsics) {
  // Arena (3.0, 1.5, 0) from the overhead camera: optical = (0.75, 0.75, 3), so
  //   u = 480 * 0.25 + 639.5 = 759.5,  v = 480 * 0.25 + 359.5 = 479.5.
  const CameraModel camera(pinhole(480.0, 480.0), overhead());
  const std::optional<Eigen::Vector2d> p = camera.project(Eigen::Vector3d(3.0, 1.5, 0.0));
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 759.5, 1e-12);
  EXPECT_NEAR(p->y(), 479.5, 1e-12);
  // A point above the camera is behind it.
  EXPECT_FALSE(camera.project(Eigen::Vector3d(2.0, 2.0, 3.5)));
  EXPECT_EQ(camera.centre(), Eigen::Vector3d(2.25, 2.25, 3.0));
}

TEST(CameraModel, PlumbBobProjectionByHand) {
  CameraIntrinsics c = pinhole(480.0, 470.0);
  c.distortion = {-0.1, 0.01, 0.001, -0.002, 0.001};  // k1 k2 p1 p2 k3
  const CameraModel camera(c, CameraExtrinsics());
  // x = 0.6, y = 0.3: r2 = 0.45,
  //   radial = 1 - 0.1 * 0.45 + 0.01 * 0.45^2 + 0.001 * 0.45^3 = 0.957116125
  //   xd = x radial + 2 p1 x y + p2 (r2 + 2 x^2) = 0.574269675 + 0.00036 - 0.00234 = 0.572289675
  //   yd = y radial + p1 (r2 + 2 y^2) + 2 p2 x y = 0.2871348375 + 0.00063 - 0.00072
  //      = 0.2870448375
  //   u = 480 xd + 639.5 = 914.199044,  v = 470 yd + 359.5 = 494.411073625
  const Eigen::Vector2d p = camera.projectOptical(Eigen::Vector3d(0.6, 0.3, 1.0));
  EXPECT_NEAR(p.x(), 914.199044, 1e-9);
  EXPECT_NEAR(p.y(), 494.411073625, 1e-9);

  // OpenCV's projection of the same point agrees.
  std::vector<cv::Point2d> cv_pixels;
  const cv::Matx33d K(480.0, 0.0, 639.5, 0.0, 470.0, 359.5, 0.0, 0.0, 1.0);
  cv::projectPoints(std::vector<cv::Point3d>{{0.6, 0.3, 1.0}}, cv::Vec3d(0, 0, 0),
                    cv::Vec3d(0, 0, 0), K, c.distortion, cv_pixels);
  EXPECT_NEAR(cv_pixels[0].x, 914.199044, 1e-9);
  EXPECT_NEAR(cv_pixels[0].y, 494.411073625, 1e-9);

  // And undistortion inverts it.
  const Eigen::Vector2d n = camera.undistort(p);
  EXPECT_NEAR(n.x(), 0.6, 1e-10);
  EXPECT_NEAR(n.y(), 0.3, 1e-10);
}

TEST(CameraModel, UndistortionRoundTripOverTheImage) {
  const CameraModel camera(loadIntrinsics(kSource + "/calibration/overhead_intrinsics.yaml"),
                           CameraExtrinsics());
  double worst = 0.0;
  for (double u = 0.0; u <= 1279.0; u += 31.0) {
    for (double v = 0.0; v <= 719.0; v += 17.0) {
      const Eigen::Vector2d pixel(u, v);
      const Eigen::Vector2d n = camera.undistort(pixel);
      ASSERT_TRUE(n.allFinite()) << u << ", " << v;
      worst = std::max(worst, (camera.projectOptical(n.homogeneous()) - pixel).norm());
    }
  }
  EXPECT_LT(worst, 1e-8);  // px
  // The image corners really are distorted (barrel: the normalised radius grows).
  const Eigen::Vector2d corner = camera.undistort(Eigen::Vector2d(0.0, 0.0));
  EXPECT_GT(corner.norm(), std::hypot(639.5, 359.5) / 480.0 + 0.01);
}

TEST(CameraModel, IntersectsAKnownRayWithPlanes) {
  const CameraModel camera(pinhole(480.0, 480.0), overhead());
  // Pixel (759.5, 479.5) is the ray from (2.25, 2.25, 3) through (3.0, 1.5, 0); at z = 0.15
  // it has gone (3 - 0.15) / 3 = 0.95 of the way: (2.25 + 0.7125, 2.25 - 0.7125, 0.15).
  const Eigen::Vector2d pixel(759.5, 479.5);
  const std::optional<Eigen::Vector3d> floor = camera.intersectPlane(pixel, 0.0);
  ASSERT_TRUE(floor);
  EXPECT_NEAR((*floor - Eigen::Vector3d(3.0, 1.5, 0.0)).norm(), 0.0, 1e-12);
  const std::optional<Eigen::Vector3d> raised = camera.intersectPlane(pixel, 0.15);
  ASSERT_TRUE(raised);
  EXPECT_NEAR((*raised - Eigen::Vector3d(2.9625, 1.5375, 0.15)).norm(), 0.0, 1e-12);
  // A plane above the camera is behind it.
  EXPECT_FALSE(camera.intersectPlane(pixel, 3.5));

  // A camera looking horizontally along arena x (optical z = arena x, x = -arena y,
  // y = -arena z) 1 m up: the image's centre row is parallel to the floor, rows below it
  // (larger v) look down and meet it, rows above do not.
  CameraExtrinsics level;
  level.arena_from_optical.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  level.arena_from_optical.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  const CameraModel side(pinhole(480.0, 480.0), level);
  EXPECT_FALSE(side.intersectPlane(Eigen::Vector2d(639.5, 359.5), 0.0));  // parallel
  EXPECT_FALSE(side.intersectPlane(Eigen::Vector2d(639.5, 100.0), 0.0));  // above the horizon
  // Row 359.5 + 480: 45 degrees down, so the floor 1 m below is met 1 m ahead.
  const std::optional<Eigen::Vector3d> ahead =
      side.intersectPlane(Eigen::Vector2d(639.5, 839.5), 0.0);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR((*ahead - Eigen::Vector3d(1.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
}

// AprilTag reports pixel centres at +0.5 (its pixel (0, 0) covers [0, 1) x [0, 1)), OpenCV
// and ROS at integers: the AprilTag pixel of an arena point is the hand projection + 0.5.
TEST(CameraModel, AprilTagPixelConvention) {
  // Arena (1.5, 3.0, 0.15) from the overhead camera: optical (-0.75, -0.75, 2.85), so
  //   u = 480 * (-0.75 / 2.85) + 639.5 = 513.1842105263158
  //   v = 480 * (-0.75 / 2.85) + 359.5 = 233.1842105263158
  const double hand = 480.0 * (-0.75 / 2.85);
  const Eigen::Vector2d by_hand(hand + 639.5, hand + 359.5);
  const Eigen::Vector2d apriltag = toAprilTagPixel(by_hand);
  EXPECT_DOUBLE_EQ(apriltag.x(), hand + 639.5 + 0.5);
  EXPECT_DOUBLE_EQ(apriltag.y(), hand + 359.5 + 0.5);
  const Eigen::Vector2d back = fromAprilTagPixel(apriltag);
  EXPECT_DOUBLE_EQ(back.x(), by_hand.x());
  EXPECT_DOUBLE_EQ(back.y(), by_hand.y());
  // The camera model works in the OpenCV convention: its projection is the hand value and
  // the ray of the AprilTag-reported pixel, converted, meets the plane at the point.
  const CameraModel camera(pinhole(480.0, 480.0), overhead());
  const Eigen::Vector2d projected = *camera.project(Eigen::Vector3d(1.5, 3.0, 0.15));
  EXPECT_NEAR((projected - by_hand).norm(), 0.0, 1e-12);
  const Eigen::Vector3d hit = *camera.intersectPlane(fromAprilTagPixel(apriltag), 0.15);
  EXPECT_NEAR((hit - Eigen::Vector3d(1.5, 3.0, 0.15)).norm(), 0.0, 1e-12);
  // Forgetting the conversion costs half a pixel: 0.5 * 2.85 / 480 = 2.97 mm per axis.
  const Eigen::Vector3d wrong = *camera.intersectPlane(apriltag, 0.15);
  EXPECT_NEAR(std::abs(wrong.x() - 1.5), 0.5 * 2.85 / 480.0, 1e-12);
  // The top-left pixel's centre: AprilTag (0.5, 0.5) is OpenCV (0, 0).
  EXPECT_EQ(fromAprilTagPixel(Eigen::Vector2d(0.5, 0.5)), Eigen::Vector2d(0.0, 0.0));
}

TEST(CameraModel, RefusesWhatItCannotModel) {
  CameraIntrinsics c = pinhole(480.0, 480.0);
  c.distortion = {0.1, 0.0, 0.0};
  EXPECT_THROW(CameraModel(c, CameraExtrinsics()), std::invalid_argument);
  c = pinhole(0.0, 480.0);
  EXPECT_THROW(CameraModel(c, CameraExtrinsics()), std::invalid_argument);
  c = pinhole(480.0, 480.0);
  c.camera_matrix(0, 1) = 0.3;
  EXPECT_THROW(CameraModel(c, CameraExtrinsics()), std::invalid_argument);
  c = pinhole(480.0, 480.0);
  c.distortion.clear();  // none
  EXPECT_NO_THROW(CameraModel(c, CameraExtrinsics()));
}

TEST(Calibration, LoadsTheShippedFiles) {
  const CameraIntrinsics in = loadIntrinsics(kSource + "/calibration/overhead_intrinsics.yaml");
  EXPECT_EQ(in.camera_name, "overhead");
  EXPECT_EQ(in.width, 1280);
  EXPECT_EQ(in.height, 720);
  EXPECT_DOUBLE_EQ(in.camera_matrix(0, 0), 480.0);
  EXPECT_DOUBLE_EQ(in.camera_matrix(1, 1), 480.0);
  EXPECT_DOUBLE_EQ(in.camera_matrix(0, 2), 639.5);  // row-major: data[2]
  EXPECT_DOUBLE_EQ(in.camera_matrix(1, 2), 359.5);  // data[5]
  EXPECT_DOUBLE_EQ(in.camera_matrix(2, 2), 1.0);
  EXPECT_EQ(in.distortion, (std::vector<double>{-0.03, 0.008, 0.0002, -0.0001, 0.0}));

  const CameraExtrinsics ex = loadExtrinsics(kSource + "/calibration/overhead_extrinsics.yaml");
  EXPECT_EQ(ex.camera_name, "overhead");
  EXPECT_EQ(ex.opticalFrame(), "overhead_optical");
  EXPECT_EQ(ex.arena_from_optical.translation(), Eigen::Vector3d(2.25, 2.25, 3.0));
  // q = (1, 0, 0, 0): pi about x, so optical z (the view) is arena -z: looking down.
  EXPECT_NEAR(
      (ex.arena_from_optical.linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(),
      0.0, 1e-15);
  EXPECT_NEAR(
      (ex.arena_from_optical.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitY()).norm(),
      0.0, 1e-15);
}

TEST(Calibration, ExtrinsicsSaveLoadRoundTrip) {
  CameraExtrinsics e;
  e.camera_name = "north";
  e.arena_from_optical.linear() =
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -0.5, 0.8).normalized()) *
       Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  e.arena_from_optical.translation() = Eigen::Vector3d(1.234567890123, -0.5, 2.987654321);
  e.reprojection_rms_px = 0.123456789;
  const std::string file = ::testing::TempDir() + "north_extrinsics.yaml";
  saveExtrinsics(file, e);
  const CameraExtrinsics back = loadExtrinsics(file);
  std::remove(file.c_str());
  EXPECT_EQ(back.camera_name, "north");
  EXPECT_NEAR((back.arena_from_optical.translation() - e.arena_from_optical.translation()).norm(),
              0.0, 1e-15);
  EXPECT_NEAR((back.arena_from_optical.linear() - e.arena_from_optical.linear()).norm(), 0.0,
              1e-14);
  EXPECT_DOUBLE_EQ(back.reprojection_rms_px, 0.123456789);
  EXPECT_THROW(saveExtrinsics("/nonexistent_dir/x.yaml", e), CalibrationError);
}

using mvpc::test::BadFile;
using mvpc::test::expectRefused;

TEST(Calibration, RefusesEachBadIntrinsicsFile) {
  const BadFile cases[] = {
      {"calibration_intrinsics_not_yaml.yaml", "(file)", "not valid YAML"},
      {"calibration_intrinsics_missing_width.yaml", "image_width", "missing"},
      {"calibration_intrinsics_height_zero.yaml", "image_height", "must be > 0, got 0"},
      {"calibration_intrinsics_missing_camera_name.yaml", "camera_name", "missing"},
      {"calibration_intrinsics_unknown_field.yaml", "distortion_coeffs", "unknown field"},
      {"calibration_intrinsics_matrix_rows.yaml", "camera_matrix.rows", "must be 3, got 2"},
      {"calibration_intrinsics_matrix_data_count.yaml", "camera_matrix.data",
       "expected a list of 9 numbers, got 8"},
      {"calibration_intrinsics_mistyped_data.yaml", "camera_matrix.data[2]",
       "expected a number, got 'centre'"},
      {"calibration_intrinsics_fx_zero.yaml", "camera_matrix.data", "fx (entry 0) must be > 0"},
      {"calibration_intrinsics_skew.yaml", "camera_matrix.data", "skew (entry 1) must be 0"},
      {"calibration_intrinsics_bottom_row.yaml", "camera_matrix.data",
       "must be [fx, 0, cx, 0, fy, cy, 0, 0, 1]"},
      {"calibration_intrinsics_principal_point_outside.yaml", "camera_matrix.data",
       "cx (entry 2) = 1639.5 is outside the image"},
      {"calibration_intrinsics_distortion_model.yaml", "distortion_model",
       "'rational_polynomial' is not supported (only plumb_bob)"},
      {"calibration_intrinsics_distortion_count.yaml", "distortion_coefficients.cols",
       "must be 5, got 4"},
      {"calibration_intrinsics_missing_projection.yaml", "projection_matrix", "missing"},
  };
  for (const BadFile& bad : cases) expectRefused(bad, loadIntrinsics);
  expectRefused({"no_such_file.yaml", "(file)", "cannot be opened"}, loadIntrinsics);
}

TEST(Calibration, RefusesEachBadExtrinsicsFile) {
  const BadFile cases[] = {
      {"calibration_extrinsics_quaternion_not_unit.yaml", "rotation", "must be 1 within 1e-6"},
      {"calibration_extrinsics_wrong_parent.yaml", "parent_frame", "must be 'arena', got 'world'"},
      {"calibration_extrinsics_wrong_child.yaml", "child_frame",
       "must be 'overhead_optical' (camera_name + '_optical'), got 'overhead_link'"},
      {"calibration_extrinsics_translation_count.yaml", "translation",
       "expected a list of 3 numbers, got 2"},
      {"calibration_extrinsics_nan_translation.yaml", "translation[2]", "must be finite"},
      {"calibration_extrinsics_missing_rotation.yaml", "rotation", "missing"},
      {"calibration_extrinsics_negative_rms.yaml", "reprojection_rms_px", "must be >= 0"},
      {"calibration_extrinsics_unknown_field.yaml", "frame_id", "unknown field"},
  };
  for (const BadFile& bad : cases) expectRefused(bad, loadExtrinsics);
}

TEST(Calibration, RefusesEachBadArenaTagsFile) {
  const BadFile cases[] = {
      {"calibration_tags_missing_family.yaml", "family", "missing"},
      {"calibration_tags_not_a_list.yaml", "tags", "expected a list of reference tags"},
      {"calibration_tags_one_tag.yaml", "tags", "needs at least 2 reference tags"},
      {"calibration_tags_duplicate_id.yaml", "tags[2].id", "duplicate tag id 100"},
      {"calibration_tags_negative_id.yaml", "tags[0].id", "must be >= 0, got -1"},
      {"calibration_tags_size_zero.yaml", "tags[id=101].size", "must be > 0, got 0"},
      {"calibration_tags_missing_yaw.yaml", "tags[id=100].yaw", "missing"},
      {"calibration_tags_negative_height.yaml", "tags[id=100].height", "must be >= 0"},
      {"calibration_tags_unknown_field.yaml", "tags[id=100].z", "unknown field"},
  };
  for (const BadFile& bad : cases) expectRefused(bad, loadArenaTags);
}
