// Arc-length spline paths: lengths, curvature and unit speed checked against geometry
// worked out independently (lines, circles, a figure-eight), and projection.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "mvpc_testbed/path/spline_path.h"

using Eigen::Vector2d;
using mvpc::path::SplinePath;

namespace {

std::vector<Vector2d> circlePoints(double r, Vector2d c, int n, double from, double to) {
  std::vector<Vector2d> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = from + (to - from) * i / n;
    pts.push_back(c + r * Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

// Lemniscate of Gerono x = sin(2a)/2 scaled, y = sin(a): crosses itself at the origin.
std::vector<Vector2d> figureEight(int n) {
  std::vector<Vector2d> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    pts.push_back(Vector2d(2.0 + 1.5 * std::sin(a), 2.0 + 0.75 * std::sin(2.0 * a)));
  }
  pts.back() = pts.front();
  return pts;
}

}  // namespace

TEST(SplinePath, StraightLineLengthAndZeroCurvature) {
  // (0,0) -> (3,4): length 5 regardless of how the line is split into waypoints.
  const SplinePath p({{0.0, 0.0}, {0.6, 0.8}, {2.1, 2.8}, {3.0, 4.0}}, false);
  EXPECT_NEAR(p.length(), 5.0, 1e-9);
  for (double u = 0.0; u <= 5.0; u += 0.05) {
    EXPECT_NEAR(p.curvature(u), 0.0, 1e-9);
    EXPECT_NEAR((p.position(u) - Vector2d(0.6 * u, 0.8 * u)).norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(p.heading(2.0), std::atan2(4.0, 3.0), 1e-9);
  const SplinePath two({{1.0, 1.0}, {4.0, 1.0}}, false);
  EXPECT_NEAR(two.length(), 3.0, 1e-12);
}

// An open arc of a circle of radius R: |kappa - 1/R| < 1e-3 away from the ends, and
// arc length R * angle.
TEST(SplinePath, CircularArcCurvature) {
  for (double r : {0.5, 1.0, 2.0}) {
    const SplinePath p(circlePoints(r, {3.0, 3.0}, 72, 0.0, 1.5 * M_PI), false);
    EXPECT_NEAR(p.length(), r * 1.5 * M_PI, 1e-4 * r) << "R = " << r;
    for (double u = 0.1 * p.length(); u <= 0.9 * p.length(); u += 0.01) {
      ASSERT_LT(std::abs(p.curvature(u) - 1.0 / r), 1e-3) << "R = " << r << " u = " << u;
    }
  }
}

// A full circle as a closed path: curvature right all round, including across the seam;
// and a clockwise circle has negative curvature.
TEST(SplinePath, ClosedCircle) {
  const double r = 1.2;
  const SplinePath p(circlePoints(r, {2.0, 2.0}, 72, 0.0, 2.0 * M_PI), true);
  EXPECT_NEAR(p.length(), 2.0 * M_PI * r, 1e-4);
  for (double u = 0.0; u < p.length(); u += 0.01) {
    ASSERT_LT(std::abs(p.curvature(u) - 1.0 / r), 1e-3) << "u = " << u;
  }
  EXPECT_NEAR((p.position(p.length() + 0.3) - p.position(0.3)).norm(), 0.0, 1e-9);
  const SplinePath cw(circlePoints(r, {2.0, 2.0}, 40, 0.0, -2.0 * M_PI), true);
  EXPECT_NEAR(cw.curvature(1.0), -1.0 / r, 1e-3);
}

// |dps/du| = 1 within 1e-6 at 10,000 random arc lengths, on an open random path, a
// closed figure-eight and a tight arc.
TEST(SplinePath, UnitSpeedEverywhere) {
  // A random walk: steps of 0.4 to 1 m, turns of up to 70 degrees.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(0.4, 1.0), turn(-1.2, 1.2);
  std::vector<Vector2d> random_pts = {{0.0, 0.0}};
  double heading = 0.0;
  for (int i = 0; i < 10; ++i) {
    heading += turn(rng);
    random_pts.push_back(random_pts.back() +
                         step(rng) * Vector2d(std::cos(heading), std::sin(heading)));
  }
  const std::vector<SplinePath> paths = {
      SplinePath(random_pts, false), SplinePath(figureEight(24), true),
      SplinePath(circlePoints(0.3, {1.0, 1.0}, 12, 0.0, M_PI), false)};
  for (const SplinePath& p : paths) {
    std::uniform_real_distribution<double> u(0.0, p.length());
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
      worst = std::max(worst, std::abs(p.tangent(u(rng)).norm() - 1.0));
    }
    EXPECT_LT(worst, 1e-6) << "path of length " << p.length();
  }
}

// Passes through every waypoint, at the arc length it reports for it; C2 across knots.
TEST(SplinePath, InterpolatesWaypointsAndIsC2) {
  const std::vector<Vector2d> pts = {{0.5, 0.5}, {1.5, 2.0}, {3.0, 1.0}, {3.5, 3.5}, {1.0, 3.8}};
  const SplinePath p(pts, false);
  ASSERT_EQ(p.waypointArcLengths().size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR((p.position(p.waypointArcLengths()[i]) - pts[i]).norm(), 0.0, 1e-9);
  }
  const double eps = 1e-7;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double u = p.waypointArcLengths()[i];
    EXPECT_NEAR((p.sample(u - eps).second - p.sample(u + eps).second).norm(), 0.0, 1e-4);
  }
  // Chord lengths are a lower bound on arc length.
  double chords = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) chords += (pts[i] - pts[i - 1]).norm();
  EXPECT_GT(p.length(), chords);
}

