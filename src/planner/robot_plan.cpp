#include "mvpc_testbed/planner/robot_plan.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mvpc::planner {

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
  }
  return "?";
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
  assert(plan.horizon() >= 1);
  RobotPlan next = plan;
  next.step = plan.step + 1;
  next.start_u = plan.arc_lengths.front();
  next.start_s = plan.speeds.front();
  std::rotate(next.speeds.begin(), next.speeds.begin() + 1, next.speeds.end());
  next.speeds.back() = 0.0;
  std::rotate(next.links.begin(), next.links.begin() + 1, next.links.end());
  if (next.links.size() >= 2) next.links.back() = next.links[next.links.size() - 2];
  next.fallback = true;
  next.stats = SolveStats();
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
  plan.stats.path = SolvePath::kAtGoal;
  integrate(path, &plan);
  return plan;
}

}  // namespace mvpc::planner
