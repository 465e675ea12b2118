#include "mvpc_testbed/planner/solve_parts.h"

#include <algorithm>
#include <sstream>

namespace mvpc::planner {

bool NlpAttempts::run(NlpProblem& problem, const std::vector<double>& start, NlpResult* out,
                      int max_iterations) {
  double max_seconds = kNoTimeLimit;
  if (deadline_.limited()) {
    const double left = deadline_.secondsLeft();
    if (left <= 1e-3) {
      stats_->failure = "robot time budget used up";
      stats_->out_of_time = true;
      return false;
    }
    max_seconds = std::min(options_.max_cpu_time, left);
  }
  *out = runner_.solve(problem, start,
                       max_iterations < 0 ? options_.max_iterations : max_iterations, max_seconds);
  ++stats_->nlp_solves;
  stats_->ipopt_iterations += out->iterations;
  if (!out->solved) {
    stats_->failure = out->status;
    stats_->out_of_time |= out->out_of_time;
    return false;
  }
  const double violation = problem.maxViolation(out->x);
  if (violation > options_.feasibility_tolerance) {
    std::ostringstream why;
    why << "returned point violates a constraint by " << violation;
    stats_->failure = why.str();
    return false;
  }
  return true;
}

RobotPlan speedPlan(const scenario::Robot& robot, long step, double dt, const RobotState& start,
                    const double* speeds, int horizon, bool end_at_rest, SolvePath solve_path) {
  RobotPlan plan;
  plan.robot_id = robot.id;
  plan.step = step;
  plan.dt = dt;
  plan.start_u = start.u;
  plan.start_s = start.s;
  plan.speeds.assign(speeds, speeds + horizon);
  for (double& s : plan.speeds) s = std::clamp(s, 0.0, robot.limits.s_max);
  if (end_at_rest) plan.speeds.back() = 0.0;
  plan.fallback = false;
  plan.solve_path = solve_path;
  plan::integrate(robot.path, &plan);
  if (!robot.loop) {
    // Ipopt stops within its tolerance of u <= U; never report a point past the goal.
    for (double& u : plan.arc_lengths) u = std::min(u, robot.path.length());
  }
  return plan;
}

}  // namespace mvpc::planner
