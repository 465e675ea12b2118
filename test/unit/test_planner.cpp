// Receding-horizon speed planner: plan helpers worked out by hand, single-robot completion
// time against an independent discrete-time minimum (exhaustive DP), a crossing where
// d_safe must bind, Ipopt's derivative checker on a nontrivial NLP, and the constraint
// audit on hand-made trajectories with analytically known distances and counts.
// Every expected value is computed here from the formulation (DESIGN.md "The problem,
// exactly"), never copied from the planner's output.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <coin/IpUtils.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "derivative_check.h"
#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using plan::RobotPlan;

namespace {

const std::string kSource = MVPC_SOURCE_DIR;

path::SplinePath straight(double x0, double y0, double x1, double y1) {
  return path::SplinePath({Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)}, false);
}

// Round a value that must be an integer multiple of `q`; fails the test otherwise.
long units(double value, double q) {
  const double n = value / q;
  const long r = std::lround(n);
  EXPECT_NEAR(n, static_cast<double>(r), 1e-9) << value << " is not a multiple of " << q;
  return r;
}

// Independent discrete-time minimum: the smallest K such that some speed profile
// s_0 = start, s_1..s_{K-1} free, s_K = 0, with 0 <= s <= s_max and
// a_min dt <= s_k - s_{k-1} <= a_max dt, covers sum_k (s_{k-1} + s_k) dt / 2 >= need.
// Exhaustive dynamic programme over speeds on the grid q (every limit must be a multiple
// of q, which makes the grid contain the optimal profile). Returns -1 if K > max_k.
int minStepsByDp(double need, double start, double s_max, double a_max, double a_min, double dt,
                 double q, int max_k = 2000) {
  const long smax = units(s_max, q), up = units(a_max * dt, q), down = units(-a_min * dt, q);
  const long s0 = units(start, q);
  const std::int64_t none = std::numeric_limits<std::int64_t>::min() / 4;
  // best[v]: largest sum of (s_{k-1} + s_k) in grid units over profiles with s_k = v.
  std::vector<std::int64_t> best(smax + 1, none), next(smax + 1);
  best[s0] = 0;
  for (int k = 1; k <= max_k; ++k) {
    std::fill(next.begin(), next.end(), none);
    for (long v = 0; v <= smax; ++v) {
      if (best[v] == none) continue;
      for (long w = std::max(0L, v - down); w <= std::min(smax, v + up); ++w) {
        next[w] = std::max(next[w], best[v] + v + w);
      }
    }
    best.swap(next);
    if (best[0] != none && static_cast<double>(best[0]) * q * dt / 2.0 >= need - 1e-12) return k;
  }
  return -1;
}

// Cross-check: the pointwise largest profile s_k = min(s_max, start + a_max k dt,
// -a_min (K - k) dt) is feasible and bounds every feasible profile, so it is optimal.
double maxDistanceClosedForm(int K, double start, double s_max, double a_max, double a_min,
                             double dt) {
  auto s = [&](int k) {
    if (k == 0) return start;
    if (k == K) return 0.0;
    return std::max(0.0, std::min({s_max, start + a_max * k * dt, -a_min * (K - k) * dt}));
  };
  double d = 0.0;
  for (int k = 1; k <= K; ++k) d += 0.5 * (s(k - 1) + s(k)) * dt;
  return d;
}
int minStepsClosedForm(double need, double start, double s_max, double a_max, double a_min,
                       double dt) {
  for (int K = 1; K < 100000; ++K) {
    // start > 0 must be able to brake to 0 within K steps.
    if (start + a_min * K * dt > 1e-12) continue;
    if (maxDistanceClosedForm(K, start, s_max, a_max, a_min, dt) >= need - 1e-12) return K;
  }
  return -1;
}

// The executed motion respects the robot's own limits and integrates trapezoidally.
void expectWithinLimits(const scenario::Robot& r, double dt, const std::vector<double>& u,
                        const std::vector<double>& s) {
  ASSERT_EQ(u.size(), s.size());
  const double U = r.path.length();
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_GE(s[k], -1e-9) << "robot " << r.id << " instant " << k;
    EXPECT_LE(s[k], r.limits.s_max + 1e-9) << "robot " << r.id << " instant " << k;
    EXPECT_LE(u[k], U + 1e-9) << "robot " << r.id << " instant " << k;
  }
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    // An arrived robot is held at (U, 0), within the 1e-3 arrival tolerance of where its
    // last step took it.
    const bool snapped = u[k + 1] >= U - 1e-3;
    const double tol = snapped ? 1e-3 + 1e-6 : 1e-6;
    EXPECT_GE(s[k + 1] - s[k], r.limits.a_min * dt - tol) << "robot " << r.id << " step " << k;
    EXPECT_LE(s[k + 1] - s[k], r.limits.a_max * dt + tol) << "robot " << r.id << " step " << k;
    EXPECT_NEAR(u[k + 1] - u[k], 0.5 * (s[k] + s[k + 1]) * dt, tol)
        << "robot " << r.id << " step " << k;
  }
}

std::vector<eval::ExecutedTrajectory> executed(const planner::OfflineRun& run) {
  std::vector<eval::ExecutedTrajectory> out;
  for (std::size_t i = 0; i < run.robot_ids.size(); ++i) {
    out.push_back({run.robot_ids[i], run.u[i], run.s[i]});
  }
  return out;
}

}  // namespace

// ---- 1. RobotPlan helpers ---------------------------------------------------------

TEST(RobotPlan, IntegrateIsTrapezoidal) {
  const path::SplinePath line = straight(0.0, 0.0, 2.0, 0.0);
  RobotPlan plan;
  plan.dt = 1.0;
  plan.start_u = 0.0;
  plan.start_s = 0.0;
  plan.speeds = {0.1, 0.2, 0.2, 0.0};
  plan::integrate(line, &plan);
  // (0 + .1)/2 = .05; + (.1 + .2)/2 = .20; + (.2 + .2)/2 = .40; + (.2 + 0)/2 = .50
  const std::vector<double> expected = {0.05, 0.20, 0.40, 0.50};
  ASSERT_EQ(plan.arc_lengths.size(), 4u);
  ASSERT_EQ(plan.points.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(plan.arc_lengths[k], expected[k], 1e-12) << k;
    EXPECT_NEAR((plan.points[k] - Eigen::Vector2d(expected[k], 0.0)).norm(), 0.0, 1e-7) << k;
  }
}

