// The whole scenario solved offline: RH rounds in which every robot executes the first
// step of its plan exactly, until every robot is at its goal or a step limit is reached.
#pragma once

#include <functional>
#include <vector>

#include "mvpc_testbed/planner/round_planner.h"

namespace mvpc::planner {

struct OfflineStep {  // one robot at one step instant
  long step = 0;
  double time = 0.0;  // s
  int robot = -1;
  double u = 0.0, s = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  bool fallback = false;  // the plan executed from this instant was a fallback
  SolvePath solve_path = SolvePath::kFallback;  // how that plan came about
  SolveStats stats;                             // of that plan's solve
};

struct OfflineRun {
  std::vector<OfflineStep> rows;  // step-major, robots in scenario order
  std::vector<RoundReport> rounds;
  // Executed (u, s) at every instant, per robot in scenario order.
  std::vector<int> robot_ids;
  std::vector<std::vector<double>> u, s;
  bool finished = false;  // every robot reached its goal
  long steps = 0;
  // Ended early: every robot not at its goal was stuck (RoundPlanner::deadlocked),
  // each with what holds it.
  bool unsolvable = false;
  std::vector<StuckRobot> deadlock;
};

// The round planner is options.round's (makeRoundPlanner). `on_round` (optional) sees each
// round as it completes: a progress line for long runs.
OfflineRun runOffline(
    const scenario::Scenario& scenario, const PlannerOptions& options, long max_steps,
    const std::function<void(const RoundReport&, const RoundPlanner&)>& on_round = nullptr);

}  // namespace mvpc::planner
