// The audit of each robot's own limits (eval/audit.h) on hand-made trajectories: speed,
// acceleration, turn rate on a circle, u <= U, each counted per (robot, step) exactly as
// worked out here, with the worst sample; and the run summary's JSON, text and table row
// (eval/run_summary.h) with no inf or nan.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "mvpc_testbed/eval/run_summary.h"

using namespace mvpc;

namespace {

path::SplinePath straight(double length) {
  return path::SplinePath({Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(0.5 + length, 1.0)}, false);
}

// A closed circle of radius r about (2, 2) through 72 waypoints: curvature 1 / r.
path::SplinePath circle(double r) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 72; ++i) {
    const double phi = 2.0 * M_PI * (i % 72) / 72.0;
    points.emplace_back(2.0 + r * std::cos(phi), 2.0 + r * std::sin(phi));
  }
  return path::SplinePath(points, true);
}

scenario::Scenario oneRobot(const path::SplinePath& p, double dt, const scenario::Limits& limits) {
  scenario::Scenario sc;
  sc.name = "one";
  sc.planner.dt = dt;
  sc.planner.d_safe = 0.3;
  sc.planner.eta_d = 2.0;
  sc.planner.n_conn = 0;
  scenario::Robot r;
  r.id = 7;
  r.tag.id = 7;
  r.path = p;
  r.loop = p.closed();
  r.limits = limits;
  sc.robots.push_back(r);
  return sc;
}

// Speeds at the instants from u = 0, arc length by the trapezoid (speed linear in a step).
eval::ExecutedTrajectory fromSpeeds(const std::vector<double>& s, double dt) {
  eval::ExecutedTrajectory t;
  t.robot_id = 7;
  t.s = s;
  t.u.push_back(0.0);
  for (std::size_t k = 1; k < s.size(); ++k)
    t.u.push_back(t.u.back() + 0.5 * (s[k - 1] + s[k]) * dt);
  return t;
}

scenario::Limits limits(double s_max, double a_min, double a_max, double omega_max) {
  scenario::Limits l;
  l.s_max = s_max;
  l.a_min = a_min;
  l.a_max = a_max;
  l.omega_max = omega_max;
  return l;
}

}  // namespace

