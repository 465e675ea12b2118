// Trajectory follower: closed-loop tracking on a simulated unicycle with a speed bias and
// an initial offset, and known values worked out by hand — the reference of a
// constant-acceleration plan, the feedback terms' signs and sizes, plan switching by
// effective time, stopping on stale or missing inputs, saturation with anti-windup, the
// goal, loops and a self-crossing path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/sim/fleet_simulator.h"

using Eigen::Vector2d;
using mvpc::control::FollowerOutput;
using mvpc::control::FollowerSettings;
using mvpc::control::FollowerStatus;
using mvpc::control::TrajectoryFollower;
using mvpc::path::PlanarPose;
using mvpc::path::SplinePath;
using mvpc::plan::RobotPlan;
using mvpc::scenario::Robot;

namespace {

constexpr int kId = 4;

Robot makeRobot(const std::vector<Vector2d>& waypoints, bool loop) {
  Robot robot;
  robot.id = kId;
  robot.waypoints = waypoints;
  robot.loop = loop;
  robot.path = SplinePath(waypoints, loop);  // default Limits: s_max 0.2, omega_max 1
  return robot;
}

// Along x from the origin: u is x, the left normal is +y.
Robot straightRobot(double length) {
  return makeRobot({{0.0, 0.0}, {0.5 * length, 0.0}, {length, 0.0}}, false);
}

std::vector<Vector2d> circle(double r, int n) {
  std::vector<Vector2d> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    pts.push_back({2.0 + r * std::cos(a), 2.0 + r * std::sin(a)});
  }
  pts.back() = pts.front();
  return pts;
}

RobotPlan makePlan(const SplinePath& path, double start_u, double start_s,
                   std::vector<double> speeds, double dt = 1.0, long step = 0) {
  RobotPlan plan;
  plan.robot_id = kId;
  plan.step = step;
  plan.dt = dt;
  plan.start_u = start_u;
  plan.start_s = start_s;
  plan.speeds = std::move(speeds);
  plan.links.assign(plan.speeds.size(), {});
  mvpc::plan::integrate(path, &plan);
  return plan;
}

// A pose on the path at arc length u, heading along it, shifted `left` metres to the left.
PlanarPose poseOnPath(const SplinePath& path, double u, double left = 0.0) {
  const Vector2d t = path.tangent(u).normalized();
  const Vector2d p = path.position(u) + left * Vector2d(-t.y(), t.x());
  return {p.x(), p.y(), path.heading(u)};
}

// `plan` in force from `effective` on, expiring at `expires`.
void addPlan(TrajectoryFollower* follower, const RobotPlan& plan, double effective,
             double expires = std::numeric_limits<double>::infinity()) {
  std::string error;
  ASSERT_TRUE(follower->addPlan({plan, effective, expires}, &error)) << error;
}

void expectStopped(const FollowerOutput& out, FollowerStatus status) {
  EXPECT_EQ(out.status, status) << toString(out.status);
  EXPECT_EQ(out.v, 0.0);  // exactly zero, not small
  EXPECT_EQ(out.w, 0.0);
}

}  // namespace

