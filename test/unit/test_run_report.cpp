// Time alignment and figures of the run report (rmse_report's core), on synthetic logs
// whose answers are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "mvpc_testbed/eval/run_report.h"

using Eigen::Vector2d;
using mvpc::eval::angleDifference;
using mvpc::eval::makeRunReport;
using mvpc::eval::ReportSettings;
using mvpc::eval::RunRecording;
using mvpc::eval::RunReport;
using mvpc::eval::TimedPlan;
using mvpc::eval::TimedPose;
using mvpc::plan::RobotPlan;
using mvpc::scenario::Robot;
using mvpc::scenario::Scenario;

namespace {

constexpr double kEpoch = 100.0;  // s: the run's clock does not start at 0

Robot robotOn(int id, std::vector<Vector2d> waypoints, bool closed = false) {
  Robot r;
  r.id = id;
  r.waypoints = waypoints;
  r.loop = closed;
  r.path = mvpc::path::SplinePath(waypoints, closed);
  return r;
}

Scenario scenarioOf(std::vector<Robot> robots) {
  Scenario sc;
  sc.robots = std::move(robots);
  sc.planner.dt = 1.0;
  sc.planner.d_safe = 0.3;
  sc.planner.eta_d = 1.0;
  sc.planner.n_conn = 1;
  return sc;
}

// A plan of `robot` for RH step `step`, in force from kEpoch + effective.
TimedPlan planOf(const Robot& robot, long step, double effective, double u0, double s0,
                 std::vector<double> speeds) {
  TimedPlan p;
  p.effective = kEpoch + effective;
  p.plan.robot_id = robot.id;
  p.plan.step = step;
  p.plan.dt = 1.0;
  p.plan.start_u = u0;
  p.plan.start_s = s0;
  p.plan.speeds = std::move(speeds);
  p.plan.links.assign(p.plan.speeds.size(), {});
  mvpc::plan::integrate(robot.path, &p.plan);
  return p;
}

TimedPose poseAt(double t, double x, double y, double yaw = 0.0) {
  return {kEpoch + t, {x, y, yaw}};
}

const Robot kStraight = robotOn(1, {{0, 0}, {4, 0}});  // along +x, heading 0

}  // namespace

TEST(RunReport, AngleDifferenceWraps) {
  EXPECT_NEAR(angleDifference(-M_PI + 0.01, M_PI - 0.01), 0.02, 1e-12);
  EXPECT_NEAR(angleDifference(2 * M_PI + 0.05, 0.0), 0.05, 1e-12);
  EXPECT_NEAR(angleDifference(-M_PI, 0.0), M_PI, 1e-12);  // (-pi, pi]: pi, not -pi
}

TEST(RunReport, ConstantLateralOffsetGivesExactlyThatRmse) {
  // Desired: u = 0.1 t along +x from t = 0 (start speed 0.1, all speeds 0.1). Actual: the
  // desired shifted 3 cm to the left, every 0.1 s over [0, 8]: 81 samples, each 0.03 m off,
  // all of it cross-track (+: left), none along-track, heading exact.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 0, 0.0, 0.0, 0.1, std::vector<double>(10, 0.1))};
  for (int n = 0; n <= 80; ++n) rec.robots[1].pose.push_back(poseAt(0.1 * n, 0.01 * n, 0.03));
  const RunReport report = makeRunReport(scenarioOf({kStraight}), rec);
  const auto& r = report.robots.at(0);
  ASSERT_EQ(r.samples.size(), 81u);
  EXPECT_NEAR(r.position.rms, 0.03, 1e-9);
  EXPECT_NEAR(r.position.max, 0.03, 1e-9);
  EXPECT_NEAR(r.cross.rms, 0.03, 1e-9);
  EXPECT_NEAR(r.samples.at(40).cross, 0.03, 1e-9);  // left of the path: positive
  EXPECT_NEAR(r.along.rms, 0.0, 1e-9);
  EXPECT_NEAR(r.heading.rms, 0.0, 1e-12);
  EXPECT_NEAR(r.samples.at(40).desired.x, 0.4, 1e-12);  // t = 4: u = 0.4
  EXPECT_NEAR(r.samples.at(40).t, 4.0, 1e-9);           // times after the epoch
}