TEST(RobotPlan, IntegrateUsesStartStateAndDt) {
  // Diagonal unit-direction (0.6, 0.8) path of length 1 from (1, 1).
  const path::SplinePath line = straight(1.0, 1.0, 1.6, 1.8);
  ASSERT_NEAR(line.length(), 1.0, 1e-9);
  RobotPlan plan;
  plan.dt = 0.5;
  plan.start_u = 0.3;
  plan.start_s = 0.2;
  plan.speeds = {0.1, 0.0, 0.3};
  plan::integrate(line, &plan);
  // .3 + .5 (.2 + .1)/2 = .375; + .5 (.1 + 0)/2 = .400; + .5 (0 + .3)/2 = .475
  const std::vector<double> expected = {0.375, 0.400, 0.475};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(plan.arc_lengths[k], expected[k], 1e-12) << k;
    const Eigen::Vector2d p = Eigen::Vector2d(1.0, 1.0) + expected[k] * Eigen::Vector2d(0.6, 0.8);
    EXPECT_NEAR((plan.points[k] - p).norm(), 0.0, 1e-7) << k;
  }
}

TEST(RobotPlan, StateAtMidStep) {
  const path::SplinePath line = straight(0.0, 0.0, 2.0, 0.0);
  RobotPlan plan;
  plan.dt = 1.0;
  plan.speeds = {0.1, 0.2, 0.2, 0.0};
  plan::integrate(line, &plan);
  // {tau, u, s}, each worked out by hand:
  //   tau = 1.5: u0 = .05, s0 = .1, s1 = .2 -> .05 + .1 * .5 + (.1 / 2) .25 = .1125, s = .15
  //   tau = 3.25: u0 = .4, s0 = .2, s1 = 0 -> .4 + .05 - (.2 / 2) .0625 = .44375, s = .15
  //   tau = 0.4 in the first step from the start state (0, 0): .1 / 2 * .16 = .008
  //   step instants give the integrated arc lengths; beyond H dt the plan rests at its end.
  const double cases[][3] = {{1.5, 0.1125, 0.15}, {3.25, 0.44375, 0.15}, {0.4, 0.008, 0.04},
                             {2.0, 0.20, 0.20},   {0.0, 0.0, 0.0},       {7.0, 0.50, 0.0}};
  for (const auto& c : cases) {
    double u = -1, s = -1;
    plan.stateAt(c[0], &u, &s);
    EXPECT_NEAR(u, c[1], 1e-12) << "tau = " << c[0];
    EXPECT_NEAR(s, c[2], 1e-12) << "tau = " << c[0];
  }

  // A plan with a start state and dt = 0.5: u0 + s0 tau + (s1 - s0) / (2 dt) tau^2.
  double u = -1, s = -1;
  RobotPlan p2;
  p2.dt = 0.5;
  p2.start_u = 0.3;
  p2.start_s = 0.2;
  p2.speeds = {0.1, 0.0, 0.3};
  plan::integrate(line, &p2);
  const double u_at[] = {0.3, 0.375, 0.400};
  const double s_at[] = {0.2, 0.1, 0.0, 0.3};
  for (double tau : {0.1, 0.25, 0.45, 0.6, 0.9, 1.1, 1.3}) {
    const int k = static_cast<int>(std::floor(tau / 0.5));
    const double f = tau - 0.5 * k;
    const double want_u = u_at[k] + s_at[k] * f + (s_at[k + 1] - s_at[k]) / (2 * 0.5) * f * f;
    const double want_s = s_at[k] + (s_at[k + 1] - s_at[k]) / 0.5 * f;
    p2.stateAt(tau, &u, &s);
    EXPECT_NEAR(u, want_u, 1e-12) << "tau " << tau;
    EXPECT_NEAR(s, want_s, 1e-12) << "tau " << tau;
  }
  // tau = .25 by hand: .3 + .05 - (.1 / 1) .0625 = .34375
  p2.stateAt(0.25, &u, &s);
  EXPECT_NEAR(u, 0.34375, 1e-12);
  EXPECT_NEAR(s, 0.15, 1e-12);
}

TEST(RobotPlan, Shifted) {
  const path::SplinePath line = straight(0.0, 0.0, 2.0, 0.0);
  RobotPlan plan;
  plan.robot_id = 3;
  plan.step = 4;
  plan.dt = 1.0;
  plan.speeds = {0.1, 0.2, 0.2, 0.0};
  plan.links = {{2}, {2, 5}, {5}, {7}};
  plan.fallback = false;
  plan::integrate(line, &plan);
  const RobotPlan next = plan::shifted(line, plan);
  EXPECT_EQ(next.robot_id, 3);
  EXPECT_EQ(next.step, 5);
  EXPECT_DOUBLE_EQ(next.dt, 1.0);
  EXPECT_NEAR(next.start_u, 0.05, 1e-12);  // the old first point
  EXPECT_NEAR(next.start_s, 0.1, 1e-12);
  EXPECT_EQ(next.speeds, (std::vector<double>{0.2, 0.2, 0.0, 0.0}));
  // .05 + (.1 + .2)/2 = .20; + .2 = .40; + .1 = .50; + 0 = .50
  const std::vector<double> expected = {0.20, 0.40, 0.50, 0.50};
  ASSERT_EQ(next.arc_lengths.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(next.arc_lengths[k], expected[k], 1e-12) << k;
    EXPECT_NEAR((next.points[k] - Eigen::Vector2d(expected[k], 0.0)).norm(), 0.0, 1e-7) << k;
  }
  EXPECT_EQ(next.links, (std::vector<std::vector<int>>{{2, 5}, {5}, {7}, {7}}));
  EXPECT_TRUE(next.fallback);
  // The original is untouched.
  EXPECT_EQ(plan.speeds, (std::vector<double>{0.1, 0.2, 0.2, 0.0}));
  EXPECT_EQ(plan.step, 4);
}

TEST(RobotPlan, RestingPlanBrakesAtAMin) {
  const path::SplinePath line = straight(0.0, 0.0, 2.0, 0.0);
  // From s = .25 at a_min = -.1: .15, .05, 0, 0, 0; u = .5 + .2, + .1, + .025.
  const RobotPlan p = plan::restingPlan(line, 4, 9, 1.0, 5, 0.5, 0.25, -0.1);
  EXPECT_EQ(p.robot_id, 4);
  EXPECT_EQ(p.step, 9);
  ASSERT_EQ(p.horizon(), 5);
  const std::vector<double> sp = {0.15, 0.05, 0.0, 0.0, 0.0};
  const std::vector<double> ul = {0.70, 0.80, 0.825, 0.825, 0.825};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(p.speeds[k], sp[k], 1e-12) << k;
    EXPECT_NEAR(p.arc_lengths[k], ul[k], 1e-12) << k;
  }
  EXPECT_EQ(p.links.size(), 5u);
  const RobotPlan rest = plan::restingPlan(line, 4, 0, 1.0, 3, 1.2, 0.0, -0.1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rest.speeds[k], 0.0);
    EXPECT_NEAR(rest.arc_lengths[k], 1.2, 1e-12);
  }
}

