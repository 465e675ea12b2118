// The synthetic overhead camera against projections written out by hand here (pinhole
// and plumb_bob formulas), not against OpenCV or the localiser's CameraModel.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core.hpp>

#include "mvpc_testbed/sim/overhead_camera.h"

namespace {

using mvpc::localisation::CameraExtrinsics;
using mvpc::localisation::CameraIntrinsics;
using mvpc::sim::OverheadCameraRenderer;
using mvpc::sim::RenderSettings;
using mvpc::sim::RobotView;
using mvpc::sim::TagTruth;

constexpr double kF = 480.0, kCx = 640.0,
                 kCy = 360.0;  // integer principal point: row 360 is its row
constexpr double kCamX = 2.25, kCamY = 2.25, kCamZ = 3.0;

CameraIntrinsics intrinsics(std::vector<double> distortion = {}) {
  CameraIntrinsics in;
  in.camera_name = "overhead";
  in.width = 1280;
  in.height = 720;
  in.camera_matrix << kF, 0, kCx, 0, kF, kCy, 0, 0, 1;
  in.distortion = std::move(distortion);
  return in;
}

// Looking straight down from (kCamX, kCamY, kCamZ): optical x = arena x, optical y = -arena
// y (image rows run towards -y), optical z = -arena z.
CameraExtrinsics downward() {
  CameraExtrinsics ex;
  ex.camera_name = "overhead";
  ex.arena_from_optical.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  ex.arena_from_optical.translation() = Eigen::Vector3d(kCamX, kCamY, kCamZ);
  return ex;
}

// Pixel of an arena point for downward(): u = cx + f (X - Xc) / (Zc - Z), v = cy - f (Y - Yc) / (Zc
// - Z).
Eigen::Vector2d handProjectDownward(const Eigen::Vector3d& p) {
  const double depth = kCamZ - p.z();
  return {kCx + kF * (p.x() - kCamX) / depth, kCy - kF * (p.y() - kCamY) / depth};
}

RenderSettings clean() {
  RenderSettings s;
  s.distort = false;
  s.blur_sigma = 0.0;
  s.noise_sigma = 0.0;
  s.texture_amplitude = 0.0;
  return s;
}

RobotView robot(int id, double x, double y, double yaw, double size) {
  RobotView r;
  r.robot_id = 10 + id;
  r.pose = {x, y, yaw};
  r.mount.id = id;
  r.mount.size = size;
  r.mount.height = 0.15;
  return r;
}

// Tag-frame point (tx, ty) of a tag whose centre is (cx, cy, h) and x axis at `yaw`.
Eigen::Vector3d onTag(double cx, double cy, double h, double yaw, double tx, double ty) {
  return {cx + std::cos(yaw) * tx - std::sin(yaw) * ty,
          cy + std::sin(yaw) * tx + std::cos(yaw) * ty, h};
}

double normalised(const cv::Mat& image, int row, int col, const RenderSettings& s) {
  return (image.at<uint8_t>(row, col) - s.tag_black) / (s.tag_white - s.tag_black);
}

// Position of a white -> black edge along a row, from pixel coverage: pixel k covers
// [k - 0.5, k + 0.5], so its white fraction is clamp(e - (k - 0.5), 0, 1) and the white
// fractions of k0..k1 (white at k0, black at k1) sum to e - (k0 - 0.5).
double edgeAlongRow(const cv::Mat& image, int row, int k0, int k1, const RenderSettings& s) {
  double white = 0.0;
  for (int k = k0; k <= k1; ++k) white += normalised(image, row, k, s);
  return k0 - 0.5 + white;
}
// The same going right to left (black at k0 < k1 white): e = k1 + 0.5 - white.
double edgeAlongRowFromRight(const cv::Mat& image, int row, int k0, int k1,
                             const RenderSettings& s) {
  double white = 0.0;
  for (int k = k0; k <= k1; ++k) white += normalised(image, row, k, s);
  return k1 + 0.5 - white;
}

TEST(OverheadCamera, TruthCornersAreTheHandProjectedTagCorners) {
  OverheadCameraRenderer renderer(intrinsics(), downward(), clean(), {});
  RobotView r = robot(5, 1.0, 3.2, 0.7, 0.12);
  r.mount.x = 0.03, r.mount.y = -0.02, r.mount.yaw = 0.3;
  std::vector<TagTruth> truth;
  renderer.render({r}, 1, &truth);
  ASSERT_EQ(truth.size(), 1u);
  const TagTruth& t = truth[0];
  EXPECT_EQ(t.id, 5);
  EXPECT_EQ(t.robot_id, 15);
  // Tag centre: robot + R(0.7) (0.03, -0.02), at 0.15 m; tag x axis at 0.7 + 0.3 = 1.0 rad.
  const double cx = 1.0 + std::cos(0.7) * 0.03 + std::sin(0.7) * 0.02;
  const double cy = 3.2 + std::sin(0.7) * 0.03 - std::cos(0.7) * 0.02;
  // AprilTag's corner order in the tag frame: (-s/2,-s/2), (s/2,-s/2), (s/2,s/2), (-s/2,s/2).
  const double corner[4][2] = {{-0.06, -0.06}, {0.06, -0.06}, {0.06, 0.06}, {-0.06, 0.06}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d expected =
        handProjectDownward(onTag(cx, cy, 0.15, 1.0, corner[i][0], corner[i][1]));
    EXPECT_NEAR(t.corners[i].x(), expected.x(), 1e-9) << "corner " << i;
    EXPECT_NEAR(t.corners[i].y(), expected.y(), 1e-9) << "corner " << i;
  }
  const Eigen::Vector2d centre = handProjectDownward({cx, cy, 0.15});
  EXPECT_NEAR(t.centre.x(), centre.x(), 1e-9);
  EXPECT_NEAR(t.centre.y(), centre.y(), 1e-9);
}

TEST(OverheadCamera, TruthThroughATiltedCameraIsThePinholeProjection) {
  // Tilted 20 degrees about the arena x axis and yawed: optical point = R^T (p - C), then
  // u = fx x / z + cx, v = fy y / z + cy.
  CameraExtrinsics ex;
  ex.camera_name = "tilted";
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(1, -1, -1).asDiagonal())
          .matrix();
  ex.arena_from_optical.linear() = rotation;
  ex.arena_from_optical.translation() = Eigen::Vector3d(2.0, 1.5, 2.8);
  CameraIntrinsics in = intrinsics();
  in.camera_matrix << 470.0, 0, 631.3, 0, 475.0, 352.8, 0, 0, 1;
  OverheadCameraRenderer renderer(in, ex, clean(), {});
  std::vector<TagTruth> truth;
  renderer.render({robot(7, 2.3, 2.6, -1.2, 0.12)}, 1, &truth);
  ASSERT_EQ(truth.size(), 1u);
  const double corner[4][2] = {{-0.06, -0.06}, {0.06, -0.06}, {0.06, 0.06}, {-0.06, 0.06}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = onTag(2.3, 2.6, 0.15, -1.2, corner[i][0], corner[i][1]);
    const Eigen::Vector3d o = rotation.transpose() * (p - Eigen::Vector3d(2.0, 1.5, 2.8));
    ASSERT_GT(o.z(), 0.0);
    EXPECT_NEAR(truth[0].corners[i].x(), 470.0 * o.x() / o.z() + 631.3, 1e-9);
    EXPECT_NEAR(truth[0].corners[i].y(), 475.0 * o.y() / o.z() + 352.8, 1e-9);
  }
}