// On the figure-eight every point offset along the normal projects back to its own arc
// length when the hint is on its branch, including right at the self-crossing.
TEST(SplinePath, ProjectionOnSelfCrossingFigureEight) {
  const SplinePath p(figureEight(32), true);
  const double len = p.length();
  // The two passes through the crossing (2, 2) are at u = 0 and u = len / 2 (symmetry).
  EXPECT_NEAR((p.position(0.0) - Vector2d(2.0, 2.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p.position(0.5 * len) - Vector2d(2.0, 2.0)).norm(), 0.0, 1e-6);
  for (double u = 0.0; u < len; u += len / 400.0) {
    const auto s = p.sample(u);
    const Vector2d normal(-s.first.y(), s.first.x());
    const Vector2d q = s.position + 0.02 * normal;
    const double found = p.project(q, u + 0.05, 0.3);
    double diff = std::abs(found - u);
    diff = std::min(diff, len - diff);
    ASSERT_LT(diff, 1e-6) << "u = " << u;
  }
  // The crossing itself, from a hint on either branch.
  const Vector2d crossing(2.0, 2.0);
  EXPECT_LT(std::abs(p.project(crossing, 0.5 * len - 0.1, 0.3) - 0.5 * len), 1e-6);
  const double near_start = p.project(crossing, len - 0.1, 0.3);
  EXPECT_LT(std::min(near_start, len - near_start), 1e-6);
}

TEST(SplinePath, GlobalProjectionAndClamping) {
  const SplinePath p({{0.0, 0.0}, {4.0, 0.0}}, false);
  EXPECT_NEAR(p.project({1.3, 0.7}), 1.3, 1e-9);
  EXPECT_NEAR(p.project({-1.0, 0.2}), 0.0, 1e-12);
  EXPECT_NEAR(p.project({5.0, -0.2}), 4.0, 1e-12);
  // Hinted search stays within its window.
  EXPECT_NEAR(p.project({3.0, 0.0}, 1.0, 0.5), 1.5, 1e-12);
}

TEST(SplinePath, RejectsBadWaypoints) {
  EXPECT_THROW(SplinePath({{0.0, 0.0}}, false), std::invalid_argument);
  EXPECT_THROW(SplinePath({{0.0, 0.0}, {0.0, 0.0}, {1.0, 1.0}}, false), std::invalid_argument);
  EXPECT_THROW(SplinePath({{0.0, 0.0}, {NAN, 1.0}}, false), std::invalid_argument);
  EXPECT_THROW(SplinePath({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.5, 0.5}}, true),
               std::invalid_argument);
  // Waypoints whose spline nearly cusps (|kappa| about 346 1/m near the last point).
  try {
    SplinePath({{0.734, 3.186},
                {2.387, 3.119},
                {0.400, 1.783},
                {1.335, 1.837},
                {2.604, 0.571},
                {2.888, 0.226},
                {0.003, 3.754},
                {2.470, 3.969}},
               false);
    FAIL() << "hairpin accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
}