// Must show: a curved path, a unicycle 5 % fast (both wheels: v and w) with a wheel lag
// and acceleration limit, starting 5 cm to the side of the path; the plan ramps up at the
// robot's acceleration. From 3 s on, the true position stays within 1 cm of the reference.
TEST(TrajectoryFollower, ConvergesOnCurvedPathWithSpeedBiasAndOffset) {
  // S-curve y = 0.3 sin(pi x) over x in [0, 3]: curvature up to 0.3 pi^2 = 3 /m, both signs.
  std::vector<Vector2d> waypoints;
  for (int i = 0; i <= 24; ++i) {
    const double x = 0.125 * i;
    waypoints.push_back({0.5 + x, 1.0 + 0.3 * std::sin(M_PI * x)});
  }
  Robot robot = makeRobot(waypoints, false);
  robot.limits.s_max = 0.2;
  robot.limits.a_max = 0.1;
  robot.limits.omega_max = 1.0;
  const SplinePath& path = robot.path;
  ASSERT_GT(path.length(), 3.0);

  // Speeds at 1 s steps: up at a_max to s_max, cruise, down at a_max to rest. Where the
  // curve is tightest, s_max * kappa = 0.6 rad/s < omega_max.
  std::vector<double> speeds = {0.1, 0.2};
  speeds.insert(speeds.end(), 11, 0.2);
  speeds.insert(speeds.end(), {0.1, 0.0});
  const RobotPlan plan = makePlan(path, 0.0, 0.0, speeds);
  ASSERT_LT(plan.arc_lengths.back(), path.length());  // 0.2 + 2.2 + 0.2 = 2.6 m

  auto run = [&](const FollowerSettings& settings, double* max_error_after_3s,
                 double* initial_error) {
    mvpc::sim::FleetSimulator sim(1000.0, mvpc::sim::DriveSettings(), mvpc::sim::NoiseSettings(),
                                  1);
    sim.addRobot(kId, poseOnPath(path, 0.0, 0.05), 1.05);
    TrajectoryFollower follower(robot, settings);
    addPlan(&follower, plan, 0.0);
    *max_error_after_3s = 0.0;
    const double tick = 1.0 / settings.rate;
    const int ticks = static_cast<int>(std::lround((plan.horizon() + 1.0) / tick));
    for (int k = 0; k <= ticks; ++k) {
      const double t = k * tick;
      const PlanarPose truth = sim.pose(kId);
      follower.setPose(truth, t);
      const FollowerOutput out = follower.update(t);
      EXPECT_EQ(out.status,
                t <= plan.horizon() ? FollowerStatus::kTracking : FollowerStatus::kPlanStale);
      const double error = std::hypot(out.reference.x - truth.x, out.reference.y - truth.y);
      if (k == 0) *initial_error = error;
      if (t >= 3.0) *max_error_after_3s = std::max(*max_error_after_3s, error);
      sim.setCommand(kId, out.v, out.w);
      sim.advance(tick);
    }
  };

  const FollowerSettings settings = mvpc::control::followerSettingsFor(robot.limits);
  EXPECT_DOUBLE_EQ(settings.rate, 50.0);
  double max_error = 0.0, initial = 0.0;
  run(settings, &max_error, &initial);
  EXPECT_NEAR(initial, 0.05, 1e-6);
  EXPECT_LT(max_error, 0.01);
  RecordProperty("max_error_after_3s_mm", std::to_string(1e3 * max_error));

  // The test has teeth: feed-forward alone keeps the 5 cm and adds 5 % of the distance.
  FollowerSettings open_loop = settings;
  open_loop.gains.along_kp = open_loop.gains.along_ki = 0.0;
  open_loop.gains.cross_kp = open_loop.gains.heading_kp = 0.0;
  run(open_loop, &max_error, &initial);
  EXPECT_GT(max_error, 0.05);
}

// u = a t^2 / 2 for a plan accelerating from rest at a = 0.1 m/s^2 (speeds 0.1, 0.2, 0.3 at
// 1 s steps), and the command is pure feed-forward when the pose sits on the reference.
TEST(TrajectoryFollower, ReferenceOfConstantAccelerationPlan) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;
  settings.v_max = 0.5;  // above the plan's 0.3 m/s
  TrajectoryFollower follower(robot, settings);
  addPlan(&follower, makePlan(robot.path, 0.0, 0.0, {0.1, 0.2, 0.3}), 100.0);
  for (double tau : {0.0, 0.5, 1.5, 2.25, 2.9}) {
    const double u = 0.5 * 0.1 * tau * tau, s = 0.1 * tau;
    follower.setPose({u, 0.0, 0.0}, 100.0 + tau);
    const FollowerOutput out = follower.update(100.0 + tau);
    ASSERT_TRUE(out.has_reference);
    EXPECT_NEAR(out.reference_u, u, 1e-12) << tau;
    EXPECT_NEAR(out.reference_s, s, 1e-12) << tau;
    EXPECT_NEAR(out.reference.x, u, 1e-6);
    EXPECT_NEAR(out.reference.y, 0.0, 1e-6);
    EXPECT_NEAR(out.reference.yaw, 0.0, 1e-6);
    EXPECT_EQ(out.status, FollowerStatus::kTracking);
    EXPECT_NEAR(out.along_error, 0.0, 1e-6);
    EXPECT_NEAR(out.v, s, 1e-5);  // errors ~0: v = s, w = s kappa = 0
    EXPECT_NEAR(out.w, 0.0, 1e-5);
  }
}

// On a circle of radius 0.8 m (left turn), w = s / R when on the reference.
TEST(TrajectoryFollower, FeedForwardTurnRateIsSpeedTimesCurvature) {
  const Robot robot = makeRobot(circle(0.8, 48), true);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 1.0, 0.15, {0.15, 0.15}), 0.0);
  follower.setPose(poseOnPath(robot.path, 1.0 + 0.15 * 0.7), 0.7);
  const FollowerOutput out = follower.update(0.7);
  EXPECT_EQ(out.status, FollowerStatus::kTracking);
  EXPECT_NEAR(out.v, 0.15, 1e-5);
  EXPECT_NEAR(out.w, 0.15 / 0.8, 1e-3);  // the spline through 48 points is a circle to ~1e-4
}

