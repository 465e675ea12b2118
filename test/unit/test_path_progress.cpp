// From measured poses to start states: progress along a path (loops unwrap, crossings do
// not jump branch) and the start state predicted for the next plan. Expected values are
// worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "mvpc_testbed/plan/path_progress.h"

using Eigen::Vector2d;
using mvpc::path::SplinePath;
using mvpc::plan::PathProgress;
using mvpc::plan::predictStart;
using mvpc::plan::RobotPlan;
using mvpc::plan::RobotState;

namespace {

std::vector<Vector2d> circle(double r, int n) {  // closed: last point equals the first
  std::vector<Vector2d> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = 2 * M_PI * (i % n) / n;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return pts;
}

mvpc::scenario::Robot straightRobot(double length) {
  mvpc::scenario::Robot r;
  r.id = 1;
  r.waypoints = {{0, 0}, {length, 0}};
  r.path = SplinePath(r.waypoints, false);
  return r;
}

// A plan of 4 steps of dt = 1 s from (u, s) = (1, 0): speeds 0.1, 0.2, 0.2, 0.
RobotPlan rampPlan(const SplinePath& path) {
  RobotPlan plan;
  plan.robot_id = 1;
  plan.dt = 1.0;
  plan.start_u = 1.0;
  plan.start_s = 0.0;
  plan.speeds = {0.1, 0.2, 0.2, 0.0};
  mvpc::plan::integrate(path, &plan);  // u: 1.05, 1.2, 1.4, 1.5
  return plan;
}

}  // namespace

TEST(PathProgress, UnwrapsLapsOfALoop) {
  const SplinePath loop(circle(1.0, 16), true);
  PathProgress progress(loop, 0.3);
  // Drive twice round in 200 steps of 2 pi / 100 rad: 2 laps of the path length.
  for (int i = 0; i <= 200; ++i) {
    const double a = 2 * M_PI * i / 100;
    progress.update({std::cos(a), std::sin(a)});
  }
  EXPECT_NEAR(progress.u(), 2 * loop.length(), 1e-3);
  EXPECT_NEAR(loop.length(), 2 * M_PI, 2e-3);  // the spline circle is nearly exact
  EXPECT_LT(progress.offPath(), 1e-3);
}

TEST(PathProgress, StaysOnItsBranchThroughACrossing) {
  // A figure-eight crossing itself at the origin: lobes at x = -1 and x = +1.
  std::vector<Vector2d> pts;
  for (int i = 0; i <= 32; ++i) {
    const double t = 2 * M_PI * (i % 32) / 32;
    pts.emplace_back(std::sin(t), std::sin(t) * std::cos(t));
  }
  const SplinePath eight(pts, true);
  PathProgress progress(eight, 0.2);
  double last = progress.update(eight.position(0.0));
  // Follow the path itself in 2 cm steps through both passes of the crossing: u must
  // grow by 2 cm each time (a jump to the other branch would break it).
  for (double u = 0.02; u < eight.length(); u += 0.02) {
    const double now = progress.update(eight.position(u));
    EXPECT_NEAR(now - last, 0.02, 1e-4) << "at u = " << u;
    last = now;
  }
}

TEST(PredictStart, CarriesTheMeasuredOffsetAlongThePlan) {
  const auto robot = straightRobot(3.0);
  const RobotPlan plan = rampPlan(robot.path);
  // Plan in force from t = 10 s. At 10.5 s the plan is at u = 1 + 0.5 * 0.1 * 0.25 =
  // 1.0125 (speed ramps at 0.1 m/s^2); at 12 s (2 steps) at 1.2 with s = 0.2. Measured 1 cm
  // behind the plan at 10.5 s -> expected at 12 s: 1.19 at the plan's speed 0.2.
  const RobotState s = predictStart(robot, &plan, 10.0, 1.0025, 10.5, 12.0, 1e-3);
  EXPECT_NEAR(s.u, 1.19, 1e-12);
  EXPECT_NEAR(s.s, 0.2, 1e-12);
}

TEST(PredictStart, WithoutAPlanTheRobotIsAtRestWhereMeasured) {
  const auto robot = straightRobot(3.0);
  const RobotState s = predictStart(robot, nullptr, 0.0, 0.4, 3.0, 4.0, 1e-3);
  EXPECT_DOUBLE_EQ(s.u, 0.4);
  EXPECT_DOUBLE_EQ(s.s, 0.0);
}

TEST(PredictStart, StaysOnThePathAndSnapsToTheGoal) {
  const auto robot = straightRobot(1.45);  // the plan's end (1.5) lies beyond the goal
  const RobotPlan plan = rampPlan(robot.path);
  // After the plan (t >= 14 s) it rests at 1.5: clamped to the path end 1.45, at rest.
  RobotState s = predictStart(robot, &plan, 10.0, 1.5, 14.0, 15.0, 1e-3);
  EXPECT_DOUBLE_EQ(s.u, 1.45);
  EXPECT_DOUBLE_EQ(s.s, 0.0);
  // Measured 8 mm short of the goal at rest: within a 1 cm tolerance it is the goal.
  const auto goal_robot = straightRobot(1.508);
  s = predictStart(goal_robot, &plan, 10.0, 1.5, 14.0, 15.0, 0.01);
  EXPECT_DOUBLE_EQ(s.u, 1.508);
  EXPECT_DOUBLE_EQ(s.s, 0.0);
  // ... but not within 1 mm.
  s = predictStart(goal_robot, &plan, 10.0, 1.5, 14.0, 15.0, 1e-3);
  EXPECT_DOUBLE_EQ(s.u, 1.5);
}
