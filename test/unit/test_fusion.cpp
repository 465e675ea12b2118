// Multi-camera fusion: inverse-variance weights worked out by hand, the circular mean of
// headings across +-pi, stale views dropped, and a hand-over between two cameras that
// moves the fused pose by no more than the cameras' disagreement.
#include <gtest/gtest.h>

#include <cmath>

#include "mvpc_testbed/localisation/fusion.h"

using namespace mvpc::localisation;

namespace {
RobotObservation view(int robot, int camera, double stamp, double x, double y, double yaw,
                      double sigma) {
  RobotObservation o;
  o.robot_id = robot;
  o.camera = camera;
  o.stamp = stamp;
  o.pose.base_link = {x, y, yaw};
  o.pose.expected_sigma = sigma;
  return o;
}
}  // namespace

TEST(PoseFusion, InverseVarianceWeightsByHand) {
  PoseFusion fusion;
  // sigma 1 mm and 2 mm: weights 1 / 1e-6 and 1 / 4e-6, i.e. 4 : 1.
  fusion.add(view(3, 0, 10.0, 1.000, 2.000, 0.1, 0.001));
  fusion.add(view(3, 1, 10.0, 1.010, 2.020, 0.2, 0.002));
  const std::optional<FusedPose> f = fusion.fused(3, 10.02);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->base_link.x, (4.0 * 1.000 + 1.010) / 5.0, 1e-12);  // 1.002
  EXPECT_NEAR(f->base_link.y, (4.0 * 2.000 + 2.020) / 5.0, 1e-12);  // 2.004
  // atan2(4 sin 0.1 + sin 0.2, 4 cos 0.1 + cos 0.2) = 0.11998399263882854
  EXPECT_NEAR(f->base_link.yaw, 0.11998399263882854, 1e-12);
  // 1 / sqrt(1e6 + 0.25e6) = 0.8944 mm: better than either view.
  EXPECT_NEAR(f->sigma, 0.0008944271909999158, 1e-15);
  EXPECT_EQ(f->views, 2);
  EXPECT_DOUBLE_EQ(f->stamp, 10.0);
  EXPECT_FALSE(fusion.fused(4, 10.02));  // never seen
}

TEST(PoseFusion, HeadingMeanAcrossPi) {
  PoseFusion fusion;
  fusion.add(view(1, 0, 0.0, 0.0, 0.0, M_PI - 0.01, 0.001));
  fusion.add(view(1, 1, 0.0, 0.0, 0.0, -M_PI + 0.01, 0.001));
  const FusedPose f = *fusion.fused(1, 0.0);
  // Equal weights either side of pi: pi, not the arithmetic mean 0.
  EXPECT_NEAR(std::abs(f.base_link.yaw), M_PI, 1e-12);
}

TEST(PoseFusion, StaleViewsAreDropped) {
  PoseFusion fusion(FusionSettings{0.25});
  fusion.add(view(2, 0, 1.00, 1.0, 1.0, 0.0, 0.001));  // the better camera, but stale below
  fusion.add(view(2, 1, 1.30, 1.1, 1.0, 0.0, 0.003));
  const FusedPose f = *fusion.fused(2, 1.30);  // camera 0's view is 0.30 s old > 0.25 s
  EXPECT_EQ(f.views, 1);
  EXPECT_DOUBLE_EQ(f.base_link.x, 1.1);
  EXPECT_DOUBLE_EQ(f.sigma, 0.003);
  EXPECT_EQ(fusion.fused(2, 1.20)->views, 2);  // both within 0.25 s of 1.20
  EXPECT_FALSE(fusion.fused(2, 1.60));         // all stale
  // An older frame arriving late does not replace the newer view of that camera.
  fusion.add(view(2, 1, 1.10, 5.0, 5.0, 0.0, 0.003));
  EXPECT_DOUBLE_EQ(fusion.fused(2, 1.30)->base_link.x, 1.1);
}

// The robot drives along x at 1 mm per frame (30 fps) from camera 0's view (x < 2.4) into
// camera 1's (x > 2.1); camera 0 reads +0.4 mm in x, camera 1 -0.3 mm. Both cameras share
// frame times and max_age is below the frame period, so a camera that lost the robot drops
// out at the next frame. Across the hand-over the fused pose never leaves the band of the
// two biases, and no frame-to-frame step differs from the true 1 mm by more than their
// disagreement (0.7 mm).
TEST(PoseFusion, HandOverBetweenCamerasWithoutAJump) {
  PoseFusion fusion(FusionSettings{0.02});
  const double dt = 1.0 / 30.0, step = 0.001, bias0 = 0.0004, bias1 = -0.0003;
  std::optional<double> last;
  int both = 0;
  for (int k = 0; k <= 900; ++k) {
    const double t = k * dt, x = 1.8 + k * step;
    if (x < 2.4) fusion.add(view(5, 0, t, x + bias0, 1.0, 0.0, 0.0010));
    if (x > 2.1) fusion.add(view(5, 1, t, x + bias1, 1.0, 0.0, 0.0015));
    const std::optional<FusedPose> f = fusion.fused(5, t);
    ASSERT_TRUE(f) << "no pose at x = " << x;  // no gap in the hand-over
    both += f->views == 2;
    const double error = f->base_link.x - x;
    EXPECT_LE(error, bias0 + 1e-12) << x;
    EXPECT_GE(error, bias1 - 1e-12) << x;
    if (last) {
      EXPECT_NEAR(f->base_link.x - *last, step, bias0 - bias1 + 1e-12) << x;
    }
    last = f->base_link.x;
  }
  EXPECT_GT(both, 250);  // the overlap 2.1 < x < 2.4 really was fused (~300 frames)
}

TEST(PoseFusion, RefusesViewsWithoutWeight) {
  PoseFusion fusion;
  EXPECT_THROW(fusion.add(view(1, 0, 0.0, 0.0, 0.0, 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(PoseFusion(FusionSettings{0.0}), std::invalid_argument);
}