// Signs and sizes of each feedback term, by hand, on the straight path (kappa = 0) with
// the reference moving at 0.1 m/s and the default gains (kp_a 2, kc 100, kh 20):
TEST(TrajectoryFollower, FeedbackTermsHaveTheRightSignAndSize) {
  const Robot robot = straightRobot(3.0);
  const double u_ref = 0.5 + 0.1 * 1.0;  // 1 s into a plan from u 0.5 at 0.1 m/s
  auto tick = [&](const PlanarPose& pose) {
    TrajectoryFollower follower(robot, FollowerSettings());
    addPlan(&follower, makePlan(robot.path, 0.5, 0.1, {0.1, 0.1, 0.1}), 0.0);
    follower.setPose(pose, 1.0);
    return follower.update(1.0);
  };
  // 5 cm left, aligned: e_c = +0.05; v = 0.1; w = -v kc e_c = -0.1 * 100 * 0.05 = -0.5.
  FollowerOutput out = tick({u_ref, 0.05, 0.0});
  EXPECT_NEAR(out.cross_error, 0.05, 1e-9);
  EXPECT_NEAR(out.v, 0.1, 1e-9);
  EXPECT_NEAR(out.w, -0.5, 1e-6);
  // On the path, turned 0.1 rad left: w = -v kh e_h = -0.1 * 20 * 0.1 = -0.2.
  out = tick({u_ref, 0.0, 0.1});
  EXPECT_NEAR(out.heading_error, 0.1, 1e-9);
  EXPECT_NEAR(out.w, -0.2, 1e-6);
  // 2 cm behind: v = 0.1 + kp e_a = 0.1 + 2 * 0.02 = 0.14 (the integral starts at 0).
  out = tick({u_ref - 0.02, 0.0, 0.0});
  EXPECT_NEAR(out.along_error, 0.02, 1e-9);
  EXPECT_NEAR(out.v, 0.14, 1e-9);
  // Heading wraps: yaw 2 pi - 0.1 is 0.1 rad to the right, so it turns left: w = +0.2.
  out = tick({u_ref, 0.0, 2.0 * M_PI - 0.1});
  EXPECT_NEAR(out.heading_error, -0.1, 1e-9);
  EXPECT_NEAR(out.w, 0.2, 1e-6);
}

// The cross-track integral grows per metre travelled: held 1 cm left while moving at
// 0.1 m/s for 1 s (50 ticks of 20 ms), I = 50 * 0.01 m * 0.1 m/s * 0.02 s = 0.001 m^2, so
// with kc 100, ki 200: w = -v (kc e_c + ki I) = -0.1 (1 + 0.2) = -0.12 rad/s (-0.1 at first).
TEST(TrajectoryFollower, CrossTrackIntegralGrowsWithDistance) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;
  settings.gains.cross_ki = 200.0;
  TrajectoryFollower follower(robot, settings);
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, std::vector<double>(5, 0.1)), 0.0);
  FollowerOutput out;
  for (int k = 0; k <= 50; ++k) {
    const double t = 1.0 + 0.02 * k;
    follower.setPose({0.1 * t, 0.01, 0.0}, t);
    out = follower.update(t);
    if (k == 0) {
      EXPECT_NEAR(out.w, -0.1, 1e-9);
    }
  }
  EXPECT_NEAR(out.w, -0.12, 1e-9);
}

// Errors are taken at the pose's instant: a pose that was on the reference when taken,
// 0.1 s ago, is no along-track error (it would be 0.1 s * 0.1 m/s = 1 cm otherwise).
TEST(TrajectoryFollower, ErrorsAtThePoseInstant) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  follower.setPose({0.1 * 1.0, 0.0, 0.0}, 1.0);
  const FollowerOutput out = follower.update(1.1);
  EXPECT_NEAR(out.along_error, 0.0, 1e-9);
  EXPECT_NEAR(out.reference_u, 0.11, 1e-12);
  EXPECT_NEAR(out.v, 0.1, 1e-9);
}

// The derivative acts between distinct poses: 0 -> 1 cm of along error in 0.1 s is
// 0.1 m/s; with kd 0.5 alone, v = 0.1 + 0.5 * 0.1 = 0.15, also on a timer tick that repeats
// the last pose.
TEST(TrajectoryFollower, DerivativeOfAlongErrorBetweenPoses) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;
  settings.gains.along_kp = settings.gains.along_ki = 0.0;
  settings.gains.along_kd = 0.5;
  TrajectoryFollower follower(robot, settings);
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  follower.setPose({0.10, 0.0, 0.0}, 1.0);  // on the reference (u 0.10)
  EXPECT_NEAR(follower.update(1.0).v, 0.1, 1e-9);
  follower.setPose({0.10, 0.0, 0.0}, 1.1);  // stood still: reference at 0.11
  EXPECT_NEAR(follower.update(1.1).v, 0.15, 1e-9);
  EXPECT_NEAR(follower.update(1.12).v, 0.15, 1e-9);
}

