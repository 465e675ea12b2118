// The solo lower bound (eval/lower_bound.h): step counts worked out by hand, and the same
// counts from a dynamic programme over a speed grid that contains the optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "mvpc_testbed/eval/lower_bound.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

scenario::Limits limits(double s_max, double a_min, double a_max) {
  scenario::Limits l;
  l.s_max = s_max;
  l.a_min = a_min;
  l.a_max = a_max;
  return l;
}

}  // namespace

// U = 1 m, s_max 0.2 m/s, a = +-0.1 m/s^2, dt 1 s from rest: speeds 0, .1, .2, .2, .2, .2,
// .1, 0 cover .1 + .2 * 4 + .1 = 1.0 m in 7 steps; 6 steps reach only .8 m
// (0, .1, .2, .2, .2, .1, 0).
TEST(SoloLowerBound, HandWorkedFromRest) {
  EXPECT_EQ(eval::minimalSoloSteps(1.0, 0.0, limits(0.2, -0.1, 0.1), 1.0), 7);
  // 1.01 m needs one step more (7 steps cover at most 1.0 m).
  EXPECT_EQ(eval::minimalSoloSteps(1.01, 0.0, limits(0.2, -0.1, 0.1), 1.0), 8);
  // 0.1 m: 0, .1, 0 in 2 steps (1 step cannot leave rest and stop again).
  EXPECT_EQ(eval::minimalSoloSteps(0.1, 0.0, limits(0.2, -0.1, 0.1), 1.0), 2);
  EXPECT_EQ(eval::minimalSoloSteps(0.0, 0.0, limits(0.2, -0.1, 0.1), 1.0), 0);
}

// Already at 0.2 m/s: .2 * 4 + .1 (half of the first .2) + .1 (the .1 before the stop)
// = 1.0 m in 6 steps: .2, .2, .2, .2, .2, .1, 0.
TEST(SoloLowerBound, HandWorkedFromSpeed) {
  EXPECT_EQ(eval::minimalSoloSteps(1.0, 0.2, limits(0.2, -0.1, 0.1), 1.0), 6);
  // However short the path, braking from 0.2 to 0 takes 2 steps (u <= U is relaxed).
  EXPECT_EQ(eval::minimalSoloSteps(0.01, 0.2, limits(0.2, -0.1, 0.1), 1.0), 2);
}

// dt 0.5 s: a dt = 0.05 m/s; 4 steps up to 0.2, 4 down, covering 0.5 (.05 + .1 + .15 +
// .2 + .15 + .1 + .05) = 0.4 m in 8 steps; each step at 0.2 m/s adds 0.1 m: 6 more for
// 1 m, 14 steps (7 s), 13 reach 0.9 m.
TEST(SoloLowerBound, HandWorkedHalfSecondSteps) {
  EXPECT_EQ(eval::minimalSoloSteps(1.0, 0.0, limits(0.2, -0.1, 0.1), 0.5), 14);
}

// Braking twice as hard (a_min -0.2): 0, .1, .2, .2, .2, .2, .2, 0 covers 1.1 m in 7
// steps; 6 steps: .1 + .2 * 4 = 0.9 m.
TEST(SoloLowerBound, HandWorkedHarderBraking) {
  EXPECT_EQ(eval::minimalSoloSteps(1.0, 0.0, limits(0.2, -0.2, 0.1), 1.0), 7);
  EXPECT_EQ(eval::minimalSoloSteps(0.9, 0.0, limits(0.2, -0.2, 0.1), 1.0), 6);
}

// The arrival tolerance: 0.9 m at <= 0.1 m/s counts as at 1 m: .1, .2, .2, .2, .2, .1
// covers .9 + .05 in 6 steps, one fewer than without the tolerance.
TEST(SoloLowerBound, ToleranceCountsAsArrived) {
  EXPECT_EQ(eval::minimalSoloSteps(1.0, 0.0, limits(0.2, -0.1, 0.1), 1.0, 0.1), 6);
}

// Grid DP: speeds v g (g = a_max dt, s_max and -a_min dt whole multiples of g, so the
// optimum's speeds lie on the grid); most[v] = the farthest distance reachable after k
// steps at speed v g, through the trapezoidal step. The first k with most[0] >= U.
long gridSteps(double distance, int start, int top, int brake_steps, double g, double dt) {
  std::vector<double> most(top + 1, -1.0);
  most[start] = 0.0;
  for (long k = 0;; ++k) {
    if (most[0] >= distance - 1e-12) return k;
    std::vector<double> next(top + 1, -1.0);
    for (int v = 0; v <= top; ++v) {
      if (most[v] < 0.0) continue;
      for (int w = std::max(0, v - brake_steps); w <= std::min(top, v + 1); ++w) {
        next[w] = std::max(next[w], most[v] + 0.5 * (v + w) * g * dt);
      }
    }
    most = next;
  }
}

TEST(SoloLowerBound, MatchesDynamicProgrammeOnAGrid) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const double dt = std::uniform_real_distribution<double>(0.2, 1.5)(rng);
    const double a_max = std::uniform_real_distribution<double>(0.05, 0.3)(rng);
    const double g = a_max * dt;
    const int top = std::uniform_int_distribution<int>(1, 8)(rng);
    const int brake_steps = std::uniform_int_distribution<int>(1, 3)(rng);
    const int start = std::uniform_int_distribution<int>(0, top)(rng);
    const double distance = std::uniform_real_distribution<double>(0.0, 5.0)(rng);
    const long expected = gridSteps(distance, start, top, brake_steps, g, dt);
    EXPECT_EQ(eval::minimalSoloSteps(distance, start * g,
                                     limits(top * g, -brake_steps * a_max, a_max), dt),
              expected)
        << "trial " << trial << ": U " << distance << " dt " << dt << " a_max " << a_max << " top "
        << top << " brake " << brake_steps << " start " << start;
  }
}

// The scenario's bound is its slowest robot's; a loop robot never completes and is left
// out.
TEST(SoloLowerBound, ScenarioBoundIsTheSlowestRobots) {
  const scenario::Scenario s = scenario::parseScenario(R"(
name: bound
arena: {width: 6, height: 6}
limits: {s_min: 0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.5}
planner: {dt: 1, horizon: 10, d_safe: 0.3, eta_d: 5, n_conn: 0}
robots:
  - {id: 4, tag: {id: 0}, waypoints: [[1, 1], [2, 1]]}
  - {id: 9, tag: {id: 1}, waypoints: [[1, 2], [1.1, 2]]}
  - {id: 2, tag: {id: 2}, waypoints: [[3, 3], [5, 3], [5, 5], [3, 5], [3, 3]], loop: true}
)",
                                                       "inline");
  const auto bound = eval::completionLowerBound(s);
  ASSERT_TRUE(bound.has_value());
  EXPECT_EQ(bound->robot, 4);          // 1 m: 7 steps (HandWorkedFromRest)
  EXPECT_DOUBLE_EQ(bound->time, 7.0);  // robot 9's 0.1 m: 2 steps
}