// ---- 2. Single robot: completion time against the discrete-time minimum -----------

TEST(DiscreteMinimum, DpAgreesWithHandValues) {
  // 3 m at .2 m/s, a = +-.1: 0, .1, .2 x (K-3), .1, 0 covers .2 (K - 2) -> K = 17.
  EXPECT_EQ(minStepsByDp(3.0, 0.0, 0.2, 0.1, -0.1, 1.0, 0.01), 17);
  EXPECT_EQ(minStepsByDp(2.99, 0.0, 0.2, 0.1, -0.1, 1.0, 0.01), 17);
  EXPECT_EQ(minStepsByDp(3.01, 0.0, 0.2, 0.1, -0.1, 1.0, 0.01), 18);
  // 1 m, s_max .3, a .05: triangle .05 .. .2 .2 .. .05 over K = 9 covers exactly 1.0.
  EXPECT_EQ(minStepsByDp(1.0, 0.0, 0.3, 0.05, -0.05, 1.0, 0.01), 9);
  EXPECT_EQ(minStepsByDp(1.0 + 1e-6, 0.0, 0.3, 0.05, -0.05, 1.0, 0.01), 10);
}

struct StraightCase {
  const char* name;
  double length, s_max, a_max, a_min, dt, start_speed;
  int horizon;
};

class SingleRobot : public ::testing::TestWithParam<StraightCase> {};