TEST(RunReport, CombinedOffsetSplitsIntoAlongAndCross) {
  // Actual = desired + (0.02, -0.03), yaw 2 pi + 0.05: |e| = sqrt(0.02^2 + 0.03^2)
  // = 0.0360555; the robot is 2 cm ahead (along = u_d - u = -0.02) and 3 cm right
  // (cross = -0.03); heading error 0.05 rad once wrapped.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 0, 0.0, 0.0, 0.1, std::vector<double>(10, 0.1))};
  for (int n = 0; n <= 80; ++n)
    rec.robots[1].pose.push_back(poseAt(0.1 * n, 0.01 * n + 0.02, -0.03, 2 * M_PI + 0.05));
  const auto r = makeRunReport(scenarioOf({kStraight}), rec).robots.at(0);
  EXPECT_NEAR(r.position.rms, std::sqrt(0.0013), 1e-9);
  EXPECT_NEAR(r.along.rms, 0.02, 1e-9);
  EXPECT_NEAR(r.samples.at(10).along, -0.02, 1e-9);
  EXPECT_NEAR(r.cross.rms, 0.03, 1e-9);
  EXPECT_NEAR(r.samples.at(10).cross, -0.03, 1e-9);
  EXPECT_NEAR(r.heading.rms, 0.05, 1e-9);
}

TEST(RunReport, IrregularAndMissingTimestampsUseTheExactInstant) {
  // Speeds 0.1, 0.2, 0.2, 0.2, 0.1, 0 from rest, linear within each step:
  //   step 1 (t in [0,1]): u = 0.05 t^2                 u(1) = 0.05
  //   step 2: u = 0.05 + 0.1 f + 0.05 f^2               u(2) = 0.2
  //   steps 3, 4: + 0.2 f                               u(3) = 0.4, u(4) = 0.6
  //   step 5: u = 0.6 + 0.2 f - 0.05 f^2                u(5) = 0.75
  //   step 6: u = 0.75 + 0.1 f - 0.05 f^2               u(6) = 0.8, then at rest.
  // Samples, recorded out of order, one before the plan, one repeated, a 2.55 s gap
  // (longer than the 0.3 m projection window at these speeds):
  //   t = 0.13 -> u = 0.000845; 0.5 -> 0.0125; 1.7 -> 0.05 + 0.07 + 0.0245 = 0.1445;
  //   4.25 -> 0.6 + 0.05 - 0.003125 = 0.646875; 4.3 -> 0.6 + 0.06 - 0.0045 = 0.6555;
  //   7.9 -> 0.8 (past the plan's speeds, at rest).
  // Each placed on the desired point, offset left by 1, 2, ..., 6 cm in time order:
  // RMS = 0.01 sqrt((1 + 4 + 9 + 16 + 25 + 36) / 6) = 0.01 sqrt(91 / 6) = 0.0389444.
  const std::vector<double> t = {0.13, 0.5, 1.7, 4.25, 4.3, 7.9};
  const std::vector<double> u = {0.000845, 0.0125, 0.1445, 0.646875, 0.6555, 0.8};
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 0, 0.0, 0.0, 0.0, {0.1, 0.2, 0.2, 0.2, 0.1, 0.0})};
  auto& pose = rec.robots[1].pose;
  for (int i : {3, 0, 5, 1, 4, 2}) pose.push_back(poseAt(t[i], u[i], 0.01 * (i + 1)));
  pose.push_back(poseAt(-0.4, 0.0, 0.0));  // before the first plan: no sample
  pose.push_back(poseAt(7.9, 0.5, 0.5));   // repeated stamp: the first one is kept
  const auto r = makeRunReport(scenarioOf({kStraight}), rec).robots.at(0);
  ASSERT_EQ(r.samples.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.samples[i].t, t[i], 1e-9);
    EXPECT_NEAR(r.samples[i].desired_u, u[i], 1e-9) << "t = " << t[i];
    EXPECT_NEAR(r.samples[i].along, 0.0, 1e-6) << "t = " << t[i];
  }
  EXPECT_NEAR(r.samples[2].planned_speed, 0.17, 1e-12);   // 0.1 + 0.1 * 0.7
  EXPECT_NEAR(r.samples[3].planned_speed, 0.175, 1e-12);  // 0.2 - 0.1 * 0.25
  EXPECT_NEAR(r.samples[5].planned_speed, 0.0, 1e-12);
  EXPECT_NEAR(r.position.rms, 0.01 * std::sqrt(91.0 / 6.0), 1e-9);
  EXPECT_NEAR(r.cross.rms, 0.01 * std::sqrt(91.0 / 6.0), 1e-9);
  EXPECT_NEAR(r.position.max, 0.06, 1e-9);
}

