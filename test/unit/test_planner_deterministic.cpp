// Deterministic mode (PlannerOptions::deterministic): the wall-clock budgets give way to
// iteration and node limits, so a scenario planned twice gives the same run in every field
// but the solve times, and budgets far too small to solve anything no longer change it.
#include <gtest/gtest.h>

#include <string>

#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using namespace mvpc::planner;

namespace {

const std::string kSource = MVPC_SOURCE_DIR;

// Every field of two runs but the wall times (OfflineStep::stats.wall_ms, RoundReport::wall_ms).
void expectSameRun(const OfflineRun& a, const OfflineRun& b) {
  EXPECT_EQ(a.finished, b.finished);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.robot_ids, b.robot_ids);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.s, b.s);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const OfflineStep &x = a.rows[i], &y = b.rows[i];
    const std::string where =
        "step " + std::to_string(x.step) + " robot " + std::to_string(x.robot);
    EXPECT_EQ(x.step, y.step) << where;
    EXPECT_EQ(x.time, y.time) << where;
    EXPECT_EQ(x.robot, y.robot) << where;
    EXPECT_EQ(x.u, y.u) << where;
    EXPECT_EQ(x.s, y.s) << where;
    EXPECT_EQ(x.position, y.position) << where;
    EXPECT_EQ(x.fallback, y.fallback) << where;
    EXPECT_EQ(x.solve_path, y.solve_path) << where;
    EXPECT_EQ(x.stats.nlp_solves, y.stats.nlp_solves) << where;
    EXPECT_EQ(x.stats.bb_nodes, y.stats.bb_nodes) << where;
    EXPECT_EQ(x.stats.ipopt_iterations, y.stats.ipopt_iterations) << where;
    EXPECT_EQ(x.stats.failure, y.stats.failure) << where;
  }
  ASSERT_EQ(a.rounds.size(), b.rounds.size());
  for (std::size_t i = 0; i < a.rounds.size(); ++i) {
    EXPECT_EQ(a.rounds[i].step, b.rounds[i].step);
    EXPECT_EQ(a.rounds[i].order, b.rounds[i].order);
    EXPECT_EQ(a.rounds[i].fallbacks, b.rounds[i].fallbacks);
    EXPECT_EQ(a.rounds[i].retried, b.rounds[i].retried);
    EXPECT_EQ(a.rounds[i].retry_helped, b.rounds[i].retry_helped);
  }
}

PlannerOptions deterministic() {
  PlannerOptions o;
  o.deterministic = true;
  return o;
}

// Budgets of a millisecond: a robot's solve has none left for even one NLP.
PlannerOptions starved(PlannerOptions o) {
  o.max_cpu_time = 1e-3;
  o.robot_time_budget = 1e-3;
  o.round_time_budget = 0.1;
  return o;
}

}  // namespace

TEST(DeterministicMode, TwoRunsOfAShippedScenarioAgreeInEveryFieldButWallTime) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/five_robots.yaml");
  const OfflineRun first = runOffline(sc, deterministic(), 200);
  ASSERT_TRUE(first.finished);
  const OfflineRun second = runOffline(sc, deterministic(), 200);
  expectSameRun(first, second);
}

// With the wall clock, millisecond budgets leave every robot its fallback (nobody moves);
// in deterministic mode they change nothing.
TEST(DeterministicMode, WallClockBudgetsNoLongerBind) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  const OfflineRun timed = runOffline(sc, starved(PlannerOptions()), 3);
  for (const OfflineStep& row : timed.rows) {
    EXPECT_TRUE(row.fallback) << "step " << row.step << " robot " << row.robot;
    EXPECT_EQ(row.stats.failure, "robot time budget used up");
    EXPECT_EQ(row.u, 0.0);
  }
  const OfflineRun untimed = runOffline(sc, starved(deterministic()), 80);
  ASSERT_TRUE(untimed.finished);
  expectSameRun(untimed, runOffline(sc, deterministic(), 80));
}