TEST_P(SingleRobot, CompletesWithinOneStepOfTheDiscreteMinimum) {
  const StraightCase& c = GetParam();
  std::ostringstream yaml;
  yaml << "name: " << c.name << "\n"
       << "arena: {width: 4.0, height: 4.0}\n"
       << "limits: {s_min: 0.0, s_max: " << c.s_max << ", a_min: " << c.a_min
       << ", a_max: " << c.a_max << ", omega_max: 1.0}\n"
       << "planner: {dt: " << c.dt << ", horizon: " << c.horizon
       << ", d_safe: 0.3, eta_d: 1.5, n_conn: 0, order: [1]}\n"
       << "robots:\n"
       << "  - id: 1\n"
       << "    tag: {id: 0}\n"
       << "    start_speed: " << c.start_speed << "\n"
       << "    waypoints: [[0.5, 0.5], [" << 0.5 + c.length << ", 0.5]]\n";
  const scenario::Scenario sc = scenario::parseScenario(yaml.str(), c.name);
  ASSERT_EQ(sc.robots.size(), 1u);
  ASSERT_NEAR(sc.robots[0].path.length(), c.length, 1e-9);

  const eval::AuditSettings audit_settings;
  const double need = c.length - audit_settings.arrival_tolerance;  // what "arrived" means
  const int k_min = minStepsByDp(need, c.start_speed, c.s_max, c.a_max, c.a_min, c.dt, 0.01);
  ASSERT_GT(k_min, 0);
  EXPECT_EQ(k_min, minStepsClosedForm(need, c.start_speed, c.s_max, c.a_max, c.a_min, c.dt));

  const planner::OfflineRun run =
      planner::runOffline(sc, planner::PlannerOptions(), 4 * k_min + 20);
  EXPECT_TRUE(run.finished);
  const eval::AuditResult a = eval::audit(sc, executed(run), audit_settings);
  ASSERT_EQ(a.arrival_time.count(1), 1u) << "never arrived in " << run.steps << " steps";
  const double t_min = k_min * c.dt;
  // Faster than the minimum would mean the limits were broken; more than one dt slower is
  // a planner that does not drive as fast as it may.
  EXPECT_GE(a.completion_time, t_min - 1e-9);
  EXPECT_LE(a.completion_time, t_min + c.dt + 1e-9)
      << "discrete-time minimum " << t_min << " s (" << k_min << " steps)";
  EXPECT_EQ(a.safety_violations, 0);
  EXPECT_EQ(a.connectivity_violations, 0);
  expectWithinLimits(sc.robots[0], c.dt, run.u[0], run.s[0]);
  for (const planner::OfflineStep& row : run.rows) {
    if (row.solve_path != plan::SolvePath::kAtGoal) {
      EXPECT_FALSE(row.fallback) << "step " << row.step << ": " << row.stats.failure;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Straight, SingleRobot,
    ::testing::Values(StraightCase{"three_m", 3.0, 0.2, 0.1, -0.1, 1.0, 0.0, 10},
                      StraightCase{"one_m_slow_accel", 1.0, 0.3, 0.05, -0.05, 1.0, 0.0, 10},
                      // Asymmetric limits, half-second steps, moving at the start.
                      StraightCase{"asym_half_dt", 2.37, 0.25, 0.08, -0.12, 0.5, 0.1, 12}),
    [](const ::testing::TestParamInfo<StraightCase>& info) {
      return std::string(info.param.name);
    });

// ---- 3. Two robots crossing: d_safe binds and holds between the steps --------------

class Crossing : public ::testing::TestWithParam<std::vector<int>> {};

TEST_P(Crossing, SafetyBindsAndHolds) {
  scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  sc.planner.order.policy = scenario::OrderPolicy::kGiven;
  sc.planner.order.ids = GetParam();
  ASSERT_EQ(sc.robots.size(), 2u);
  const double d_safe = sc.planner.d_safe, dt = sc.planner.dt;
  const scenario::Robot& r1 = sc.robot(1);
  const scenario::Robot& r2 = sc.robot(2);
  const scenario::Limits& lim = r1.limits;

  // Without coordination both drive the same minimum-time profile (same length, same
  // limits), so at every instant both are at the same u: r1 at (.5, .5) + u (1, 1)/sqrt2,
  // r2 at (2.5, .5) + u (-1, 1)/sqrt2, |p1 - p2| = |2 - sqrt2 u|, zero at u = sqrt2.
  const double U = r1.path.length();
  ASSERT_NEAR(U, r2.path.length(), 1e-9);
  const int k_solo = minStepsByDp(U - 1e-3, 0.0, lim.s_max, lim.a_max, lim.a_min, dt, 0.01);
  ASSERT_GT(k_solo, 0);
  double uncoordinated_min = std::numeric_limits<double>::infinity();
  {
    std::vector<double> s(k_solo + 1);
    for (int k = 0; k <= k_solo; ++k) {
      s[k] = k == 0 || k == k_solo
                 ? 0.0
                 : std::min({lim.s_max, lim.a_max * k * dt, -lim.a_min * (k_solo - k) * dt});
    }
    double u0 = 0.0;
    for (int k = 0; k < k_solo; ++k) {
      for (int j = 0; j <= 100; ++j) {
        const double tau = dt * j / 100.0;
        const double u = std::min(U, u0 + s[k] * tau + 0.5 * (s[k + 1] - s[k]) / dt * tau * tau);
        uncoordinated_min = std::min(uncoordinated_min, std::abs(2.0 - std::sqrt(2.0) * u));
        uncoordinated_min =
            std::min(uncoordinated_min, (r1.path.position(u) - r2.path.position(u)).norm());
      }
      u0 += 0.5 * (s[k] + s[k + 1]) * dt;
    }
  }
  ASSERT_LT(uncoordinated_min, 0.05) << "the scenario must force the robots to coordinate";
  ASSERT_LT(uncoordinated_min, d_safe);

  const planner::OfflineRun run = planner::runOffline(sc, planner::PlannerOptions(), 80);
  EXPECT_TRUE(run.finished);
  const eval::AuditSettings settings;
  ASSERT_GE(settings.subsamples, 10);
  const eval::AuditResult a = eval::audit(sc, executed(run), settings);
  EXPECT_EQ(a.safety_violations, 0);
  EXPECT_GE(a.min_pair_distance, d_safe - 1e-6);
  // Binds: the closest approach comes within a few cm of d_safe. (Enforced only at the
  // step instants, the planner's margin is sqrt(d_safe^2 + (s_max dt)^2) - d_safe = 3.9 cm.)
  EXPECT_LE(a.min_pair_distance, d_safe + 0.05);
  EXPECT_EQ(a.connectivity_violations, 0);
  ASSERT_EQ(a.arrival_time.count(1), 1u);
  ASSERT_EQ(a.arrival_time.count(2), 1u);
  // Neither can beat its solo minimum, and both cannot have it: if both arrived by
  // K = k_solo, then at every instant t each u_i(t) lies in [U - B(K - t), F(t)] (F: the
  // farthest from rest in t steps, B: the farthest in n steps ending at rest), and at
  // some instant every pair of arc lengths in that box is closer than d_safe.
  EXPECT_GE(a.arrival_time.at(1), k_solo * dt - 1e-9);
  EXPECT_GE(a.arrival_time.at(2), k_solo * dt - 1e-9);
  {
    const auto farthest = [&](int n, bool from_rest) {
      double d = 0.0;
      for (int k = 1; k <= n; ++k) {
        const auto v = [&](int i) {
          return from_rest ? std::min(lim.s_max, lim.a_max * i * dt)
                           : std::min(lim.s_max, -lim.a_min * (n - i) * dt);
        };
        d += 0.5 * (v(k - 1) + v(k)) * dt;
      }
      return d;
    };
    bool impossible = false;
    for (int t = 0; t <= k_solo && !impossible; ++t) {
      const double lo = std::max(0.0, U - farthest(k_solo - t, false));
      const double hi = std::min(U, farthest(t, true));
      if (lo > hi) {
        impossible = true;
        break;
      }
      double widest = 0.0;
      for (double u1 = lo; u1 <= hi + 1e-12; u1 += 0.005) {
        for (double u2 = lo; u2 <= hi + 1e-12; u2 += 0.005) {
          widest = std::max(widest, (r1.path.position(u1) - r2.path.position(u2)).norm());
        }
      }
      // The grid misses at most 0.005 m of each arc length.
      impossible = widest + 0.01 < d_safe;
    }
    ASSERT_TRUE(impossible);
    EXPECT_GE(a.completion_time, (k_solo + 1) * dt - 1e-9);
  }
  EXPECT_DOUBLE_EQ(a.completion_time, std::max(a.arrival_time.at(1), a.arrival_time.at(2)));
  expectWithinLimits(r1, dt, run.u[0], run.s[0]);
  expectWithinLimits(r2, dt, run.u[1], run.s[1]);

  // Independent re-check of the distance at 50 sub-samples per step from the raw motion.
  ASSERT_EQ(run.u[0].size(), run.u[1].size());
  double own_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < run.u[0].size(); ++k) {
    for (int j = 0; j <= 50; ++j) {
      const double tau = dt * j / 50.0;
      const auto at = [&](int i) {
        const double s0 = run.s[i][k], s1 = run.s[i][k + 1];
        return run.u[i][k] + s0 * tau + 0.5 * (s1 - s0) / dt * tau * tau;
      };
      own_min = std::min(own_min, (r1.path.position(at(0)) - r2.path.position(at(1))).norm());
    }
  }
  EXPECT_GE(own_min, d_safe - 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Orders, Crossing,
                         ::testing::Values(std::vector<int>{1, 2}, std::vector<int>{2, 1}),
                         [](const ::testing::TestParamInfo<std::vector<int>>& info) {
                           return "order_" + std::to_string(info.param[0]) + "_first";
                         });

// ---- 4. Ipopt's derivative checker on a nontrivial NLP ------------------------------

namespace {

const char* kDerivativeScenario = R"(
name: derivatives
arena: {width: 4.0, height: 4.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 0.1}
planner: {dt: 1.0, horizon: 8, d_safe: 0.3, eta_d: 2.0, n_conn: 1, order: [1, 2]}
robots:
  - id: 1
    tag: {id: 0}
    waypoints: [[0.5, 0.5], [1.2, 1.4], [2.2, 1.0], [3.0, 1.8]]
  - id: 2
    tag: {id: 1}
    waypoints: [[0.4, 1.9], [2.1, 0.5]]
)";

// Ipopt prints "Total number of inequality constraints...............:   N".
int ipoptCount(const std::string& text, const std::string& label) {
  const std::size_t pos = text.find(label);
  if (pos == std::string::npos) return -1;
  const std::size_t colon = text.find(':', pos);
  return std::stoi(text.substr(colon + 1));
}

}  // namespace

TEST(Derivatives, IpoptCheckerFindsNoErrors) {
  const scenario::Scenario sc = scenario::parseScenario(kDerivativeScenario, "derivatives");
  const scenario::Robot& me = sc.robot(1);
  const scenario::Robot& other = sc.robot(2);
  const int h = sc.planner.horizon;
  const double dt = sc.planner.dt;

  const planner::TurnRateCap cap(me.path, me.limits, dt);
  ASSERT_TRUE(cap.binds()) << "omega_max must cap the speed somewhere on the curve";

  // Start part-way along the curve, moving; warm start = a previous plan that keeps
  // accelerating and brakes to rest (so the derivatives are checked along the curve).
  plan::RobotState start{0.6, 0.1};
  RobotPlan previous;
  previous.robot_id = 1;
  previous.dt = dt;
  previous.start_u = start.u;
  previous.start_s = start.s;
  previous.speeds = {0.15, 0.18, 0.19, 0.2, 0.17, 0.12, 0.05, 0.0};
  previous.links.assign(h, {2});
  plan::integrate(me.path, &previous);
  // The cap really is below s_max (and below the warm start) where the robot will be.
  double lowest = std::numeric_limits<double>::infinity();
  for (double u : previous.arc_lengths) lowest = std::min(lowest, cap.value(u));
  ASSERT_LT(lowest, 0.15);

  // The neighbour crosses the robot's path close to where the robot will be.
  RobotPlan theirs;
  theirs.robot_id = 2;
  theirs.dt = dt;
  theirs.start_u = 0.3;
  theirs.start_s = 0.1;
  theirs.speeds = {0.15, 0.2, 0.2, 0.2, 0.2, 0.15, 0.05, 0.0};
  theirs.links.assign(h, {1});
  plan::integrate(other.path, &theirs);
  double closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < h; ++k) {
    closest = std::min(closest, (theirs.points[k] - previous.points[k]).norm());
  }
  ASSERT_LT(closest, 0.6) << "the neighbour must come close so safety rows are present";

  planner::PlanRequest rq;
  rq.robot = &me;
  rq.cap = &cap;
  rq.settings = &sc.planner;
  rq.step = 3;
  rq.start = start;
  rq.previous = &previous;
  planner::Neighbour nb;
  nb.robot = &other;
  nb.plan = &theirs;
  // The earlier robot relies on this one at steps 3 and 4.
  nb.counts_on_me = std::vector<char>{0, 0, 1, 1, 0, 0, 0, 0};
  ASSERT_EQ(static_cast<int>(nb.counts_on_me.size()), h);
  rq.others.push_back(nb);

  planner::RobotSolver solver{planner::PlannerOptions()};
  const std::string out = solver.checkDerivatives(rq);
  test::expectCleanDerivatives(out);

  // The branch-and-bound root of the same request: relaxed C_j(k) in (0, 1) at the steps
  // the must-links do not cover, with big-M link rows and cardinality rows.
  const std::string root = solver.checkDerivatives(rq, true);
  EXPECT_NE(root.find("No errors detected by derivative checker"), std::string::npos)
      << "branch-and-bound root:\n"
      << root;
  EXPECT_GT(ipoptCount(root, "Total number of variables"), h) << root;

  // The same request without the neighbour and with a turn cap that never binds has
  // fewer inequality rows: the safety / link rows and the cap rows were really there.
  scenario::Robot relaxed = me;
  relaxed.limits.omega_max = 100.0;
  const planner::TurnRateCap no_cap(relaxed.path, relaxed.limits, dt);
  ASSERT_FALSE(no_cap.binds());
  planner::PlanRequest bare = rq;
  bare.robot = &relaxed;
  bare.cap = &no_cap;
  bare.others.clear();
  scenario::PlannerSettings alone = sc.planner;
  alone.n_conn = 0;
  bare.settings = &alone;
  const std::string bare_out = solver.checkDerivatives(bare);
  EXPECT_NE(bare_out.find("No errors detected by derivative checker"), std::string::npos)
      << "(without neighbour and cap) "
      << bare_out.substr(0, std::min<std::size_t>(bare_out.size(), 2000));
  const int full_rows = ipoptCount(out, "Total number of inequality constraints");
  const int bare_rows = ipoptCount(bare_out, "Total number of inequality constraints");
  ASSERT_GE(full_rows, 0) << out;
  ASSERT_GE(bare_rows, 0) << bare_out;
  // 2 (H - 1) cap rows (s(k) <= v_turn(u(k-1)), k = 2..H; s(k) <= v_turn(u(k)),
  // k = 1..H-1) plus at least one distance row
  // per step that the neighbour can reach.
  EXPECT_GE(full_rows - bare_rows, 2 * (h - 1) + 1) << full_rows << " vs " << bare_rows;
}

