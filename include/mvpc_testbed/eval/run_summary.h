// What a planned run came to, in one place for every tool that reports one (plan_scenario's
// summary and --json, bench_planner, bench_suite): the audit of the executed motion
// (audit.h), the planner's own counts and the outcome. Filled from an offline run by
// offline_summary.h; here only plain values, so this module needs no planner.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/report_json.h"

namespace mvpc::eval {

// How a run ended. outcomeOf decides it; a new outcome goes into both.
enum class Outcome {
  kComplete,    // every robot with a goal arrived (a run of loops only lasts its step limit)
  kIncomplete,  // the steps ran out first
  kUnsolvable,  // stopped early: every robot not at its goal was stuck, nothing could move
};
const char* toString(Outcome outcome);  // "complete", "incomplete", "unsolvable"

// A robot stuck when the run stopped unsolvable, and what held it.
struct DeadlockRecord {
  int robot = -1;
  long since_step = 0;             // the round it last moved on
  std::vector<std::string> waits;  // who it waits on, and why
};

// A robot-step whose plan in force was a fallback (4.18), and why the solve gave up.
struct FallbackRecord {
  long step = 0;
  int robot = -1;
  bool out_of_time = false;  // for lack of time; else for infeasibility
  std::string why;           // the solver's last failure (SolveStats::failure)
};

// The planner's side of a run, over every round.
struct PlannerCounts {
  long steps = 0;            // RH rounds run
  int robot_solves = 0;      // robot-steps not at the goal (solved or fell back)
  int branch_and_bound = 0;  // ... solved by branch-and-bound
  std::vector<FallbackRecord> fallbacks;
  int reordered_rounds = 0, reorder_helped = 0;
  int deadlocks_detected = 0, deadlocks_resolved = 0;  // summed over the rounds
  std::vector<DeadlockRecord> deadlock;                // unresolved: the run is unsolvable
  std::vector<double> solve_ms;                        // every robot solve counted in robot_solves
  std::vector<double> round_ms;                        // every round

  int fallbacksOutOfTime() const;
  int fallbacksInfeasible() const {
    return static_cast<int>(fallbacks.size()) - fallbacksOutOfTime();
  }
};

struct RunSummary {
  Outcome outcome = Outcome::kIncomplete;
  AuditResult audit;
  PlannerCounts planner;
};

Outcome outcomeOf(const AuditResult& audit, const PlannerCounts& planner);

// Every violation the audit counts, of every kind (safety, connectivity, the limits).
int totalViolations(const AuditResult& audit);

// plan_scenario --json: the scenario's settings, the outcome, completion and arrivals, the
// closest approach, each kind of violation with its worst sample, the fallbacks (for
// time, for infeasibility, each with its reason), deadlocks, solve and round times. No
// inf or nan: a figure the run does not have is null with "<key>_reason" (report_json.h).
Json runSummaryJson(const scenario::Scenario& scenario, const RunSummary& summary);

// plan_scenario's printed summary: the same figures as lines of text.
void printSummary(std::ostream& out, const scenario::Scenario& scenario, const RunSummary& summary);

// One fixed-width table row of a run for the benchmarks: outcome, completion, violations
// of each kind, fallbacks (for time / infeasible), deadlocks (detected / resolved), solve
// median and p99, round p99. A tool prints its own leading columns, then these; the header
// is two lines (names, then units).
std::string summaryRowHeader(int line);
std::string summaryRow(const RunSummary& summary);

}  // namespace mvpc::eval
