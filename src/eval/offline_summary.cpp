#include "mvpc_testbed/eval/offline_summary.h"

namespace mvpc::eval {

std::vector<ExecutedTrajectory> executedTrajectories(const planner::OfflineRun& run) {
  std::vector<ExecutedTrajectory> executed;
  for (std::size_t i = 0; i < run.robot_ids.size(); ++i)
    executed.push_back({run.robot_ids[i], run.u[i], run.s[i]});
  return executed;
}

PlannerCounts plannerCounts(const planner::OfflineRun& run) {
  PlannerCounts c;
  c.steps = run.steps;
  for (const planner::OfflineStep& row : run.rows) {
    if (row.solve_path == plan::SolvePath::kAtGoal) continue;
    ++c.robot_solves;
    c.solve_ms.push_back(row.stats.wall_ms);
    c.branch_and_bound += row.solve_path == plan::SolvePath::kBranchAndBound;
    if (row.fallback)
      c.fallbacks.push_back({row.step, row.robot, row.stats.out_of_time, row.stats.failure});
  }
  for (const planner::RoundReport& r : run.rounds) {
    c.round_ms.push_back(r.wall_ms);
    c.reordered_rounds += r.retried;
    c.reorder_helped += r.retry_helped;
    c.deadlocks_detected += r.deadlocks_detected;
    c.deadlocks_resolved += r.deadlocks_resolved;
  }
  for (const planner::StuckRobot& stuck : run.deadlock)
    c.deadlock.push_back({stuck.robot, stuck.since_step, stuck.waits});
  return c;
}

RunSummary summarizeOfflineRun(const scenario::Scenario& sc, const planner::OfflineRun& run,
                               const AuditSettings& settings) {
  RunSummary summary;
  summary.audit = audit(sc, executedTrajectories(run), settings);
  summary.planner = plannerCounts(run);
  summary.outcome = outcomeOf(summary.audit, summary.planner);
  return summary;
}

}  // namespace mvpc::eval