// ---- 5. Audit on hand-made trajectories -------------------------------------------

namespace {

scenario::Robot robotOn(int id, const path::SplinePath& p) {
  scenario::Robot r;
  r.id = id;
  r.tag.id = id;
  r.path = p;
  return r;
}

// Constant speed v from u = 0 at every instant k = 0..n.
eval::ExecutedTrajectory constantSpeed(int id, double v, double dt, int n) {
  eval::ExecutedTrajectory t;
  t.robot_id = id;
  for (int k = 0; k <= n; ++k) {
    t.u.push_back(v * k * dt);
    t.s.push_back(v);
  }
  return t;
}

}  // namespace

// Parallel lines .5 m apart, speeds .2 and .1: |p1 - p2| = sqrt(.25 + (.1 t)^2).
TEST(Audit, ParallelLinesDistanceAndConnectivity) {
  scenario::Scenario sc;
  sc.name = "parallel";
  sc.planner.dt = 1.0;
  sc.planner.d_safe = 0.45;
  sc.planner.eta_d = 0.8;
  sc.planner.n_conn = 1;
  sc.robots.push_back(robotOn(1, straight(0.5, 1.0, 3.5, 1.0)));
  sc.robots.push_back(robotOn(2, straight(0.5, 1.5, 3.5, 1.5)));
  const std::vector<eval::ExecutedTrajectory> runs = {constantSpeed(1, 0.2, 1.0, 10),
                                                      constantSpeed(2, 0.1, 1.0, 10)};
  eval::AuditResult a = eval::audit(sc, runs);
  EXPECT_NEAR(a.min_pair_distance, 0.5, 1e-6);
  EXPECT_NEAR(a.closest_time, 0.0, 1e-12);
  EXPECT_EQ(std::min(a.closest_a, a.closest_b), 1);
  EXPECT_EQ(std::max(a.closest_a, a.closest_b), 2);
  EXPECT_EQ(a.safety_violations, 0);
  // Within .8 m iff .25 + .01 k^2 <= .64, i.e. k <= 6: instants 7..10 out of range for
  // both robots -> 4 x 2 = 8 robot-instants.
  EXPECT_EQ(a.connectivity_violations, 8);
  // Nobody reached the end of a 3 m path.
  EXPECT_TRUE(a.arrival_time.empty());
  EXPECT_DOUBLE_EQ(a.completion_time, -1.0);

  // d_safe .55: sqrt(.25 + .01 t^2) < .55 for t < 2.29 -> steps [0,1], [1,2], [2,3].
  sc.planner.d_safe = 0.55;
  a = eval::audit(sc, runs);
  EXPECT_EQ(a.safety_violations, 3);
  // With n_conn 0 nothing can be violated; with eta_d 1.0 (.25 + .01 k^2 <= 1 iff k <= 8)
  // instants 9 and 10 are out of range.
  sc.planner.eta_d = 1.0;
  a = eval::audit(sc, runs);
  EXPECT_EQ(a.connectivity_violations, 4);
  sc.planner.n_conn = 0;
  a = eval::audit(sc, runs);
  EXPECT_EQ(a.connectivity_violations, 0);
}