TEST(RunReport, PlanReplacedMidRunIsFollowedFromItsStamp) {
  // Plan A (step 0, from t = 0): 0.1 m/s throughout, u = 0.1 t. Plan B (step 2, from
  // t = 2): brakes from 0.1 to rest within step 3: u = 0.2 + 0.1 f - 0.05 f^2, then 0.25.
  // The robot keeps going at 0.1 m/s (it follows A). Samples every 0.5 s over [0, 5]:
  //   t <= 2: error 0 (t = 2 is already under B, which starts where A is);
  //   2.5: 0.25 - 0.2375 = 0.0125; 3: 0.3 - 0.25 = 0.05; 3.5: 0.1; 4: 0.15; 4.5: 0.2; 5: 0.25.
  //   Sum of squares 0.00015625 + 0.0025 + 0.01 + 0.0225 + 0.04 + 0.0625 = 0.13765625:
  //   RMS over 11 = sqrt(0.0125142) = 0.111867; under B (7 samples) sqrt(0.0196652) = 0.140233.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 2, 2.0, 0.2, 0.1, std::vector<double>(10, 0.0)),
                         planOf(kStraight, 0, 0.0, 0.0, 0.1, std::vector<double>(10, 0.1))};
  for (int n = 0; n <= 10; ++n) rec.robots[1].pose.push_back(poseAt(0.5 * n, 0.05 * n, 0.0));
  const Scenario sc = scenarioOf({kStraight});
  const auto r = makeRunReport(sc, rec).robots.at(0);
  ASSERT_EQ(r.samples.size(), 11u);
  EXPECT_EQ(r.samples[3].step, 0);
  EXPECT_EQ(r.samples[4].step, 2);
  EXPECT_NEAR(r.samples[5].desired.x, 0.2375, 1e-12);
  EXPECT_NEAR(r.samples[5].planned_speed, 0.05, 1e-12);
  EXPECT_NEAR(r.samples[5].along, -0.0125, 1e-9);  // the robot is ahead of B
  EXPECT_NEAR(r.position.rms, std::sqrt(0.13765625 / 11), 1e-9);
  EXPECT_NEAR(r.along.rms, std::sqrt(0.13765625 / 11), 1e-9);
  EXPECT_NEAR(r.position.max, 0.25, 1e-9);
  ASSERT_EQ(r.position_by_step.size(), 2u);
  EXPECT_EQ(r.position_by_step.at(0).samples, 4);
  EXPECT_NEAR(r.position_by_step.at(0).rms, 0.0, 1e-12);
  EXPECT_EQ(r.position_by_step.at(2).samples, 7);
  EXPECT_NEAR(r.position_by_step.at(2).rms, std::sqrt(0.13765625 / 7), 1e-9);

  // Only [2, 4]: errors 0, 0.0125, 0.05, 0.1, 0.15: sqrt(0.03515625 / 5) = 0.0838525.
  ReportSettings window;
  window.from = 2.0;
  window.to = 4.0;
  const auto w = makeRunReport(sc, rec, window).robots.at(0);
  EXPECT_EQ(w.samples.size(), 5u);
  EXPECT_NEAR(w.position.rms, std::sqrt(0.03515625 / 5), 1e-9);
}