// s_max .2 m/s, a within +-.1 m/s^2 (dt 1 s). Speeds 0 .1 .2 .25 .2 .1 0: only instant 3
// is too fast, and it ends step 2 and starts step 3 -> 2 robot-steps, worst 1.25 s_max at
// 3 s. A start at .3 m/s braking .1 a step: only step 0 holds a speed above .2 -> 1.
TEST(AuditLimits, SpeedAboveSmaxCountsTheStepsThatHoldIt) {
  const scenario::Scenario sc = oneRobot(straight(3.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  eval::AuditResult a = eval::audit(sc, {fromSpeeds({0, 0.1, 0.2, 0.25, 0.2, 0.1, 0}, 1.0)});
  EXPECT_EQ(a.speed_violations, 2);
  EXPECT_EQ(a.acceleration_violations, 0);  // steps of +-.1 and +-.05
  EXPECT_EQ(a.turn_rate_violations, 0);     // straight
  EXPECT_EQ(a.goal_overrun_violations, 0);
  EXPECT_EQ(a.peak_speed.robot, 7);
  EXPECT_NEAR(a.peak_speed.value, 0.25, 1e-12);
  EXPECT_NEAR(a.peak_speed.ratio(), 1.25, 1e-12);
  EXPECT_NEAR(a.peak_speed.time, 3.0, 1e-12);
  EXPECT_NEAR(a.min_speed, 0.0, 1e-12);

  a = eval::audit(sc, {fromSpeeds({0.3, 0.2, 0.1, 0.0}, 1.0)});
  EXPECT_EQ(a.speed_violations, 1);
  EXPECT_NEAR(a.peak_speed.ratio(), 1.5, 1e-12);
  EXPECT_NEAR(a.peak_speed.time, 0.0, 1e-12);

  // At s_max to within the tolerance (1e-6 m/s) is not a violation; a negative speed is.
  a = eval::audit(sc, {fromSpeeds({0.2 + 5e-7, 0.2 + 5e-7, 0.15}, 1.0)});
  EXPECT_EQ(a.speed_violations, 0);
  eval::ExecutedTrajectory backwards = fromSpeeds({0.0, 0.0, 0.0}, 1.0);
  backwards.s[2] = -0.05;  // step 1 only
  a = eval::audit(sc, {backwards});
  EXPECT_EQ(a.speed_violations, 1);
  EXPECT_NEAR(a.min_speed, -0.05, 1e-12);
}

// dt .5 s, a within [-.2, .2] m/s^2. Speeds 0 .1 .25 .2 0 0: a = .2, .3, -.1, -.4, 0 ->
// steps 1 (1.5 a_max) and 3 (2 x -a_min) break the limits; the worst is step 3's braking,
// .4 m/s^2 against .2, at its start 1.5 s.
TEST(AuditLimits, AccelerationOutsideItsBoundsPerStep) {
  const scenario::Scenario sc = oneRobot(straight(3.0), 0.5, limits(0.3, -0.2, 0.2, 1.0));
  const eval::AuditResult a = eval::audit(sc, {fromSpeeds({0, 0.1, 0.25, 0.2, 0, 0}, 0.5)});
  EXPECT_EQ(a.acceleration_violations, 2);
  EXPECT_EQ(a.speed_violations, 0);
  EXPECT_EQ(a.peak_acceleration.robot, 7);
  EXPECT_NEAR(a.peak_acceleration.value, 0.4, 1e-9);
  EXPECT_NEAR(a.peak_acceleration.limit, 0.2, 1e-12);
  EXPECT_NEAR(a.peak_acceleration.ratio(), 2.0, 1e-9);
  EXPECT_NEAR(a.peak_acceleration.time, 1.5, 1e-12);
}

// A loop round a circle of radius .5 m (kappa 2 /m), omega_max 1 rad/s: the turn rate is
// 2 s, above the limit iff s > .5 m/s. Speeds .4 .4 .6 .6 .4 .4 (dt 1 s): step 0 stays at
// .8 rad/s; steps 1 (.4 -> .6), 2 (.6) and 3 (.6 -> .4) each reach 1.2 rad/s -> 3, worst
// 1.2 omega_max. A loop has no goal: no u <= U, no
// arrival, no completion time.
TEST(AuditLimits, TurnRateOnACircleInExactlyTheFastSteps) {
  const scenario::Scenario sc = oneRobot(circle(0.5), 1.0, limits(1.0, -0.5, 0.5, 1.0));
  ASSERT_NEAR(sc.robots[0].path.curvature(1.0), 2.0, 2e-3);
  const eval::AuditResult a = eval::audit(sc, {fromSpeeds({0.4, 0.4, 0.6, 0.6, 0.4, 0.4}, 1.0)});
  EXPECT_EQ(a.turn_rate_violations, 3);
  EXPECT_EQ(a.speed_violations, 0);
  EXPECT_EQ(a.acceleration_violations, 0);
  EXPECT_EQ(a.peak_turn_rate.robot, 7);
  EXPECT_NEAR(a.peak_turn_rate.ratio(), 1.2, 3e-3);
  // While at .6 m/s, 2 to 4 s (where exactly: the spline's curvature ripples by < 1e-3).
  EXPECT_GE(a.peak_turn_rate.time, 2.0);
  EXPECT_LE(a.peak_turn_rate.time, 4.0);
  EXPECT_EQ(a.goal_overrun_violations, 0);
  EXPECT_EQ(a.peak_progress.robot, -1);
  EXPECT_TRUE(a.arrival_time.empty());
  EXPECT_TRUE(a.all_arrived);  // nobody with a goal failed to reach it
  EXPECT_DOUBLE_EQ(a.completion_time, -1.0);

  // The same speeds on a circle of radius .6 m: .6 / .6 = 1 rad/s is at the limit, not
  // beyond it.
  const scenario::Scenario wider = oneRobot(circle(0.6), 1.0, limits(1.0, -0.5, 0.5, 1.2));
  EXPECT_EQ(
      eval::audit(wider, {fromSpeeds({0.4, 0.4, 0.6, 0.6, 0.4, 0.4}, 1.0)}).turn_rate_violations,
      0);
}

// An ellipse (semi-axes 1 and .5 m) from its top: the curvature peaks at 4 /m at the end of
// the major axis and falls off on either side. At .2 m/s the robot passes that vertex in
// the middle of step 3 (instants .1 m before and after it); omega_max between the turn
// rate at those instants and at the vertex is broken in step 3 only, and only the
// sub-samples see it.
TEST(AuditLimits, TurnRateBetweenTheInstantsNeedsTheSubSamples) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 72; ++i) {
    const double phi = M_PI / 2 + 2.0 * M_PI * (i % 72) / 72.0;
    points.emplace_back(2.0 + std::cos(phi), 2.0 + 0.5 * std::sin(phi));
  }
  const path::SplinePath ellipse(points, true);
  // The vertex: the largest |curvature| over the first half of the loop, on a 1 mm grid.
  double u_vertex = 0.0;
  for (double u = 0.0; u < ellipse.length() / 2; u += 1e-3)
    if (std::abs(ellipse.curvature(u)) > std::abs(ellipse.curvature(u_vertex))) u_vertex = u;
  const double kappa_vertex = std::abs(ellipse.curvature(u_vertex));
  const double kappa_near = std::max(std::abs(ellipse.curvature(u_vertex - 0.1)),
                                     std::abs(ellipse.curvature(u_vertex + 0.1)));
  ASSERT_NEAR(kappa_vertex, 4.0, 0.05);
  ASSERT_LT(kappa_near, 0.9 * kappa_vertex);
  const double omega_max = 0.2 * (kappa_vertex + kappa_near) / 2;
  const scenario::Scenario sc = oneRobot(ellipse, 1.0, limits(0.3, -0.1, 0.1, omega_max));
  eval::ExecutedTrajectory t = fromSpeeds(std::vector<double>(7, 0.2), 1.0);
  for (double& u : t.u) u += u_vertex - 0.7;  // instant 3 at u_vertex - .1
  eval::AuditSettings settings;
  eval::AuditResult a = eval::audit(sc, {t}, settings);
  EXPECT_EQ(a.turn_rate_violations, 1);
  EXPECT_NEAR(a.peak_turn_rate.value, 0.2 * kappa_vertex, 1e-3);
  EXPECT_NEAR(a.peak_turn_rate.time, 3.5, 0.1 + 1e-9);  // the sub-sample nearest the vertex
  settings.subsamples = 1;
  a = eval::audit(sc, {t}, settings);
  EXPECT_EQ(a.turn_rate_violations, 0);
}

