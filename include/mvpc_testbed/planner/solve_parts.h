// What every solve shares, one robot's (RobotSolver) and the joint round's
// (JointRoundPlanner): NLPs run within a budget, counted in the stats and re-checked on
// their own; and a plan made of solved speeds.
#pragma once

#include <vector>

#include "mvpc_testbed/planner/deadline.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"

namespace mvpc::planner {

// The NLPs of one solve, within its budget and counted in its stats.
class NlpAttempts {
 public:
  // All must outlive the attempts.
  NlpAttempts(IpoptRunner& runner, const PlannerOptions& options, const Deadline& deadline,
              SolveStats* stats)
      : runner_(runner), options_(options), deadline_(deadline), stats_(stats) {}

  const Deadline& deadline() const { return deadline_; }
  const PlannerOptions& options() const { return options_; }

  // One NLP within what is left of the budget; max_iterations < 0: the options'. The
  // returned point is re-checked on its own, never trusted.
  bool run(NlpProblem& problem, const std::vector<double>& start, NlpResult* out,
           int max_iterations = -1);

 private:
  IpoptRunner& runner_;
  const PlannerOptions& options_;
  const Deadline& deadline_;
  SolveStats* stats_;
};

// Robot `robot`'s plan for `step` from `start` with the solved speeds speeds[0..H-1]:
// clamped to [0, s_max], at rest at the end (end_at_rest), integrated, and never past
// the goal (Ipopt meets u <= U only to within its tolerance). No links yet.
RobotPlan speedPlan(const scenario::Robot& robot, long step, double dt, const RobotState& start,
                    const double* speeds, int horizon, bool end_at_rest, SolvePath solve_path);

}  // namespace mvpc::planner