// A plan is used from its effective time on, not before; an older one is refused.
TEST(TrajectoryFollower, SwitchesPlansByEffectiveTime) {
  const Robot robot = straightRobot(8.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 1.0, 0.1, {0.1, 0.1, 0.1, 0.1}, 1.0, 10), 10.0);
  addPlan(&follower, makePlan(robot.path, 5.0, 0.2, {0.2, 0.2, 0.2}, 1.0, 12), 12.0);

  FollowerOutput out = follower.update(9.5);
  expectStopped(out, FollowerStatus::kNoPlan);
  EXPECT_FALSE(out.has_reference);
  EXPECT_NEAR(follower.update(11.0).reference_u, 1.0 + 0.1 * 1.0, 1e-12);
  EXPECT_NEAR(follower.update(11.999).reference_u, 1.0 + 0.1 * 1.999, 1e-9);  // not yet 5
  EXPECT_NEAR(follower.update(12.0).reference_u, 5.0, 1e-12);
  EXPECT_NEAR(follower.update(12.5).reference_u, 5.0 + 0.2 * 0.5, 1e-12);

  std::string error;
  EXPECT_FALSE(follower.addPlan({makePlan(robot.path, 1.0, 0.1, {0.1}), 11.0}, &error));
  EXPECT_NE(error.find("before the plan in force"), std::string::npos) << error;
  RobotPlan other = makePlan(robot.path, 1.0, 0.1, {0.1});
  other.robot_id = kId + 1;
  EXPECT_FALSE(follower.addPlan({other, 13.0}, &error));
  EXPECT_NE(error.find("robot 5"), std::string::npos) << error;
  RobotPlan empty = other;
  empty.robot_id = kId;
  empty.speeds.clear();
  empty.arc_lengths.clear();
  EXPECT_FALSE(follower.addPlan({empty, 13.0}, &error));
}

// Missing or stale inputs stop the robot: exactly zero, with the reason as the status.
TEST(TrajectoryFollower, StopsWithoutFreshPlanOrPose) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;
  settings.pose_timeout = 0.25;
  TrajectoryFollower follower(robot, settings);
  follower.setPose({0.1, 0.0, 0.0}, 0.0);
  expectStopped(follower.update(0.0), FollowerStatus::kNoPlan);

  TrajectoryFollower no_pose(robot, settings);
  addPlan(&no_pose, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  expectStopped(no_pose.update(0.5), FollowerStatus::kNoPose);

  // Plan of 3 steps of 1 s taking effect at 0: in force until 3 s, stale after.
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  follower.setPose({0.29, 0.0, 0.0}, 2.9);
  EXPECT_EQ(follower.update(2.9).status, FollowerStatus::kTracking);
  follower.setPose({0.3, 0.0, 0.0}, 3.0);
  const FollowerOutput at_end = follower.update(3.0);
  EXPECT_EQ(at_end.status, FollowerStatus::kTracking);
  follower.setPose({0.3, 0.0, 0.0}, 3.01);
  const FollowerOutput stale = follower.update(3.01);
  expectStopped(stale, FollowerStatus::kPlanStale);
  EXPECT_TRUE(stale.has_reference);  // held at the plan's last point
  EXPECT_NEAR(stale.reference_u, 0.3, 1e-12);

  // Pose 0.24 s old: used; 0.26 s old: stale.
  addPlan(&follower, makePlan(robot.path, 0.3, 0.1, {0.1, 0.1, 0.1}), 3.0 + 1e-3);
  follower.setPose({0.3, 0.0, 0.0}, 3.0);
  EXPECT_EQ(follower.update(3.24).status, FollowerStatus::kTracking);
  EXPECT_GT(follower.update(3.24).v, 0.0);
  expectStopped(follower.update(3.26), FollowerStatus::kPoseStale);
}

// A plan past its expiry stops the robot although its horizon has not ended; a newer
// plan resumes tracking.
TEST(TrajectoryFollower, StopsOnAnExpiredPlan) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  RobotPlan plan = makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1, 0.1});
  addPlan(&follower, plan, 0.0, 2.5);  // expires 2.5 s into a 4 s horizon
  follower.setPose({0.249, 0.0, 0.0}, 2.49);
  EXPECT_EQ(follower.update(2.49).status, FollowerStatus::kTracking);
  follower.setPose({0.251, 0.0, 0.0}, 2.51);
  const FollowerOutput expired = follower.update(2.51);
  expectStopped(expired, FollowerStatus::kPlanExpired);
  EXPECT_STREQ(toString(expired.status), "plan expired (not replaced in time)");
  addPlan(&follower, makePlan(robot.path, 0.25, 0.1, {0.1, 0.1, 0.1, 0.1}), 2.52);
  follower.setPose({0.252, 0.0, 0.0}, 2.52);
  EXPECT_EQ(follower.update(2.52).status, FollowerStatus::kTracking);
}