// Head-on on lines .3 m apart at .3 m/s each: x gap 3.3 - .6 t, zero at t = 5.5 s, half
// way between instants. At the instants the closest is sqrt(.09 + .09) = .424 > d_safe =
// .4; only the sub-samples find the true minimum .3 (at 5.5 s) and the violation.
TEST(Audit, SubSamplesFindTheClosestApproachBetweenInstants) {
  scenario::Scenario sc;
  sc.name = "head_on";
  sc.planner.dt = 1.0;
  sc.planner.d_safe = 0.4;
  sc.planner.eta_d = 5.0;
  sc.planner.n_conn = 1;
  sc.robots.push_back(robotOn(1, straight(0.5, 1.0, 4.0, 1.0)));
  sc.robots.push_back(robotOn(2, straight(3.8, 1.3, 0.3, 1.3)));
  const std::vector<eval::ExecutedTrajectory> runs = {constantSpeed(1, 0.3, 1.0, 10),
                                                      constantSpeed(2, 0.3, 1.0, 10)};
  eval::AuditSettings settings;
  settings.subsamples = 10;
  eval::AuditResult a = eval::audit(sc, runs, settings);
  EXPECT_NEAR(a.min_pair_distance, 0.3, 1e-6);
  EXPECT_NEAR(a.closest_time, 5.5, 1e-9);
  EXPECT_EQ(a.safety_violations, 1);  // only step [5, 6]
  EXPECT_EQ(a.connectivity_violations, 0);

  settings.subsamples = 1;
  a = eval::audit(sc, runs, settings);
  EXPECT_NEAR(a.min_pair_distance, std::sqrt(0.18), 1e-6);
  EXPECT_EQ(a.safety_violations, 0);

  // Four sub-samples (t = 5.25, 5.5, ...) still hit 5.5 exactly; three (5.33, 5.67) do
  // not: x gap .1 -> sqrt(.09 + .01) = .3162.
  settings.subsamples = 3;
  a = eval::audit(sc, runs, settings);
  EXPECT_NEAR(a.min_pair_distance, std::sqrt(0.1), 1e-6);
  EXPECT_EQ(a.safety_violations, 1);
}

// Accelerating and braking trajectories: sub-sample positions follow the linear speed
// within each step (not constant speed), and arrival is the first instant at the goal at
// rest.
TEST(Audit, LinearSpeedWithinStepsAndArrival) {
  scenario::Scenario sc;
  sc.name = "arrivals";
  sc.planner.dt = 0.5;
  sc.planner.d_safe = 0.3;
  sc.planner.eta_d = 3.0;
  sc.planner.n_conn = 1;
  // A: speeds 0 .1 .2 .2 .1 0 0 -> u = 0 .025 .1 .2 .275 .3 .3 (dt = .5), goal at .3.
  sc.robots.push_back(robotOn(1, straight(0.5, 0.5, 0.8, 0.5)));
  // B: speeds 0 .2 .2 .2 .2 .1 0 -> u = 0 .05 .15 .25 .35 .425 .45, goal at .45, head-on
  // towards A's goal on the same line from x = 1.6: x_B = 1.6 - u_B.
  sc.robots.push_back(robotOn(2, straight(1.6, 0.5, 1.15, 0.5)));
  eval::ExecutedTrajectory ta{
      1, {0, 0.025, 0.1, 0.2, 0.275, 0.3, 0.3}, {0, 0.1, 0.2, 0.2, 0.1, 0, 0}};
  eval::ExecutedTrajectory tb{
      2, {0, 0.05, 0.15, 0.25, 0.35, 0.425, 0.45}, {0, 0.2, 0.2, 0.2, 0.2, 0.1, 0}};
  eval::AuditResult a = eval::audit(sc, {ta, tb});
  ASSERT_EQ(a.arrival_time.count(1), 1u);
  ASSERT_EQ(a.arrival_time.count(2), 1u);
  EXPECT_NEAR(a.arrival_time.at(1), 2.5, 1e-12);  // instant 5
  EXPECT_NEAR(a.arrival_time.at(2), 3.0, 1e-12);  // instant 6
  EXPECT_NEAR(a.completion_time, 3.0, 1e-12);
  // Closest at the end: x_A = .8, x_B = 1.15 -> .35 (the gap only shrinks).
  EXPECT_NEAR(a.min_pair_distance, 0.35, 1e-6);
  EXPECT_EQ(a.safety_violations, 0);
  EXPECT_EQ(a.connectivity_violations, 0);

  // d_safe .5: gap x_B - x_A = 1.1 - u_B - u_A. Sub-sample position within a step from
  // u0 + s0 tau + (s1 - s0) / (2 dt) tau^2 for both; count steps with any gap < .5.
  sc.planner.d_safe = 0.5;
  a = eval::audit(sc, {ta, tb});
  int expected = 0;
  double expected_min = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) {
    bool bad = false;
    for (int j = 0; j <= 10; ++j) {
      const double tau = 0.5 * j / 10;
      const double ua = ta.u[k] + ta.s[k] * tau + (ta.s[k + 1] - ta.s[k]) / 1.0 * tau * tau;
      const double ub = tb.u[k] + tb.s[k] * tau + (tb.s[k + 1] - tb.s[k]) / 1.0 * tau * tau;
      const double gap = 1.1 - ua - ub;
      expected_min = std::min(expected_min, gap);
      bad |= gap < 0.5 - 1e-6;
    }
    expected += bad;
  }
  // By hand: gaps at the instants 1.1, 1.025, .85, .65, .475, .375, .35 -> steps [3,4],
  // [4,5], [5,6] dip below .5.
  EXPECT_EQ(expected, 3);
  EXPECT_EQ(a.safety_violations, expected);
  EXPECT_NEAR(a.min_pair_distance, expected_min, 1e-6);

  // B never arrives if its path is longer; then the run is not complete.
  sc.robots[1] = robotOn(2, straight(1.6, 0.5, 1.0, 0.5));
  a = eval::audit(sc, {ta, tb});
  EXPECT_EQ(a.arrival_time.count(1), 1u);
  EXPECT_EQ(a.arrival_time.count(2), 0u);
  EXPECT_DOUBLE_EQ(a.completion_time, -1.0);

  // Within-step interpolation of one robot checked directly: a = (s1 - s0) / dt.
  EXPECT_NEAR(eval::arcLengthWithinStep(0.1, 0.2, 0.2, 0.5, 0.25), 0.15, 1e-12);
  EXPECT_NEAR(eval::arcLengthWithinStep(0.2, 0.2, 0.1, 0.5, 0.25), 0.2 + 0.05 - 0.1 * 0.0625,
              1e-12);
}

