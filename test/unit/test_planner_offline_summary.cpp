// An offline run's counts (eval/offline_summary.h): fallbacks split by SolveStats::
// out_of_time, robots at their goal counted nowhere, deadlocks summed over the rounds; and
// out_of_time set by the solver itself: a zero time budget falls back for lack of time, a
// deterministic run (no clock) never does.
#include <gtest/gtest.h>

#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

planner::OfflineStep row(long step, int robot, plan::SolvePath path, bool fallback,
                         bool out_of_time = false, const std::string& failure = "") {
  planner::OfflineStep r;
  r.step = step;
  r.robot = robot;
  r.solve_path = path;
  r.fallback = fallback;
  r.stats.out_of_time = out_of_time;
  r.stats.failure = failure;
  r.stats.wall_ms = 1.0 + step;
  return r;
}

}  // namespace

// Step 0: robot 1 falls back for time, robot 2 is at its goal; step 1: robot 1 falls back
// infeasible, robot 2 (say) by branch-and-bound. 3 solves (not 4), 2 fallbacks: 1 + 1.
TEST(PlannerCounts, FallbacksByCauseAndDeadlocksOverTheRounds) {
  planner::OfflineRun run;
  run.steps = 2;
  using plan::SolvePath;
  run.rows = {row(0, 1, SolvePath::kFallback, true, true, "robot time budget used up"),
              row(0, 2, SolvePath::kAtGoal, false),
              row(1, 1, SolvePath::kFallback, true, false, "locally infeasible"),
              row(1, 2, SolvePath::kBranchAndBound, false)};
  planner::RoundReport r0, r1;
  r0.deadlocks_detected = 1;
  r0.deadlocks_resolved = 1;
  r0.wall_ms = 5.0;
  r1.deadlocks_detected = 2;
  r1.retried = true;
  r1.wall_ms = 7.0;
  run.rounds = {r0, r1};
  const eval::PlannerCounts c = eval::plannerCounts(run);
  EXPECT_EQ(c.steps, 2);
  EXPECT_EQ(c.robot_solves, 3);
  EXPECT_EQ(c.branch_and_bound, 1);
  ASSERT_EQ(c.fallbacks.size(), 2u);
  EXPECT_EQ(c.fallbacksOutOfTime(), 1);
  EXPECT_EQ(c.fallbacksInfeasible(), 1);
  EXPECT_EQ(c.fallbacks[1].step, 1);
  EXPECT_EQ(c.fallbacks[1].robot, 1);
  EXPECT_EQ(c.fallbacks[1].why, "locally infeasible");
  EXPECT_EQ(c.deadlocks_detected, 3);
  EXPECT_EQ(c.deadlocks_resolved, 1);
  EXPECT_EQ(c.reordered_rounds, 1);
  EXPECT_EQ(c.solve_ms, (std::vector<double>{1.0, 2.0, 2.0}));
  EXPECT_EQ(c.round_ms, (std::vector<double>{5.0, 7.0}));
}

// No time at all: every solve gives up at once and falls back to rest at the start, for
// lack of time (3 steps -> 3 fallbacks, all for time; it never moves, so it never arrives).
TEST(PlannerCounts, ZeroTimeBudgetFallsBackForLackOfTime) {
  const scenario::Scenario sc =
      scenario::loadScenario(MVPC_SOURCE_DIR "/test/data/solo_straight.yaml");
  planner::PlannerOptions options;
  options.robot_time_budget = 0.0;
  const eval::RunSummary s = eval::summarizeOfflineRun(sc, planner::runOffline(sc, options, 3));
  ASSERT_EQ(s.planner.fallbacks.size(), 3u);
  EXPECT_EQ(s.planner.fallbacksOutOfTime(), 3);
  EXPECT_EQ(s.planner.fallbacks.front().why, "robot time budget used up");
  EXPECT_EQ(s.outcome, eval::Outcome::kIncomplete);
  EXPECT_EQ(eval::totalViolations(s.audit), 0);
}

// late_braking.yaml: a robot's first problem is infeasible (README). Without a clock no
// fallback can be for lack of time.
TEST(PlannerCounts, DeterministicFallbacksAreForInfeasibility) {
  const scenario::Scenario sc =
      scenario::loadScenario(MVPC_SOURCE_DIR "/config/scenarios/late_braking.yaml");
  planner::PlannerOptions options;
  options.deterministic = true;
  const eval::RunSummary s = eval::summarizeOfflineRun(sc, planner::runOffline(sc, options, 200));
  ASSERT_GT(s.planner.fallbacks.size(), 0u);
  EXPECT_EQ(s.planner.fallbacksOutOfTime(), 0);
  EXPECT_EQ(s.planner.fallbacksInfeasible(), static_cast<int>(s.planner.fallbacks.size()));
  EXPECT_EQ(s.outcome, eval::Outcome::kComplete);
}
