#include "mvpc_testbed/plan/path_progress.h"

#include <algorithm>
#include <cmath>

namespace mvpc::plan {

PathProgress::PathProgress(const path::SplinePath& path, double window)
    : path_(&path), window_(window) {}

double PathProgress::update(const Eigen::Vector2d& position) {
  if (!initialised_) {
    u_ = path_->project(position);
    initialised_ = true;
  } else {
    const double wrapped = path_->project(position, path_->wrap(u_), window_);
    if (path_->closed()) {
      // Unwrap: the representative of `wrapped` nearest the last u.
      const double length = path_->length();
      u_ += std::remainder(wrapped - path_->wrap(u_), length);
    } else {
      u_ = wrapped;
    }
  }
  off_path_ = (path_->position(u_) - position).norm();
  return u_;
}

RobotState predictStart(const scenario::Robot& robot, const RobotPlan* plan, double plan_time,
                        double u_measured, double measured, double at, double goal_tolerance) {
  RobotState state{u_measured, 0.0};
  if (plan != nullptr) {
    double u_then = 0.0, s_then = 0.0, u_at = 0.0, s_at = 0.0;
    plan->stateAt(measured - plan_time, &u_then, &s_then);
    plan->stateAt(at - plan_time, &u_at, &s_at);
    state.u = u_measured + (u_at - u_then);
    state.s = std::max(0.0, s_at);
  }
  if (!robot.loop) {
    const double length = robot.path.length();
    state.u = std::clamp(state.u, 0.0, length);
    if (state.u >= length - goal_tolerance && state.s <= goal_tolerance) state = {length, 0.0};
  }
  return state;
}

}  // namespace mvpc::plan
