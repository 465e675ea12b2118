// The solo lower bound (eval/lower_bound.h) is never above what the planner does: one
// robot alone, solved offline (runOffline, deterministic), arrives no sooner than the
// bound on straight and curved paths, from rest and from speed, at two step lengths. On a
// straight path from rest, where nothing but the bound's own constraints binds, it
// arrives within a step of it (the bound is not trivially low).
#include <gtest/gtest.h>

#include <string>

#include "mvpc_testbed/eval/lower_bound.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

struct SoloCase {
  const char* name;
  const char* waypoints;
  double start_speed;
  double dt;
  bool straight;
};

double soloCompletion(const scenario::Scenario& s) {
  planner::PlannerOptions options;
  options.deterministic = true;
  const planner::OfflineRun run = planner::runOffline(s, options, 400);
  EXPECT_TRUE(run.finished);
  return eval::summarizeOfflineRun(s, run).audit.completion_time;
}

}  // namespace

class SoloBound : public ::testing::TestWithParam<SoloCase> {};

TEST_P(SoloBound, NeverAboveASoloRunOfThePlanner) {
  const SoloCase c = GetParam();
  const std::string text =
      std::string(
          "name: solo\narena: {width: 6, height: 6}\n"
          "limits: {s_min: 0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 0.6}\n"
          "planner: {dt: ") +
      std::to_string(c.dt) +
      ", horizon: 10, d_safe: 0.3, eta_d: 2, n_conn: 0}\n"
      "robots:\n  - {id: 1, tag: {id: 0}, start_speed: " +
      std::to_string(c.start_speed) + ", waypoints: " + c.waypoints + "}\n";
  const scenario::Scenario s = scenario::parseScenario(text, c.name);
  const eval::AuditSettings audit;
  const auto bound = eval::completionLowerBound(s, audit.arrival_tolerance);
  ASSERT_TRUE(bound.has_value());
  const double completion = soloCompletion(s);
  ASSERT_GE(completion, 0.0);
  EXPECT_GE(completion, bound->time - 1e-9) << c.name;
  if (c.straight && c.start_speed == 0.0) {
    EXPECT_LE(completion, bound->time + c.dt) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Paths, SoloBound,
    ::testing::Values(SoloCase{"straight_1m", "[[1, 1], [2, 1]]", 0.0, 1.0, true},
                      SoloCase{"straight_3m", "[[1, 1], [4, 1]]", 0.0, 1.0, true},
                      SoloCase{"straight_3m_half_steps", "[[1, 1], [4, 1]]", 0.0, 0.5, true},
                      SoloCase{"straight_from_speed", "[[1, 1], [4, 1]]", 0.15, 1.0, true},
                      // Tight bends: the turn-rate cap (omega_max 0.6) slows the planner,
                      // the bound ignores it.
                      SoloCase{"s_curve", "[[1, 1], [2, 1.8], [3, 1], [4, 1.8], [5, 1]]", 0.0, 1.0,
                               false},
                      SoloCase{"s_curve_from_speed", "[[1, 1], [2, 1.8], [3, 1], [4, 1.8], [5, 1]]",
                               0.1, 0.5, false}),
    [](const ::testing::TestParamInfo<SoloCase>& info) { return std::string(info.param.name); });