// Every cell of the family bitmap appears where the tag frame of floor_pose.h puts it:
// cell (column c, row r) of the 10x10 tag36h11 image (white border included) is centred at
// tag x = (c - 4.5) cell, y = (4.5 - r) cell. A mirrored or rotated bitmap fails here.
TEST(OverheadCamera, BitmapCellsLieWhereTheTagFrameSaysAndTheBodyNeverCoversThem) {
  RenderSettings s = clean();
  s.body_radius = 0.2;
  s.body_height = 1.0;  // above the tag: drawn only up to the tag's height
  OverheadCameraRenderer renderer(intrinsics(), downward(), s, {});
  const double size = 0.6, cell = size / 8.0, yaw = 0.5;
  const RobotView r = robot(42, 2.0, 2.4, yaw, size);
  const cv::Mat image = renderer.render({r}, 1);

  apriltag_family_t* family = tag36h11_create();
  image_u8_t* bitmap = apriltag_to_image(family, 42);
  ASSERT_EQ(bitmap->width, 10);
  int checked = 0;
  for (int row = 0; row < 10; ++row) {
    for (int col = 0; col < 10; ++col) {
      const Eigen::Vector2d px =
          handProjectDownward(onTag(2.0, 2.4, 0.15, yaw, (col - 4.5) * cell, (4.5 - row) * cell));
      const double level = image.at<uint8_t>(static_cast<int>(std::lround(px.y())),
                                             static_cast<int>(std::lround(px.x())));
      const bool white = bitmap->buf[row * bitmap->stride + col] > 127;
      EXPECT_NEAR(level, white ? s.tag_white : s.tag_black, 2.0)
          << "cell row " << row << " col " << col;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 100);
  std::free(bitmap->buf);  // Debian's libapriltag does not export image_u8_destroy
  std::free(bitmap);
  tag36h11_destroy(family);
}

TEST(OverheadCamera, BodyIsDrawnAroundASmallTag) {
  RenderSettings s = clean();
  s.body_radius = 0.1;
  s.body_height = 0.1;
  OverheadCameraRenderer renderer(intrinsics(), downward(), s, {});
  const cv::Mat image = renderer.render({robot(1, 1.5, 1.5, 0.0, 0.04)}, 1);
  // 8 cm from the centre along x on the body's top (z = 0.1): outside the 5 cm-wide tag.
  const Eigen::Vector2d on_body = handProjectDownward({1.58, 1.5, 0.1});
  EXPECT_EQ(image.at<uint8_t>(static_cast<int>(std::lround(on_body.y())),
                              static_cast<int>(std::lround(on_body.x()))),
            s.body_top_level);
  // 15 cm away: the floor.
  const Eigen::Vector2d on_floor = handProjectDownward({1.65, 1.5, 0.0});
  EXPECT_NEAR(image.at<uint8_t>(static_cast<int>(std::lround(on_floor.y())),
                                static_cast<int>(std::lround(on_floor.x()))),
              s.floor_level, 0.25 * s.floor_level);
}

// The black square's edges sit at their hand-projected sub-pixel positions: a half-pixel
// convention error (3 mm on the floor) would move them by 0.5 px.
TEST(OverheadCamera, BlackSquareEdgesAtTheirSubPixelPositions) {
  const RenderSettings s = clean();
  OverheadCameraRenderer renderer(intrinsics(), downward(), s, {});
  const double size = 0.4, cell = size / 8.0, h = 0.15;
  const double tcx = kCamX + 0.3137, tcy = kCamY + 0.1041;
  const cv::Mat image = renderer.render({robot(3, tcx, tcy, 0.0, size)}, 1);
  const double cell_px = kF * cell / (kCamZ - h);  // ~8.4 px
  // A row through the tag's centre crosses the black border cells (bitmap columns 1 and
  // 8, rows 1..8) next to the white border cells (columns 0 and 9).
  const int row = static_cast<int>(std::lround(handProjectDownward({tcx, tcy, h}).y()));
  const double left = handProjectDownward({tcx - 4 * cell, tcy, h}).x();
  const double right = handProjectDownward({tcx + 4 * cell, tcy, h}).x();
  const int margin = static_cast<int>(0.7 * cell_px);
  EXPECT_NEAR(
      edgeAlongRow(image, row, static_cast<int>(left) - margin, static_cast<int>(left) + margin, s),
      left, 0.02);
  EXPECT_NEAR(edgeAlongRowFromRight(image, row, static_cast<int>(right) - margin,
                                    static_cast<int>(right) + margin, s),
              right, 0.02);
  // Top edge (tag y = +4 cells, image rows above it white), along a column.
  const cv::Mat transposed = image.t();
  const int col = static_cast<int>(std::lround(handProjectDownward({tcx, tcy, h}).x()));
  const double top = handProjectDownward({tcx, tcy + 4 * cell, h}).y();
  EXPECT_NEAR(edgeAlongRow(transposed, col, static_cast<int>(top) - margin,
                           static_cast<int>(top) + margin, s),
              top, 0.02);
}

// plumb_bob written out: x' = x/z, y' = y/z, r2 = x'^2 + y'^2,
// xd = x' (1 + k1 r2 + k2 r2^2 + k3 r2^3) + 2 p1 x'y' + p2 (r2 + 2 x'^2),
// yd = y' (1 + k1 r2 + k2 r2^2 + k3 r2^3) + p1 (r2 + 2 y'^2) + 2 p2 x'y', u = f xd + cx.
Eigen::Vector2d handDistort(const Eigen::Vector3d& arena, const std::vector<double>& d) {
  const double depth = kCamZ - arena.z();
  const double x = (arena.x() - kCamX) / depth, y = -(arena.y() - kCamY) / depth;
  const double r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {kF * xd + kCx, kF * yd + kCy};
}

TEST(OverheadCamera, DistortedTruthFollowsThePlumbBobFormula) {
  const std::vector<double> d = {-0.21, 0.05, 0.0012, -0.0009, -0.004};
  RenderSettings s = clean();
  s.distort = true;
  OverheadCameraRenderer renderer(intrinsics(d), downward(), s, {});
  std::vector<TagTruth> truth;
  renderer.render({robot(9, 0.9, 1.3, 2.0, 0.12)}, 1, &truth);
  ASSERT_EQ(truth.size(), 1u);
  const double corner[4][2] = {{-0.06, -0.06}, {0.06, -0.06}, {0.06, 0.06}, {-0.06, 0.06}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d expected =
        handDistort(onTag(0.9, 1.3, 0.15, 2.0, corner[i][0], corner[i][1]), d);
    EXPECT_NEAR(truth[0].corners[i].x(), expected.x(), 1e-9);
    EXPECT_NEAR(truth[0].corners[i].y(), expected.y(), 1e-9);
  }
}

TEST(OverheadCamera, DistortionMovesAnOffCentreEdgeAsThePlumbBobFormulaSays) {
  const std::vector<double> d = {-0.25, 0.06, 0.0, 0.0, 0.0};  // barrel, radial only
  RenderSettings s = clean();
  s.distort = true;
  OverheadCameraRenderer renderer(intrinsics(d), downward(), s, {});
  const double size = 0.4, cell = size / 8.0, h = 0.15;
  // On the principal row (tag y = 0 at arena y = kCamY): radial distortion keeps the edge
  // on image row 360 and moves it along the row.
  const double tcx = kCamX + 1.2;
  const cv::Mat image = renderer.render({robot(3, tcx, kCamY, 0.0, size)}, 1);
  const Eigen::Vector3d edge_point(tcx - 4 * cell, kCamY, h);
  const double distorted = handDistort(edge_point, d).x();
  const double pinhole = handProjectDownward(edge_point).x();
  EXPECT_GT(pinhole - distorted, 5.0);  // barrel: pulled towards the centre by ~8 px
  const int margin = 5;                 // px; a cell is ~8 px
  const double measured =
      edgeAlongRow(image, static_cast<int>(kCy), static_cast<int>(distorted) - margin,
                   static_cast<int>(distorted) + margin, s);
  EXPECT_NEAR(measured, distorted, 0.1);
}

TEST(OverheadCamera, SameSeedSameFrameAndNoiseHasItsSigma) {
  RenderSettings s = clean();
  s.texture_amplitude = 10.0;
  s.blur_sigma = 0.8;
  const RenderSettings noiseless = s;
  s.noise_sigma = 4.0;
  OverheadCameraRenderer noisy(intrinsics(), downward(), s, {});
  OverheadCameraRenderer quiet(intrinsics(), downward(), noiseless, {});
  const std::vector<RobotView> robots = {robot(0, 1.0, 1.0, 0.3, 0.12),
                                         robot(1, 3.0, 2.0, 2.0, 0.12)};
  const cv::Mat a = noisy.render(robots, 7), b = noisy.render(robots, 7),
                c = noisy.render(robots, 8);
  ASSERT_EQ(a.type(), CV_8UC1);
  ASSERT_EQ(a.size(), cv::Size(1280, 720));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // Against the noiseless frame: sigma 4 plus rounding to whole levels (variance 1/12).
  cv::Mat diff;
  cv::subtract(a, quiet.render(robots, 7), diff, cv::noArray(), CV_32F);
  cv::Scalar mean, sigma;
  cv::meanStdDev(diff, mean, sigma);
  EXPECT_NEAR(mean[0], 0.0, 0.05);
  EXPECT_NEAR(sigma[0], std::sqrt(16.0 + 1.0 / 12.0), 0.1);
}

TEST(OverheadCamera, ReferenceTagsInTruthOnlyWhenInsideTheImage) {
  // TagMount fields: id, size, height, x, y, yaw (parent: the arena).
  const std::vector<mvpc::scenario::TagMount> tags = {{100, 0.12, 0.0, 0.3, 0.3, 0.0},
                                                      {101, 0.12, 0.0, -3.0, 2.0, 0.0}};
  OverheadCameraRenderer renderer(intrinsics(), downward(), clean(), {}, tags);
  std::vector<TagTruth> truth;
  renderer.render({}, 1, &truth);
  ASSERT_EQ(truth.size(), 1u);
  EXPECT_EQ(truth[0].id, 100);
  EXPECT_EQ(truth[0].robot_id, -1);
  const Eigen::Vector2d centre = handProjectDownward({0.3, 0.3, 0.0});
  EXPECT_NEAR(truth[0].centre.x(), centre.x(), 1e-9);
  EXPECT_NEAR(truth[0].centre.y(), centre.y(), 1e-9);
}

// A robot's tag is drawn on top of the cached static frame and only its neighbourhood is
// formed again (distortion, blur); a reference tag at the same place goes through the
// whole-frame path at construction. Both must give the same image.
TEST(OverheadCamera, RobotTagsLookLikeTheSameTagsFixedInTheArena) {
  RenderSettings s = clean();
  s.distort = true;
  s.blur_sigma = 0.8;
  s.texture_amplitude = 10.0;
  s.body_radius = 0.0;  // reference tags have no body
  const std::vector<double> d = {-0.12, 0.03, 0.001, -0.001, 0.0};
  std::vector<RobotView> robots = {robot(3, 0.4, 0.6, 0.4, 0.12), robot(4, 3.9, 3.8, -2.0, 0.2),
                                   robot(5, 2.2, 2.3, 1.0, 0.12)};
  std::vector<mvpc::scenario::TagMount> fixed;
  for (const RobotView& r : robots) {
    mvpc::scenario::TagMount m = r.mount;  // the arena as parent: the robot's pose is the mount's
    m.x = r.pose.x, m.y = r.pose.y, m.yaw = r.pose.yaw;
    fixed.push_back(m);
  }
  const cv::Mat moving = OverheadCameraRenderer(intrinsics(d), downward(), s, {}).render(robots, 1);
  const cv::Mat still =
      OverheadCameraRenderer(intrinsics(d), downward(), s, {}, fixed).render({}, 1);
  EXPECT_LE(cv::norm(moving, still, cv::NORM_INF), 1.0);  // float rounding at most
  cv::Mat floor_only = OverheadCameraRenderer(intrinsics(d), downward(), s, {}).render({}, 1);
  EXPECT_GT(cv::norm(moving, floor_only, cv::NORM_INF), 100.0);  // the tags are there
}

TEST(OverheadCamera, RefusesBadSettingsNamingThem) {
  RenderSettings s = clean();
  s.supersampling = 0;
  try {
    OverheadCameraRenderer renderer(intrinsics(), downward(), s, {});
    FAIL() << "accepted supersampling 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("supersampling"), std::string::npos) << e.what();
  }
  s = clean();
  s.family = "tag99h1";
  EXPECT_THROW(OverheadCameraRenderer(intrinsics(), downward(), s, {}), std::invalid_argument);
  EXPECT_THROW(OverheadCameraRenderer(intrinsics({0.1, 0.2}), downward(), clean(), {}),
               std::invalid_argument);
  OverheadCameraRenderer renderer(intrinsics(), downward(), clean(), {});
  try {
    renderer.render({robot(587, 1.0, 1.0, 0.0, 0.12)}, 1);  // tag36h11 has ids 0..586
    FAIL() << "accepted tag id 587";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robot 597"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderer.render({robot(1, std::nan(""), 1.0, 0.0, 0.12)}, 1), std::invalid_argument);
}

}  // namespace