// ---- connectivity ----------------------------------------------------------------------

namespace {

// Robots on parallel straight lanes y = 1, 2, 3, ... from x = 0.5 to x = 5.5 (5 m each).
std::string lanesScenario(const std::vector<double>& s_max, int n_conn) {
  std::ostringstream y;
  y << "name: lanes\narena: {width: 6.0, height: " << s_max.size() + 1.0 << "}\n"
    << "limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}\n"
    << "planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 1.5, n_conn: " << n_conn << "}\n"
    << "robots:\n";
  for (std::size_t i = 0; i < s_max.size(); ++i) {
    y << "  - id: " << i + 1 << "\n    tag: {id: " << i << "}\n    limits: {s_max: " << s_max[i]
      << "}\n    waypoints: [[0.5, " << i + 1 << ".0], [5.5, " << i + 1 << ".0]]\n";
  }
  return y.str();
}

struct Outcome {
  eval::AuditResult audit;
  int fallbacks = 0;
  std::vector<double> fast_speeds;  // executed speeds of robot `fast`
};

Outcome runLanes(const scenario::Scenario& sc, const planner::PlannerOptions& options, int fast) {
  const planner::OfflineRun run = planner::runOffline(sc, options, 200);
  Outcome out;
  out.audit = eval::audit(sc, executed(run));
  for (const planner::OfflineStep& row : run.rows) out.fallbacks += row.fallback ? 1 : 0;
  for (std::size_t i = 0; i < run.robot_ids.size(); ++i) {
    if (run.robot_ids[i] == fast) out.fast_speeds = run.s[i];
  }
  return out;
}

}  // namespace

// Robot 1 (0.3 m/s) shares the arena with robot 2 (0.1 m/s) one lane over, eta_d 1.5 m.
// Alone, robot 1 finishes its 5 m in about 19 s while robot 2 needs over 50 s, so they
// drift out of range (> 1.5 m apart once the gap along x exceeds sqrt(1.5^2 - 1) = 1.12 m).
// With n_conn = 1 the fast robot slows down: zero violations, a different speed profile,
// and the completion time (set by the slow robot) changes by at most a couple of steps.
TEST(Connectivity, FastRobotSlowsDownToKeepItsNeighbour) {
  const planner::PlannerOptions options;
  const scenario::Scenario free_run = scenario::parseScenario(lanesScenario({0.3, 0.1}, 0), "n0");
  const scenario::Scenario linked = scenario::parseScenario(lanesScenario({0.3, 0.1}, 1), "n1");
  const Outcome a = runLanes(free_run, options, 1);
  const Outcome b = runLanes(linked, options, 1);
  ASSERT_GE(a.audit.completion_time, 0.0);
  ASSERT_GE(b.audit.completion_time, 0.0);
  // Without the constraint the robots do drift apart: audited against eta_d anyway.
  scenario::Scenario audit_n1 = free_run;
  audit_n1.planner.n_conn = 1;
  const planner::OfflineRun unlinked = planner::runOffline(free_run, options, 200);
  EXPECT_GT(eval::audit(audit_n1, executed(unlinked)).connectivity_violations, 0);
  // With it: none, and the fast robot arrives much later than its solo time.
  EXPECT_EQ(b.audit.connectivity_violations, 0);
  EXPECT_EQ(b.audit.safety_violations, 0);
  EXPECT_LE(a.audit.arrival_time.at(1), 20.0);
  EXPECT_GE(b.audit.arrival_time.at(1), 40.0);
  double largest_difference = 0.0;
  for (std::size_t k = 0; k < std::min(a.fast_speeds.size(), b.fast_speeds.size()); ++k) {
    largest_difference =
        std::max(largest_difference, std::abs(a.fast_speeds[k] - b.fast_speeds[k]));
  }
  EXPECT_GT(largest_difference, 0.1);  // m/s: the profiles really differ
  EXPECT_LE(std::abs(b.audit.completion_time - a.audit.completion_time), 2.0);
}

// Robot 1 (slow, first in the order) can only ever count on robot 2 (robot 3 is 2 m
// away, beyond eta_d). Robots 2 and 3 are fast and could keep each other as their one
// neighbour and run ahead. Robot 2 is later in the order than robot 1, so only the rule
// that later robots keep the links earlier new plans count on holds it back: with the
// rule, no violation for anyone; without it robot 1 is stranded, falls back (4.18) and
// the audit counts violations — yet never a safety violation.
TEST(Connectivity, LaterRobotKeepsTheLinkAnEarlierPlanCountsOn) {
  const scenario::Scenario sc = scenario::parseScenario(lanesScenario({0.1, 0.3, 0.3}, 1), "lanes");
  planner::PlannerOptions options;
  const Outcome kept = runLanes(sc, options, 2);
  ASSERT_GE(kept.audit.completion_time, 0.0);
  EXPECT_EQ(kept.audit.connectivity_violations, 0);
  EXPECT_EQ(kept.audit.safety_violations, 0);
  options.keep_relied_links = false;
  const Outcome dropped = runLanes(sc, options, 2);
  EXPECT_GT(dropped.audit.connectivity_violations, 0);
  EXPECT_EQ(dropped.audit.safety_violations, 0);
}

// config/scenarios/late_braking.yaml: robot 2 starts at 0.3 m/s, 0.41 m from robot 1,
// on a lane passing it 0.32 m away; checked once per step, the planner's between-steps
// margin needs 0.388 m at the instants, and after one step robot 2 is at least 0.25 m
// further along (0.256 m from the closest point at the start) — within
// sqrt(0.388^2 - 0.325^2) = 0.21 m of the closest point, robot 1 having moved 5 mm at most
// — whatever it does. So its first
// problem is infeasible: it falls back (4.18), and the fallback still keeps d_safe.
TEST(Fallback, InfeasibleRobotKeepsItsFallbackAndStaysSafe) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/late_braking.yaml");
  const planner::OfflineRun run = planner::runOffline(sc, planner::PlannerOptions(), 200);
  bool robot2_fell_back_at_start = false;
  for (const planner::OfflineStep& row : run.rows) {
    if (row.robot == 2 && row.step == 0) robot2_fell_back_at_start = row.fallback;
  }
  EXPECT_TRUE(robot2_fell_back_at_start);
  const eval::AuditResult a = eval::audit(sc, executed(run));
  EXPECT_EQ(a.safety_violations, 0);
  EXPECT_GE(a.min_pair_distance, sc.planner.d_safe - 1e-6);
  EXPECT_GE(a.completion_time, 0.0);
}