TEST(RunReport, LaterRecordedPlanWithTheSameStampWins) {
  // A planner re-publishing step 1 (e.g. a distributed fallback, then the late solve):
  // the one recorded last is in force. First: stay at u = 0; second: 0.1 m/s from u = 0.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 1, 0.0, 0.0, 0.0, std::vector<double>(5, 0.0)),
                         planOf(kStraight, 1, 0.0, 0.0, 0.1, std::vector<double>(5, 0.1))};
  rec.robots[1].pose = {poseAt(1.0, 0.1, 0.0), poseAt(2.0, 0.2, 0.0)};
  const auto r = makeRunReport(scenarioOf({kStraight}), rec).robots.at(0);
  EXPECT_NEAR(r.position.rms, 0.0, 1e-12);
}

TEST(RunReport, RobotThatNeverMovesIsAsFarOffAsThePlanWent) {
  // The plan of the irregular-timestamps test (u(k) = 0, 0.05, 0.2, 0.4, 0.6, 0.75, 0.8,
  // then at rest past its 6-step horizon), the robot parked at the start, sampled at
  // t = 0..8: errors 0, 0.05, 0.2, 0.4, 0.6, 0.75, 0.8, 0.8, 0.8;
  // squares sum to 0.0025 + 0.04 + 0.16 + 0.36 + 0.5625 + 3 * 0.64 = 3.045,
  // RMS = sqrt(3.045 / 9) = 0.581664, max 0.8, all along-track; never arrives.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].plans = {planOf(kStraight, 0, 0.0, 0.0, 0.0, {0.1, 0.2, 0.2, 0.2, 0.1, 0.0})};
  for (int n = 0; n <= 8; ++n) rec.robots[1].pose.push_back(poseAt(n, 0.0, 0.0));
  const auto r = makeRunReport(scenarioOf({kStraight}), rec).robots.at(0);
  ASSERT_EQ(r.samples.size(), 9u);
  EXPECT_NEAR(r.position.rms, std::sqrt(3.045 / 9), 1e-9);
  EXPECT_NEAR(r.along.rms, std::sqrt(3.045 / 9), 1e-9);
  EXPECT_NEAR(r.cross.rms, 0.0, 1e-9);
  EXPECT_NEAR(r.position.max, 0.8, 1e-9);
  EXPECT_NEAR(r.samples[3].planned_speed, 0.2, 1e-12);
  EXPECT_NEAR(r.samples[3].actual_speed, 0.0, 1e-12);
  EXPECT_LT(r.arrival, 0.0);
}

TEST(RunReport, ArrivalIsTheFirstInstantAtTheGoalAndAtRest) {
  // Path of 1 m; speeds 0.2 x 5 then 0 from rest: u(k) = 0.1, 0.3, 0.5, 0.7, 0.9, and in
  // step 6 u = 0.9 + 0.2 f - 0.1 f^2, at the goal (u = 1) at t = 6. The robot does exactly
  // that, sampled every 0.01 s. Within 5 cm from t = 5.29 on, but moving: the speed over
  // the 0.5 s centred window at t = 6 + x is (1 - u(5.75 + x)) / 0.5 = 0.2 (0.25 - x)^2,
  // below 0.01 m/s for x >= 0.25 - sqrt(0.05) = 0.0264: the first sample is t = 6.03.
  const Robot robot = robotOn(1, {{0, 0}, {1, 0}});
  RunRecording rec;
  rec.epoch = kEpoch;
  TimedPlan plan = planOf(robot, 0, 0.0, 0.0, 0.0, {0.2, 0.2, 0.2, 0.2, 0.2, 0, 0, 0, 0, 0});
  for (int n = 0; n <= 900; ++n) {
    double u = 0.0, s = 0.0;
    plan.plan.stateAt(0.01 * n, &u, &s);
    rec.robots[1].pose.push_back(poseAt(0.01 * n, u, 0.0));
  }
  rec.robots[1].plans = {plan};
  const auto r = makeRunReport(scenarioOf({robot}), rec).robots.at(0);
  EXPECT_NEAR(r.arrival, 6.03, 1e-9);
  EXPECT_NEAR(r.samples.at(300).actual_speed, 0.2, 1e-9);  // t = 3: steady 0.2 m/s
  EXPECT_NEAR(r.position.rms, 0.0, 1e-12);
}