// The watchdog deadline is whichever input goes stale first, and a tick just after it stops.
TEST(TrajectoryFollower, WatchdogDeadlineIsTheFirstInputToGoStale) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;
  settings.pose_timeout = 0.25;
  TrajectoryFollower follower(robot, settings);
  EXPECT_EQ(follower.watchdogDeadline(), std::numeric_limits<double>::infinity());
  follower.setPose({0.0, 0.0, 0.0}, 0.0);
  EXPECT_DOUBLE_EQ(follower.watchdogDeadline(), 0.25);  // no plan yet: the pose's timeout
  // Four 1 s steps from 0 (horizon end 4 s), expiring at 2.5 s.
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1, 0.1}), 0.0, 2.5);
  follower.setPose({0.2, 0.0, 0.0}, 2.0);
  EXPECT_EQ(follower.update(2.0).status, FollowerStatus::kTracking);
  EXPECT_DOUBLE_EQ(follower.watchdogDeadline(), 2.25);  // pose 2.0 + 0.25 before expiry 2.5
  follower.setPose({0.24, 0.0, 0.0}, 2.4);
  EXPECT_EQ(follower.update(2.4).status, FollowerStatus::kTracking);
  EXPECT_DOUBLE_EQ(follower.watchdogDeadline(), 2.5);  // now the plan's expiry
  expectStopped(follower.update(2.5 + 1e-6), FollowerStatus::kPlanExpired);
  // Without an expiry the plan's horizon end bounds it: a newer plan of two steps from 3 s.
  addPlan(&follower, makePlan(robot.path, 0.3, 0.1, {0.1, 0.1}), 3.0);
  follower.setPose({0.3, 0.0, 0.0}, 4.9);
  EXPECT_EQ(follower.update(4.9).status, FollowerStatus::kTracking);
  EXPECT_DOUBLE_EQ(follower.watchdogDeadline(), 5.0);
}

// A non-finite pose is refused: zero command saying why, until a finite one arrives.
TEST(TrajectoryFollower, RejectsNonFinitePose) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const PlanarPose& bad :
       {PlanarPose{nan, 0.0, 0.0}, PlanarPose{0.1, inf, 0.0}, PlanarPose{0.1, 0.0, nan}}) {
    follower.setPose(bad, 1.0);
    const FollowerOutput out = follower.update(1.0);
    expectStopped(out, FollowerStatus::kPoseInvalid);
    EXPECT_STREQ(toString(out.status), "pose invalid (not finite)");
  }
  follower.setPose({0.1, 0.0, 0.0}, 1.0);
  EXPECT_EQ(follower.update(1.0).status, FollowerStatus::kTracking);
}

// Found by fuzz/fuzz_pose_message: a plan of a tiny (but positive, so accepted) dt ticked
// long after it took effect counted its steps in an int, which overflowed (undefined; in
// practice a negative index into the plan). Past its horizon the plan holds its end.
// A robot 0.6 m from its path (max_path_offset 0.5 m) is stopped, not steered back hard;
// 0.4 m off it is still tracked. Put back on the path it tracks again. A pose hundreds of
// metres away along the path's line (beyond the projection window) is as far from the
// window's nearest point: stopped too.
TEST(TrajectoryFollower, StopsFarFromItsPath) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 0.5, 0.1, {0.1, 0.1, 0.1}), 0.0);
  follower.setPose(poseOnPath(robot.path, 0.6, 0.6), 1.0);
  expectStopped(follower.update(1.0), FollowerStatus::kOffPath);
  follower.setPose(poseOnPath(robot.path, 0.6, 0.4), 1.02);
  FollowerOutput out = follower.update(1.02);
  EXPECT_EQ(out.status, FollowerStatus::kTracking) << toString(out.status);
  EXPECT_GT(out.v, 0.0);
  follower.setPose(poseOnPath(robot.path, 0.6), 1.04);
  EXPECT_EQ(follower.update(1.04).status, FollowerStatus::kTracking);
  follower.setPose({300.0, 0.0, 0.0}, 1.06);
  expectStopped(follower.update(1.06), FollowerStatus::kOffPath);
}

TEST(TrajectoryFollower, PlanTickedFarPastItsHorizonStops) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  const RobotPlan plan = makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}, 1e-6);
  const double later = 3000.0;  // s: 3e9 steps of 1 us, beyond an int
  double u = 0.0, s = 0.0;
  plan.stateAt(later, &u, &s);
  EXPECT_DOUBLE_EQ(u, plan.arc_lengths.back());
  EXPECT_EQ(s, 0.0);
  addPlan(&follower, plan, 0.0);
  follower.setPose(poseOnPath(robot.path, 0.1), later);
  expectStopped(follower.update(later), FollowerStatus::kPlanStale);
}

