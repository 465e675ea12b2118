// From measured poses to the start states of the next plans (the planner node, DESIGN.md):
// a robot's progress along its path from its measured position, the state predicted for
// the instant the new plans take effect, and when a run may start.
#pragma once

#include <Eigen/Core>

#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::plan {

// Projects measured positions onto one robot's path, searching near the last projection
// so a self-crossing path or a loop never jumps to another branch; u is unwrapped on a
// loop (it keeps growing lap after lap, like the plans' arc lengths).
class PathProgress {
 public:
  // window: m either side of the last u searched (larger than a robot moves between two
  // poses, smaller than the distance between branches of a crossing).
  PathProgress(const path::SplinePath& path, double window);

  // The first fix searches the whole path; later ones only the window.
  double update(const Eigen::Vector2d& position);
  bool initialised() const { return initialised_; }
  double u() const { return u_; }
  // Distance from the measured position to its projection at the last update.
  double offPath() const { return off_path_; }

 private:
  const path::SplinePath* path_;
  double window_;
  bool initialised_ = false;
  double u_ = 0.0;
  double off_path_ = 0.0;
};

// The start state at time `at` of a robot measured at arc length `u_measured` at time
// `measured` (seconds on one clock). The follower tracks the plan in force, so the robot
// is expected to cover what that plan covers between the two instants at the plan's
// speed; the measured offset from the plan is carried forward. `plan` takes effect at
// `plan_time` (null: no plan yet, the robot is taken at rest). The result lies on the
// path (0 <= u <= U on an open path) with s >= 0; within `goal_tolerance` of the goal at
// a speed below it, it is the goal at rest.
RobotState predictStart(const scenario::Robot& robot, const RobotPlan* plan, double plan_time,
                        double u_measured, double measured, double at, double goal_tolerance);

}  // namespace mvpc::plan
