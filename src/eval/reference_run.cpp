#include "mvpc_testbed/eval/reference_run.h"

#include <chrono>
#include <cmath>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/lower_bound.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/planner/offline_run.h"

namespace mvpc::eval {

StoredReference computeReference(const scenario::Scenario& scenario, const std::string& name,
                                 const ReferenceRunSettings& settings) {
  StoredReference ref;
  ref.name = name;
  ref.robots = static_cast<int>(scenario.robots.size());
  ref.n_conn = scenario.planner.n_conn;
  const double dt = scenario.planner.dt;
  const AuditSettings audit;
  const auto solo = completionLowerBound(scenario, audit.arrival_tolerance);
  ref.solo = solo ? solo->time : 0.0;
  const long max_steps = static_cast<long>(std::ceil(4.0 * ref.solo / dt)) + 50;

  const auto t0 = std::chrono::steady_clock::now();
  planner::PlannerOptions options;
  options.round = planner::RoundKind::kSequential;
  options.deterministic = true;
  for (int run = 0; run <= settings.random_orders; ++run) {
    scenario::Scenario sc = scenario;
    std::string order = "the scenario's order";
    if (run > 0) {
      sc.planner.order.policy = scenario::OrderPolicy::kRandom;  // right of way unchanged
      sc.planner.order.seed = static_cast<unsigned>(run);
      order = "random order, seed " + std::to_string(run);
    }
    const RunSummary summary =
        summarizeOfflineRun(sc, planner::runOffline(sc, options, max_steps), audit);
    if (summary.outcome != Outcome::kComplete || totalViolations(summary.audit) > 0) continue;
    if (!ref.upper || summary.audit.completion_time < *ref.upper) {
      ref.upper = summary.audit.completion_time;
      ref.upper_source = "sequential planner (deterministic, " + order +
                         "), audited: 0 violations; best of " +
                         std::to_string(settings.random_orders + 1) + " orders";
    }
  }
  ref.upper_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ref.upper) {
    ref.upper_source = "none: no run of " + std::to_string(settings.random_orders + 1) +
                       " orders completed with 0 violations";
  }

  ref.horizon_steps = ref.upper ? std::lround(*ref.upper / dt) : max_steps;
  const ReferenceLowerBound lower =
      referenceLowerBound(scenario, ref.horizon_steps, settings.lower);
  ref.lower = lower.time;
  // The relaxation's incumbent, lifted to a motion: a plan too if the audit passes it.
  if (!lower.incumbent.empty()) {
    const AuditResult check = eval::audit(scenario, lower.incumbent, audit);
    if (check.all_arrived && totalViolations(check) == 0 &&
        (!ref.upper || check.completion_time < *ref.upper)) {
      ref.upper = check.completion_time;
      ref.upper_source = "the MILP's incumbent, audited: 0 violations";
    }
  }
  ref.proven = lower.proven;
  ref.lower_seconds = lower.seconds;
  return ref;
}

}  // namespace mvpc::eval