// The emergency stop holds the command at exactly zero whatever else holds, and tracking
// resumes once it is released.
TEST(TrajectoryFollower, EmergencyStopHoldsZeroUntilReleased) {
  const Robot robot = straightRobot(3.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1, 0.1, 0.1}), 0.0);
  follower.setPose({0.1, 0.0, 0.0}, 1.0);
  EXPECT_GT(follower.update(1.0).v, 0.0);
  follower.setEstop(true);
  const FollowerOutput stopped = follower.update(1.0);
  expectStopped(stopped, FollowerStatus::kEstop);
  EXPECT_TRUE(stopped.has_reference);  // the reference is still reported
  follower.setPose({0.1, 0.0, 0.0}, 1.5);
  expectStopped(follower.update(1.5), FollowerStatus::kEstop);
  follower.setEstop(false);
  const FollowerOutput resumed = follower.update(1.5);
  EXPECT_EQ(resumed.status, FollowerStatus::kTracking);
  EXPECT_GT(resumed.v, 0.0);
}

// Reference at rest at the path end and the robot within 2 cm of the goal: stop. 5 cm
// short: keep tracking (v = kp e_a = 2 * 0.05 = 0.1).
TEST(TrajectoryFollower, StopsAtGoal) {
  const Robot robot = straightRobot(2.0);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, mvpc::plan::restingPlan(robot.path, kId, 30, 1.0, 5, 2.0, 0.0, -0.1), 30.0);
  follower.setPose({2.01, 0.005, 0.0}, 31.0);
  expectStopped(follower.update(31.0), FollowerStatus::kAtGoal);
  follower.setPose({1.95, 0.0, 0.0}, 31.1);
  const FollowerOutput short_of_goal = follower.update(31.1);
  EXPECT_EQ(short_of_goal.status, FollowerStatus::kTracking);
  EXPECT_NEAR(short_of_goal.v, 0.1, 1e-6);
}

// Saturation: v <= v_max, |w| <= w_max. Anti-windup: a robot held back for 5 s (the
// command at v_max from 0.61 s on) does not wind up the integral, so it overshoots its
// reference by about 1.4 cm when it catches up. By hand (reference 0.1 m/s, kp 2, ki 1,
// v_max 0.24): until saturation e = 0.1 t and v = 0.1 + 0.2 t + 0.05 t^2 reaches 0.24 at
// t = 0.608 s with the integral I0 = 0.05 t^2 = 0.0185 m s, then held. Released, it
// leaves the limit at e0 = (0.14 - I0) / 2 = 0.0608 m; then I'' + 2 I' + I = 0 (double
// pole at -1), I(0) = I0, I'(0) = e0, so e = I' = (e0 - (e0 + I0) t) e^-t, least at
// t = 1.77 s: -(e0 + I0) e^-1.77 = -13.5 mm (a little more with the 20 ms tick). Wound up
// over the 5 s instead (I ~ 1.2 m s), the overshoot would be tens of cm. The integral
// bound is lifted here so that only anti-windup keeps it down.
TEST(TrajectoryFollower, SaturatesWithoutWindingUp) {
  const Robot robot = straightRobot(3.0);
  FollowerSettings settings;  // v_max 0.24, w_max 1.2
  settings.gains.along_integral_max = 100.0;
  auto overshoot = [&](const FollowerSettings& s) {
    TrajectoryFollower follower(robot, s);
    // 0.1 m/s for 20 s, then to rest: ends at 0.1 * 20 + 0.05 = 2.05 m.
    std::vector<double> speeds(20, 0.1);
    speeds.push_back(0.0);
    addPlan(&follower, makePlan(robot.path, 0.0, 0.1, speeds), 0.0);
    double x = 0.0, most_ahead = 0.0;
    const double tick = 0.02;
    for (int k = 0; k * tick <= 20.0; ++k) {
      const double t = k * tick;
      follower.setPose({x, 0.0, 0.0}, t);
      const FollowerOutput out = follower.update(t);
      EXPECT_LE(out.v, s.v_max);
      EXPECT_GE(out.v, 0.0);
      most_ahead = std::max(most_ahead, x - out.reference_u);
      if (t >= 1.0 && t < 5.0) {
        EXPECT_EQ(out.v, s.v_max) << t;  // held back: saturated
      }
      if (t >= 5.0) x += out.v * tick;  // released: a perfect kinematic robot
    }
    return most_ahead;
  };
  const double with_anti_windup = overshoot(settings);
  EXPECT_GT(with_anti_windup, 0.012);
  EXPECT_LT(with_anti_windup, 0.016);

  // The turn rate saturates too: 30 cm left at 0.1 m/s asks w = -0.1 * 100 * 0.3 = -3.
  TrajectoryFollower follower(robot, settings);
  addPlan(&follower, makePlan(robot.path, 0.0, 0.1, {0.1}), 0.0);
  follower.setPose({0.05, 0.3, 0.0}, 0.5);
  EXPECT_DOUBLE_EQ(follower.update(0.5).w, -settings.w_max);
}

