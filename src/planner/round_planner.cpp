#include "mvpc_testbed/planner/round_planner.h"

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/planner/joint_planner.h"
#include "mvpc_testbed/planner/planner.h"

namespace mvpc::planner {

const RobotPlan& RoundPlanner::plan(int robot_id) const {
  const auto found = plans().find(robot_id);
  MVPC_CHECK_MSG(found != plans().end(), "no plan for robot " + std::to_string(robot_id));
  return found->second;
}

std::unique_ptr<RoundPlanner> makeRoundPlanner(const scenario::Scenario& scenario,
                                               const PlannerOptions& options) {
  switch (options.round) {
    case RoundKind::kSequential:
      return std::make_unique<SequentialPlanner>(scenario, options);
    case RoundKind::kJoint:
      return std::make_unique<JointRoundPlanner>(scenario, options);
  }
  MVPC_CHECK_MSG(false, "unknown round kind");
  return nullptr;
}

}  // namespace mvpc::planner
