// An offline run (planner::runOffline) summarised for the reports (run_summary.h): its
// executed motion audited, the planner's counts gathered. Apart from run_summary.h because
// it reads the planner's types: only planning processes link it (library
// mvpc_offline_summary), so mvpc_eval and the tools on recordings stay free of Ipopt.
#pragma once

#include <vector>

#include "mvpc_testbed/eval/run_summary.h"
#include "mvpc_testbed/planner/offline_run.h"

namespace mvpc::eval {

// Each robot's executed (u, s) at the step instants, in the run's robot order.
std::vector<ExecutedTrajectory> executedTrajectories(const planner::OfflineRun& run);

// Fallbacks (with why, and whether for lack of time: SolveStats::out_of_time), solves and
// their times, re-ordered rounds and deadlocks, over the run. A robot at its goal is not
// solved for and counts nowhere.
PlannerCounts plannerCounts(const planner::OfflineRun& run);

// The audit, the counts and the outcome of the run.
RunSummary summarizeOfflineRun(const scenario::Scenario& scenario, const planner::OfflineRun& run,
                               const AuditSettings& settings = AuditSettings());

}  // namespace mvpc::eval