TEST(RunReport, LoopRobotAcrossTheLapBoundary) {
  // A circle of radius 1, plans in the second lap (unwrapped u = 2 L - 0.3 at t = 0,
  // 0.1 m/s), the robot exactly on the desired point: it crosses u = 2 L at t = 3. The
  // projection (wrapped) is carried to the plan's lap: along-track error 0, no arrival.
  std::vector<Vector2d> circle;
  for (int i = 0; i <= 8; ++i)
    circle.push_back(Vector2d(2, 2) + Vector2d(std::cos(i * M_PI / 4), std::sin(i * M_PI / 4)));
  circle.back() = circle.front();
  const Robot robot = robotOn(3, circle, true);
  const double length = robot.path.length();
  RunRecording rec;
  rec.epoch = kEpoch;
  TimedPlan plan = planOf(robot, 0, 0.0, 2 * length - 0.3, 0.1, std::vector<double>(10, 0.1));
  for (int n = 0; n <= 60; ++n) {
    const Vector2d p = robot.path.position(2 * length - 0.3 + 0.01 * n);
    rec.robots[3].pose.push_back(
        poseAt(0.1 * n, p.x(), p.y(), robot.path.heading(2 * length - 0.3 + 0.01 * n)));
  }
  rec.robots[3].plans = {plan};
  const auto r = makeRunReport(scenarioOf({robot}), rec).robots.at(0);
  ASSERT_EQ(r.samples.size(), 61u);
  EXPECT_LT(r.position.max, 1e-9);
  EXPECT_LT(r.along.max, 1e-5);
  EXPECT_LT(r.heading.max, 1e-6);
  EXPECT_NEAR(r.samples.back().actual_u, 2 * length + 0.3, 1e-5);
  EXPECT_LT(r.arrival, 0.0);
}

TEST(RunReport, ConstraintAuditFromActualPoses) {
  // Robot 1 parked at (0, 0); robot 2 along y = 0.4 at 0.2 m/s, x = -1 + 0.2 t, t in
  // [0, 10]. Distance sqrt((0.2 t - 1)^2 + 0.16): least 0.4 at t = 5. eta_d = 1, n_conn = 1:
  // out of range while |0.2 t - 1| > sqrt(0.84) = 0.916515, i.e. t < 0.417424 and
  // t > 9.582576: 0.834849 s, both robots; worst gap sqrt(1.16) - 1 = 0.077033 at t = 0, 10.
  // Step instants t = 0..10 (11): at 0 and 10 both robots are short: 4 shortfalls.
  // Fallbacks: robot 1's resting plan (at goal, not a fallback), robot 2's fresh, fallback,
  // fresh plans: 1 of 4. One plan recorded 0.25 s after its stamp.
  const Robot r1 = robotOn(1, {{0, 0}, {4, 0}});
  const Robot r2 = robotOn(2, {{-1, 0.4}, {3, 0.4}});
  RunRecording rec;
  rec.epoch = kEpoch;
  TimedPlan resting;
  resting.effective = kEpoch;
  resting.plan = mvpc::plan::restingPlan(r1.path, 1, 0, 1.0, 5, 0.0, 0.0, -0.1);
  rec.robots[1].plans = {resting};
  rec.robots[2].plans = {planOf(r2, 0, 0.0, 0.0, 0.2, std::vector<double>(10, 0.2)),
                         planOf(r2, 1, 1.0, 0.2, 0.2, std::vector<double>(10, 0.2)),
                         planOf(r2, 2, 2.0, 0.4, 0.2, std::vector<double>(10, 0.2))};
  // Received: step 0 half a second early, step 1 0.25 s after its stamp, step 2 unknown.
  rec.robots[2].plans[0].received = kEpoch - 0.5;
  rec.robots[2].plans[1].received = kEpoch + 1.25;
  rec.robots[2].plans[1].plan.fallback = true;
  rec.robots[2].plans[1].plan.solve_path = mvpc::plan::SolvePath::kFallback;
  for (int n = 0; n <= 200; ++n) {
    rec.robots[1].pose.push_back(poseAt(0.05 * n, 0.0, 0.0));
    rec.robots[2].pose.push_back(poseAt(0.05 * n, -1.0 + 0.01 * n, 0.4));
  }
  ReportSettings settings;
  settings.audit_period = 0.001;
  const RunReport report = makeRunReport(scenarioOf({r1, r2}), rec, settings);
  const auto& a = report.audit;
  ASSERT_TRUE(a.audited);
  EXPECT_NEAR(a.from, 0.0, 1e-9);
  EXPECT_NEAR(a.to, 10.0, 1e-9);
  EXPECT_NEAR(a.measured.min_pair_distance, 0.4, 1e-9);
  EXPECT_NEAR(a.measured.closest_time, 5.0, 1e-6);
  EXPECT_EQ(a.measured.step_instants, 11);
  EXPECT_EQ(a.measured.connectivity_violations, 4);
  EXPECT_NEAR(a.time_short, 0.834849, 2e-3);  // sampled every 1 ms
  EXPECT_NEAR(a.time_short_by_robot.at(1), 0.834849, 2e-3);
  EXPECT_NEAR(a.time_short_by_robot.at(2), 0.834849, 2e-3);
  EXPECT_NEAR(a.worst_link_gap, std::sqrt(1.16) - 1.0, 1e-9);
  EXPECT_EQ(a.plans, 4);
  EXPECT_EQ(a.fallbacks, 1);
  EXPECT_EQ(report.robots.at(1).fallbacks, 1);
  EXPECT_EQ(a.late_plans, 1);
  EXPECT_NEAR(a.max_lateness, 0.25, 1e-9);
  ASSERT_EQ(a.pair_distances.pairs.size(), 1u);
  EXPECT_EQ(a.pair_distances.t.size(), 10001u);
  EXPECT_NEAR(a.pair_distances.distance.at(5000).at(0), 0.4, 1e-9);
  EXPECT_NEAR(a.pair_distances.distance.at(0).at(0), std::sqrt(1.16), 1e-9);
}

