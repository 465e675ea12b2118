// The planner's solve telemetry into a plan message (the planner node only: the plan
// type carries no telemetry, and only planning processes link the planner).
#pragma once

#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/planner/planner.h"

namespace mvpc::ros_adapters {

inline void setSolveStats(const planner::SolveStats& stats, mvpc_testbed::RobotPlan* msg) {
  msg->solve_ms = stats.wall_ms;
  msg->nlp_solves = stats.nlp_solves;
  msg->bb_nodes = stats.bb_nodes;
  msg->ipopt_iterations = stats.ipopt_iterations;
}

}  // namespace mvpc::ros_adapters