// A 1 m path at .2 m/s throughout (dt 1 s): u = .2 k, at the goal at instant 5 but never
// at rest there; steps 5 and 6 run past it (u up to 1.2, 1.4) -> 2, worst u = 1.4 U at 7
// s. It never arrives: the run is not complete.
TEST(AuditLimits, RunningPastTheGoal) {
  const scenario::Scenario sc = oneRobot(straight(1.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  const eval::AuditResult a = eval::audit(sc, {fromSpeeds(std::vector<double>(8, 0.2), 1.0)});
  EXPECT_EQ(a.goal_overrun_violations, 2);
  EXPECT_EQ(a.speed_violations, 0);
  EXPECT_EQ(a.peak_progress.robot, 7);
  EXPECT_NEAR(a.peak_progress.ratio(), 1.4, 1e-6);
  EXPECT_NEAR(a.peak_progress.time, 7.0, 1e-12);
  EXPECT_TRUE(a.arrival_time.empty());
  EXPECT_FALSE(a.all_arrived);
  EXPECT_DOUBLE_EQ(a.completion_time, -1.0);
}

// Two robots, each counted on its own: robot 7 too fast in steps 1 and 2 (instant 2 at
// .3 m/s), robot 8 within its own higher s_max .35 on the same speeds.
TEST(AuditLimits, EachRobotAgainstItsOwnLimits) {
  scenario::Scenario sc = oneRobot(straight(3.0), 1.0, limits(0.2, -0.2, 0.2, 1.0));
  scenario::Robot other = sc.robots[0];
  other.id = 8;
  other.tag.id = 8;
  other.limits.s_max = 0.35;
  other.path = path::SplinePath({Eigen::Vector2d(0.5, 2.0), Eigen::Vector2d(3.5, 2.0)}, false);
  sc.robots.push_back(other);
  eval::ExecutedTrajectory a7 = fromSpeeds({0.1, 0.2, 0.3, 0.2, 0.1}, 1.0), a8 = a7;
  a8.robot_id = 8;
  const eval::AuditResult a = eval::audit(sc, {a7, a8});
  EXPECT_EQ(a.speed_violations, 2);
  EXPECT_EQ(a.peak_speed.robot, 7);
  EXPECT_NEAR(a.peak_speed.ratio(), 1.5, 1e-12);
  EXPECT_NEAR(a.min_pair_distance, 1.0, 1e-9);  // parallel lines 1 m apart, same motion
}

// ---- run summary ---------------------------------------------------------------------

namespace {

eval::RunSummary soloSummary() {
  const scenario::Scenario sc = oneRobot(straight(1.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  eval::RunSummary summary;
  // Up to s_max .2 m/s and back to rest at the 1 m goal: u = 0 .05 .2 .4 .6 .8 .95 1.0.
  summary.audit = eval::audit(sc, {fromSpeeds({0, 0.1, 0.2, 0.2, 0.2, 0.2, 0.1, 0}, 1.0)});
  summary.planner.steps = 7;
  summary.planner.robot_solves = 7;
  summary.planner.solve_ms = {1, 2, 3, 4, 5, 6, 7};
  summary.planner.round_ms = {2, 3, 4, 5, 6, 7, 8};
  summary.planner.fallbacks = {{2, 7, true, "robot time budget used up"},
                               {3, 7, false, "locally infeasible"},
                               {4, 7, false, "locally infeasible"}};
  summary.planner.deadlocks_detected = 2;
  summary.planner.deadlocks_resolved = 1;
  summary.outcome = eval::outcomeOf(summary.audit, summary.planner);
  return summary;
}

}  // namespace

// One robot at its goal at rest at instant 7 (7 s), at s_max first at 2 s. No pair: the minimum
// distance is null with its reason, and the text holds no inf/nan.
TEST(RunSummary, OneRobotJsonParsesWithoutInfAndCarriesEveryCount) {
  const scenario::Scenario sc = oneRobot(straight(1.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  const eval::RunSummary summary = soloSummary();
  ASSERT_EQ(summary.outcome, eval::Outcome::kComplete);
  const std::string text = eval::runSummaryJson(sc, summary).dump();
  for (const char* bad : {"inf", "nan", "Infinity", "NaN"}) {
    EXPECT_EQ(text.find(std::string(":") + bad), std::string::npos) << text;
  }
  const eval::Json j = eval::Json::parse(text);  // valid JSON
  EXPECT_EQ(j.at("outcome"), "complete");
  EXPECT_EQ(j.at("completion_time"), 7.0);
  EXPECT_EQ(j.at("not_arrived"), eval::Json::array());
  EXPECT_TRUE(j.at("min_pair_distance").is_null());
  EXPECT_EQ(j.at("min_pair_distance_reason"), "fewer than two robots");
  EXPECT_FALSE(j.contains("closest_pair"));
  for (const char* key : {"safety_violations", "connectivity_violations", "speed_violations",
                          "acceleration_violations", "turn_rate_violations",
                          "goal_overrun_violations", "violations"}) {
    EXPECT_EQ(j.at(key), 0) << key;
  }
  EXPECT_EQ(j.at("worst").at("speed").at("ratio"), 1.0);
  EXPECT_EQ(j.at("worst").at("speed").at("robot"), 7);
  EXPECT_EQ(j.at("worst").at("speed").at("time"), 2.0);  // first at .2 m/s
  EXPECT_EQ(j.at("fallbacks"), 3);
  EXPECT_EQ(j.at("fallbacks_out_of_time"), 1);
  EXPECT_EQ(j.at("fallbacks_infeasible"), 2);
  EXPECT_EQ(j.at("fallback_list").at(1),
            eval::Json::parse(
                R"({"step": 3, "robot": 7, "for": "infeasibility", "why": "locally infeasible"})"));
  EXPECT_EQ(j.at("deadlocks_detected"), 2);
  EXPECT_EQ(j.at("deadlocks_resolved"), 1);
  EXPECT_EQ(j.at("solve_ms").at("median"), 4.0);
  EXPECT_EQ(j.at("round_ms").at("max"), 8.0);
}

TEST(RunSummary, IncompleteRunNamesWhoDidNotArriveAndWhy) {
  scenario::Scenario sc = oneRobot(straight(1.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  eval::RunSummary summary;
  summary.audit = eval::audit(sc, {fromSpeeds({0, 0.1, 0.2}, 1.0)});  // .35 m of 1 m
  summary.planner.steps = 2;
  summary.outcome = eval::outcomeOf(summary.audit, summary.planner);
  EXPECT_EQ(summary.outcome, eval::Outcome::kIncomplete);
  const eval::Json j = eval::runSummaryJson(sc, summary);
  EXPECT_EQ(j.at("outcome"), "incomplete");
  EXPECT_TRUE(j.at("completion_time").is_null());
  EXPECT_EQ(j.at("completion_time_reason"),
            "not every robot reached its goal within the step limit (2 steps)");
  EXPECT_EQ(j.at("not_arrived"), eval::Json::parse("[7]"));
  std::ostringstream out;
  eval::printSummary(out, sc, summary);
  EXPECT_NE(out.str().find("outcome incomplete: the steps ran out; not at the goal: 7 (2 steps)"),
            std::string::npos)
      << out.str();
}

TEST(RunSummary, PrintedSummaryAndTableRowCarryTheCounts) {
  const scenario::Scenario sc = oneRobot(straight(1.0), 1.0, limits(0.2, -0.1, 0.1, 1.0));
  eval::RunSummary summary = soloSummary();
  summary.audit.speed_violations = 4;
  summary.audit.turn_rate_violations = 5;
  std::ostringstream out;
  eval::printSummary(out, sc, summary);
  const std::string text = out.str();
  for (const char* line :
       {"outcome complete: completion time 7.0 s (7 steps)\n", "arrival: 7:7s\n",
        "min pair distance - (fewer than two robots)\n",
        "limit violations (robot-steps): speed 4, acceleration 0, turn rate 5, u > U 0\n",
        "fallbacks 3 (for lack of time 1, infeasible 2)",
        "  fallback: step 2 robot 7 (time): robot time budget used up\n",
        "deadlocks detected 2, resolved 1\n"}) {
    EXPECT_NE(text.find(line), std::string::npos) << "missing: " << line << "\nin:\n" << text;
  }
  // Columns: outcome complete safety conn speed accel turn u>U fb_time fb_inf dl dl_ok
  // solve_med solve_p99 round_p99 (p99 of 1..7: 6 + .94 = 6.94; of 2..8: 7.94).
  std::istringstream row(eval::summaryRow(summary));
  std::vector<std::string> cells;
  for (std::string cell; row >> cell;) cells.push_back(cell);
  const std::vector<std::string> expected = {
      "complete", "7.0", "0", "0", "4", "0", "5", "0", "1", "2", "2", "1", "4.00", "6.94", "7.94"};
  EXPECT_EQ(cells, expected);
  std::istringstream header(eval::summaryRowHeader(0));
  std::size_t columns = 0;
  for (std::string cell; header >> cell;) ++columns;
  EXPECT_EQ(columns, expected.size());
}