// A loop's plan is unwrapped (second lap: u > U); the projection is not. The along error
// is still the short way round: ~0, not -U.
TEST(TrajectoryFollower, LoopPlansAreUnwrapped) {
  const Robot robot = makeRobot(circle(0.8, 48), true);
  const double U = robot.path.length();
  EXPECT_NEAR(U, 2.0 * M_PI * 0.8, 1e-3);
  TrajectoryFollower follower(robot, FollowerSettings());
  addPlan(&follower, makePlan(robot.path, U + 0.2, 0.1, {0.1, 0.1}), 0.0);
  follower.setPose(poseOnPath(robot.path, U + 0.2 + 0.05 - 0.01), 0.5);  // 1 cm behind
  const FollowerOutput out = follower.update(0.5);
  EXPECT_EQ(out.status, FollowerStatus::kTracking);
  EXPECT_NEAR(out.along_error, 0.01, 1e-6);
  // Across the seam: reference at U - 0.01 + 0.02 (next lap), robot 1 cm before the seam.
  TrajectoryFollower seam(robot, FollowerSettings());
  addPlan(&seam, makePlan(robot.path, U - 0.01, 0.1, {0.1, 0.1}), 0.0);
  seam.setPose(poseOnPath(robot.path, U - 0.01), 0.2);
  EXPECT_NEAR(seam.update(0.2).along_error, 0.02, 1e-6);
}

// On a figure-eight the two branches meet at the crossing: a pose exactly there is as
// near to both. Tracking through it, the projection stays on the branch being driven.
TEST(TrajectoryFollower, ProjectionKeepsItsBranchThroughACrossing) {
  std::vector<Vector2d> waypoints;
  for (int i = 0; i <= 32; ++i) {
    const double a = 2.0 * M_PI * i / 32;
    waypoints.push_back({2.0 + 1.5 * std::sin(a), 2.0 + 0.75 * std::sin(2.0 * a)});
  }
  waypoints.back() = waypoints.front();
  const Robot robot = makeRobot(waypoints, true);
  const SplinePath& path = robot.path;
  // The crossing (2, 2) is at u = 0 and at u = U / 2 (by symmetry).
  ASSERT_LT((path.position(0.5 * path.length()) - Vector2d(2.0, 2.0)).norm(), 1e-6);
  TrajectoryFollower follower(robot, FollowerSettings());
  const double start = 0.5 * path.length() - 0.3;
  addPlan(&follower, makePlan(path, start, 0.2, std::vector<double>(4, 0.2)), 0.0);
  for (int k = 0; k <= 150; ++k) {  // 3 s at 50 Hz, through the crossing at 1.5 s
    const double t = 0.02 * k;
    follower.setPose(poseOnPath(path, start + 0.2 * t), t);
    const FollowerOutput out = follower.update(t);
    ASSERT_NEAR(out.along_error, 0.0, 1e-4) << "t " << t;
    ASSERT_NEAR(out.heading_error, 0.0, 1e-4) << "t " << t;
  }
}

// --- live tuning: the one validator, the change log, new settings at the next tick ---

TEST(FollowerSettingsCheck, NamesTheFieldAndWhatIsWrong) {
  const mvpc::scenario::Limits limits;  // s_max 0.2 m/s, omega_max 1 rad/s
  FollowerSettings s = mvpc::control::followerSettingsFor(limits);
  EXPECT_FALSE(mvpc::control::checkFollowerSettings(s, limits));
  s.gains.along_kp = 120.0;
  auto problem = mvpc::control::checkFollowerSettings(s, limits);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "along/kp = 120 is outside [0, 100]");
  s = mvpc::control::followerSettingsFor(limits);
  s.v_max = 0.1;  // below the robot's s_max: the plans would be out of reach
  problem = mvpc::control::checkFollowerSettings(s, limits);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "v_max = 0.1 is outside [0.2, 10]");
  // Stable only for cross ki < heading kp x cross kp = 20 x 100 = 2000.
  s = mvpc::control::followerSettingsFor(limits);
  s.gains.cross_ki = 1999.0;
  EXPECT_FALSE(mvpc::control::checkFollowerSettings(s, limits));
  s.gains.cross_ki = 2000.0;
  problem = mvpc::control::checkFollowerSettings(s, limits);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->name, "cross/ki");
  EXPECT_EQ(problem->text(),
            "cross/ki = 2000 must be below heading/kp x cross/kp = 2000 (otherwise the "
            "cross-track loop is unstable)");
  s.gains.cross_ki = std::numeric_limits<double>::quiet_NaN();
  problem = mvpc::control::checkFollowerSettings(s, limits);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "cross/ki = nan is outside [0, 1e+06]");
}

