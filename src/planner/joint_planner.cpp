#include "mvpc_testbed/planner/joint_planner.h"

#include "mvpc_testbed/planner/joint_round.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

JointRoundPlanner::JointRoundPlanner(const scenario::Scenario& scenario,
                                     const PlannerOptions& options)
    : settings_(scenario.planner),
      options_(options),
      book_(scenario, options),
      runner_(options.linear_solver, options.tolerance) {
  settings_.eta_d = scenario::plannedRange(scenario.planner);
}

void JointRoundPlanner::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &options_);
  book_.setTimeBudgets(options);
}

RoundReport JointRoundPlanner::plan(long step, const std::map<int, RobotState>& start) {
  const Deadline::Clock::time_point t0 = Deadline::Clock::now();
  RoundReport report;
  report.step = step;
  book_.trackProgress(step, start, &report);
  // The plans in force, shifted: a jointly feasible point of this round's problem.
  const std::map<int, RobotPlan> in_force = book_.shiftedPlans(step, start);
  std::vector<JointRobot> robots;
  std::vector<const RobotPlan*> plans;
  for (int id : book_.robotIds()) {
    const RobotPlan& mine = in_force.at(id);
    JointRobot jr;
    jr.robot = &book_.robot(id);
    jr.cap = &book_.turnCap(id);
    jr.start = start.at(id);
    if (book_.frozen(id)) {
      // Held at rest where it was last seen (its plan in force).
      jr.fixed = true;
      jr.held = SolvePath::kFrozen;
      jr.start = {mine.start_u, 0.0};
    } else if (book_.atGoal(id, jr.start)) {
      jr.fixed = true;
      jr.held = SolvePath::kAtGoal;
      jr.start = {jr.robot->path.length(), 0.0};
    }
    robots.push_back(jr);
    plans.push_back(&mine);
  }
  const Deadline deadline = options_.deterministic
                                ? Deadline::none()
                                : Deadline::after(t0, options_.round_time_budget * settings_.dt);
  std::vector<PlanOutcome> outcomes;
  const bool any_moves =
      std::any_of(robots.begin(), robots.end(), [](const JointRobot& r) { return !r.fixed; });
  if (any_moves) {
    outcomes = solveJointRound(runner_, options_, settings_, step, robots, plans, deadline);
  } else {
    for (const RobotPlan* p : plans) outcomes.push_back({*p, SolveStats()});
  }
  for (std::size_t r = 0; r < robots.size(); ++r) {
    if (outcomes[r].plan.fallback && !robots[r].fixed) ++report.fallbacks;
    book_.recordPlan(outcomes[r].plan, outcomes[r].stats);
  }
  report.wall_ms = millisecondsSince(t0);
  return report;
}

}  // namespace mvpc::planner