TEST(RunReport, LocalisationErrorAgainstInterpolatedTruth) {
  // Truth every 0.01 s over [0, 10]: (0.1 t, 0), yaw pi - 0.1 + 0.02 t (through +-pi at
  // t = 5). Poses at irregular times, 1 mm ahead and 0.01 rad left of the truth; one at
  // t = 12, past the truth, is left out: 5 samples, RMS 1 mm and 0.01 rad.
  RunRecording rec;
  rec.epoch = kEpoch;
  const auto truthYaw = [](double t) { return angleDifference(M_PI - 0.1 + 0.02 * t, 0.0); };
  for (int n = 0; n <= 1000; ++n)
    rec.robots[1].ground_truth.push_back(poseAt(0.01 * n, 0.001 * n, 0.0, truthYaw(0.01 * n)));
  for (double t : {0.013, 2.377, 5.003, 7.5, 9.999, 12.0})
    rec.robots[1].pose.push_back(poseAt(t, 0.1 * t + 0.001, 0.0, truthYaw(t) + 0.01));
  const auto r = makeRunReport(scenarioOf({kStraight}), rec).robots.at(0);
  EXPECT_EQ(r.localisation_position.samples, 5);
  EXPECT_NEAR(r.localisation_position.rms, 0.001, 1e-9);
  EXPECT_NEAR(r.localisation_heading.rms, 0.01, 1e-9);
}

TEST(RunReport, MissingDataIsWarnedAbout) {
  // Robot 2 has no messages, robot 7 is not in the scenario, robot 1 has poses but no plan.
  RunRecording rec;
  rec.epoch = kEpoch;
  rec.robots[1].pose = {poseAt(0.0, 0.0, 0.0), poseAt(1.0, 0.0, 0.0)};
  rec.robots[7].pose = {poseAt(0.0, 0.0, 0.0)};
  const RunReport report =
      makeRunReport(scenarioOf({kStraight, robotOn(2, {{0, 1}, {4, 1}})}), rec);
  ASSERT_EQ(report.robots.size(), 2u);
  EXPECT_TRUE(report.robots[0].samples.empty());
  EXPECT_LT(report.robots[0].position.rms, 0.0);
  EXPECT_FALSE(report.audit.audited);
  EXPECT_EQ(report.warnings.size(), 4u);  // robot 7, robot 1 no plans, robot 2 no poses, no audit
}