// Branch-and-bound from the root (fast path off) on three lanes where the fast robot 1
// can count on robot 2 (1 m away) but not robot 3 (2 m), and robot 2 on either: the
// choices it returns are integral and honoured — no violation — and the run completes.
TEST(Connectivity, BranchAndBoundFromTheRootKeepsConnectivity) {
  const scenario::Scenario sc = scenario::parseScenario(lanesScenario({0.3, 0.1, 0.1}, 1), "lanes");
  planner::PlannerOptions options;
  options.fast_path = false;
  const planner::OfflineRun run = planner::runOffline(sc, options, 200);
  const eval::AuditResult a = eval::audit(sc, executed(run));
  ASSERT_GE(a.completion_time, 0.0);
  EXPECT_EQ(a.connectivity_violations, 0);
  EXPECT_EQ(a.safety_violations, 0);
  int bb_plans = 0, nodes = 0;
  for (const planner::OfflineStep& row : run.rows) {
    if (row.solve_path != plan::SolvePath::kBranchAndBound) continue;
    ++bb_plans;
    nodes += row.stats.bb_nodes;
  }
  EXPECT_GT(bb_plans, 10);
  EXPECT_GT(nodes, 10);  // real branch-and-bound, not only steps the must-links cover
}

// ---- A robot whose pose is stale is frozen: held where last seen, planned around ----------

// Robot 2 of two_robots_crossing is frozen at u = 1.0, at (2.5 - 1/sqrt2, 0.5 + 1/sqrt2) =
// (1.793, 1.207): 0.41 m from robot 1's diagonal path y = x, less than d_safe = 0.5, so
// robot 1 cannot pass it. Executing robot 1's plans exactly for 25 steps: robot 2's plans
// stay at rest at u = 1.0 and say so, and robot 1 never comes within d_safe of it.
TEST(Frozen, AStaleRobotIsHeldAndPlannedAround) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  planner::SequentialPlanner planner(sc, planner::PlannerOptions());
  planner.setFrozen(2, true);
  ASSERT_TRUE(planner.frozen(2));
  const Eigen::Vector2d frozen_at = sc.robot(2).path.position(1.0);
  const double dt = sc.planner.dt;
  std::map<int, plan::RobotState> state = {{1, {0.0, 0.0}}, {2, {1.0, 0.0}}};
  double closest = std::numeric_limits<double>::infinity(), progress = 0.0;
  for (long step = 0; step < 25; ++step) {
    planner.plan(step, state);
    const plan::RobotPlan& held = planner.plan(2);
    EXPECT_EQ(held.solve_path, plan::SolvePath::kFrozen);
    for (int k = 0; k < held.horizon(); ++k) {
      EXPECT_EQ(held.speeds[k], 0.0);
      EXPECT_DOUBLE_EQ(held.arc_lengths[k], 1.0);
    }
    const plan::RobotPlan& p1 = planner.plan(1);
    for (int j = 0; j <= 10; ++j) {  // robot 1's executed first step, sub-sampled
      double u = 0.0, s = 0.0;
      p1.stateAt(dt * j / 10.0, &u, &s);
      closest = std::min(closest, (sc.robot(1).path.position(u) - frozen_at).norm());
    }
    state[1] = {p1.arc_lengths.front(), p1.speeds.front()};
    progress = state[1].u;
  }
  EXPECT_GE(closest, sc.planner.d_safe - 1e-6);
  EXPECT_GT(progress, 0.3) << "robot 1 should still drive up to the obstacle";
  planner.setFrozen(2, false);
  EXPECT_FALSE(planner.frozen(2));
}

// Ipopt's CpuTime() is the planner's monotonic clock (src/planner/ipopt_clock.cpp), bound
// in place of libipopt's getrusage() one: the dynamic linker resolves the symbol to
// libmvpc_planner, and it advances while the process sleeps, as no CPU clock would.
TEST(IpoptClock, IpoptTimesWithTheMonotonicClock) {
  void* bound = dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv");
  ASSERT_NE(bound, nullptr);
  Dl_info info;
  ASSERT_NE(dladdr(bound, &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("libmvpc_planner"), std::string::npos)
      << "Ipopt::CpuTime bound from " << info.dli_fname;
  const double before = Ipopt::CpuTime();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_GE(Ipopt::CpuTime() - before, 0.05);
  EXPECT_EQ(Ipopt::SysTime(), 0.0);
}

// --- live tuning of the time budgets ---

TEST(TimeBudgets, CheckNamesTheBudgetAndTheBound) {
  planner::PlannerOptions o;  // 0.1 s per NLP, 0.25 s per robot, 0.9 dt per round
  EXPECT_FALSE(planner::checkTimeBudgets(o, 1.0));
  // dt 0.2 s: the robot's 0.25 s no longer fits in a step.
  auto problem = planner::checkTimeBudgets(o, 0.2);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(),
            "robot_time_budget = 0.25 s must be at most the scenario's dt = 0.2 s");
  o.max_cpu_time = 0.0;
  problem = planner::checkTimeBudgets(o, 1.0);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "max_cpu_time = 0 is outside [0.001, 60]");
  o = planner::PlannerOptions();
  o.round_time_budget = 1.5;  // plans would go out after they take effect
  problem = planner::checkTimeBudgets(o, 1.0);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "round_time_budget = 1.5 is outside [0.1, 1]");
}

TEST(TimeBudgets, SetTimeBudgetsChangesTheBudgetsOnly) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  planner::PlannerOptions constructed;
  constructed.tolerance = 1e-5;
  planner::SequentialPlanner planner(sc, constructed);
  planner::PlannerOptions tuned;  // tolerance 1e-6: not a budget, must not be taken
  tuned.max_cpu_time = 0.05;
  tuned.robot_time_budget = 0.2;
  tuned.round_time_budget = 0.5;
  planner.setTimeBudgets(tuned);
  EXPECT_EQ(planner.options().max_cpu_time, 0.05);
  EXPECT_EQ(planner.options().robot_time_budget, 0.2);
  EXPECT_EQ(planner.options().round_time_budget, 0.5);
  EXPECT_EQ(planner.options().tolerance, 1e-5);
}