TEST(FollowerSettingsCheck, DescribesWhatChangedOldToNew) {
  const auto fields = mvpc::control::followerSettingFields(mvpc::scenario::Limits());
  const FollowerSettings before;
  FollowerSettings after = before;
  EXPECT_EQ(mvpc::scenario::describeChanges(fields, before, after), "");
  after.rate = 100.0;
  after.gains.along_kp = 1.2;
  EXPECT_EQ(mvpc::scenario::describeChanges(fields, before, after),
            "rate 50 -> 100, along/kp 2 -> 1.2");
}

namespace {

// Straight path, plan from u 1 at a steady 0.1 m/s (in force from t = 0), no along-track
// integral or derivative: a pose 5 cm behind the reference gets v = 0.1 + kp * 0.05.
struct SteadyAlongTrack {
  Robot robot = straightRobot(4.0);
  FollowerSettings settings;
  TrajectoryFollower follower;
  explicit SteadyAlongTrack(double along_ki)
      : settings(withAlongKi(along_ki)), follower(robot, settings) {
    addPlan(&follower, makePlan(robot.path, 1.0, 0.1, std::vector<double>(10, 0.1)), 0.0);
  }
  static FollowerSettings withAlongKi(double ki) {
    FollowerSettings s;
    s.gains.along_ki = ki;
    return s;
  }
  // A pose 5 cm behind the reference at t (u = x on this path), ticked at t.
  FollowerOutput tick(double t) {
    follower.setPose({1.0 + 0.1 * t - 0.05, 0.0, 0.0}, t);
    return follower.update(t);
  }
};

}  // namespace

TEST(TrajectoryFollowerTuning, NewProportionalGainActsAtTheNextTick) {
  SteadyAlongTrack run(0.0);
  FollowerOutput out = run.tick(1.0);
  EXPECT_NEAR(out.along_error, 0.05, 1e-9);
  EXPECT_NEAR(out.v, 0.1 + 2.0 * 0.05, 1e-9);  // 0.2
  EXPECT_NEAR(out.w, 0.0, 1e-9);
  FollowerSettings tuned = run.follower.settings();
  tuned.gains.along_kp = 1.0;
  run.follower.setSettings(tuned);
  out = run.follower.update(1.0);
  EXPECT_NEAR(out.v, 0.1 + 1.0 * 0.05, 1e-9);  // 0.15
  EXPECT_EQ(run.follower.settings().gains.along_kp, 1.0);
}

// ki 1: after one 0.1 s tick 5 cm behind, I = 0.05 * 0.1 = 0.005 m s and the term ki I
// = 0.005 m/s. kp 0 isolates it: v = 0.1 + 0.005.
TEST(TrajectoryFollowerTuning, IntegralTermIsCarriedOverAGainChange) {
  SteadyAlongTrack run(1.0);
  FollowerSettings tuned = run.follower.settings();
  tuned.gains.along_kp = 0.0;
  run.follower.setSettings(tuned);
  EXPECT_NEAR(run.tick(1.0).v, 0.1, 1e-12);    // first tick: nothing integrated yet
  EXPECT_NEAR(run.tick(1.1).v, 0.105, 1e-12);  // I = 0.005
  // ki 1 -> 2: I becomes 0.0025, the term stays 0.005 (ticked again at 1.1: dt = 0).
  tuned.gains.along_ki = 2.0;
  run.follower.setSettings(tuned);
  EXPECT_NEAR(run.follower.update(1.1).v, 0.105, 1e-12);
  // The new gain acts on what is integrated from now: I = 0.0025 + 0.005, v = 0.1 + 2 I.
  EXPECT_NEAR(run.tick(1.2).v, 0.1 + 2.0 * 0.0075, 1e-12);
  // A lower bound on the term clamps it at the next tick: 0.01 m/s.
  tuned.gains.along_integral_max = 0.01;
  run.follower.setSettings(tuned);
  EXPECT_NEAR(run.follower.update(1.2).v, 0.11, 1e-12);
  // Off, then on again: the integral restarts from zero.
  tuned.gains.along_ki = 0.0;
  run.follower.setSettings(tuned);
  EXPECT_NEAR(run.follower.update(1.2).v, 0.1, 1e-12);
  tuned.gains.along_ki = 2.0;
  run.follower.setSettings(tuned);
  EXPECT_NEAR(run.follower.update(1.2).v, 0.1, 1e-12);
  EXPECT_NEAR(run.tick(1.3).v, 0.1 + 2.0 * 0.005, 1e-12);
}
