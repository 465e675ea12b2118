#include "mvpc_testbed/plan/robot_plan.h"

#include <algorithm>
#include <cmath>

#include "mvpc_testbed/check/check.h"

namespace mvpc::plan {

const char* toString(SolvePath path) {
  switch (path) {
    case SolvePath::kAtGoal:
      return "at-goal";
    case SolvePath::kFixedLinks:
      return "fixed-links";
    case SolvePath::kNearestLinks:
      return "nearest-links";
    case SolvePath::kBranchAndBound:
      return "branch-and-bound";
    case SolvePath::kFallback:
      return "fallback";
    case SolvePath::kFrozen:
      return "frozen";
    case SolvePath::kWaiting:
      return "waiting";
    case SolvePath::kStranded:
      return "stranded";
  }
  return "?";
}

bool solvePathFromString(const std::string& name, SolvePath* path) {
  for (SolvePath p : {SolvePath::kAtGoal, SolvePath::kFixedLinks, SolvePath::kNearestLinks,
                      SolvePath::kBranchAndBound, SolvePath::kFallback, SolvePath::kFrozen,
                      SolvePath::kWaiting, SolvePath::kStranded}) {
    if (name == toString(p)) {
      *path = p;
      return true;
    }
  }
  return false;
}

void RobotPlan::stateAt(double tau, double* u, double* s) const {
  const int h = horizon();
  if (tau <= 0.0) {
    *u = start_u;
    *s = start_s;
    return;
  }
  // Whole steps done, compared as a double: a tau far beyond the horizon (a stamp from a
  // distant future or past) would overflow an int.
  const double steps = std::floor(tau / dt);
  if (!(steps < h)) {
    *u = h > 0 ? arc_lengths.back() : start_u;
    *s = 0.0;
    return;
  }
  const int k = static_cast<int>(steps);
  const double u0 = k == 0 ? start_u : arc_lengths[k - 1];
  const double s0 = k == 0 ? start_s : speeds[k - 1];
  const double s1 = speeds[k];
  const double f = tau - k * dt;  // seconds into step k+1
  const double accel = (s1 - s0) / dt;
  *u = u0 + s0 * f + 0.5 * accel * f * f;
  *s = s0 + accel * f;
}

void integrate(const path::SplinePath& path, RobotPlan* plan) {
  const int h = plan->horizon();
  MVPC_CHECK(plan->dt > 0.0);
  plan->arc_lengths.resize(h);
  plan->points.resize(h);
  double u = plan->start_u, s = plan->start_s;
  for (int k = 0; k < h; ++k) {
    u += 0.5 * (s + plan->speeds[k]) * plan->dt;
    s = plan->speeds[k];
    plan->arc_lengths[k] = u;
    plan->points[k] = path.position(u);
  }
}

RobotPlan shifted(const path::SplinePath& path, const RobotPlan& plan) {
  MVPC_CHECK(plan.horizon() >= 1);
  MVPC_CHECK_MSG(plan.arc_lengths.size() == plan.speeds.size() &&
                     (plan.links.empty() || plan.links.size() == plan.speeds.size()),
                 "robot " + std::to_string(plan.robot_id) + ": " +
                     std::to_string(plan.speeds.size()) + " speeds, " +
                     std::to_string(plan.arc_lengths.size()) + " arc lengths, " +
                     std::to_string(plan.links.size()) + " link sets");
  RobotPlan next = plan;
  next.step = plan.step + 1;
  next.start_u = plan.arc_lengths.front();
  next.start_s = plan.speeds.front();
  std::rotate(next.speeds.begin(), next.speeds.begin() + 1, next.speeds.end());
  next.speeds.back() = 0.0;
  std::rotate(next.links.begin(), next.links.begin() + 1, next.links.end());
  if (next.links.size() >= 2) next.links.back() = next.links[next.links.size() - 2];
  next.fallback = true;
  next.solve_path = SolvePath::kFallback;
  integrate(path, &next);
  return next;
}

RobotPlan restingPlan(const path::SplinePath& path, int robot_id, long step, double dt, int horizon,
                      double u, double s, double a_min) {
  RobotPlan plan;
  plan.robot_id = robot_id;
  plan.step = step;
  plan.dt = dt;
  plan.start_u = u;
  plan.start_s = s;
  plan.speeds.resize(horizon);
  double v = s;
  for (int k = 0; k < horizon; ++k) {
    v = std::max(0.0, v + a_min * dt);
    plan.speeds[k] = v;
  }
  if (horizon > 0) plan.speeds.back() = 0.0;
  plan.links.assign(horizon, {});
  plan.fallback = true;
  plan.solve_path = SolvePath::kAtGoal;
  integrate(path, &plan);
  return plan;
}

}  // namespace mvpc::plan
