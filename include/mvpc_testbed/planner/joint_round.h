// The joint round's solve (issue 16): every robot's plan for one step from one MINLP over
// all their speeds (joint_problem.h). Warm-started from the plans in force shifted — they
// are jointly feasible (docs/planner.md, "Connectivity: links that bind both ends") — it
// first solves with the links those plans declare fixed, then NLP branch-and-bound
// (branch_and_bound.h) over the pair binaries C_ab(k) for a better choice, within the
// round's deadline (none in deterministic mode: node and iteration limits only). When
// nothing solves, every robot keeps its plan in force (4.18), jointly feasible again.
#pragma once

#include <vector>

#include "mvpc_testbed/planner/deadline.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/joint_problem.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"

namespace mvpc::planner {

// Every robot's outcome, in the order of `robots`. in_force[r]: robot r's plan in force
// shifted to `step` (its fallback), starting at robots[r].start. A fixed robot's plan
// rests where it is (solve path JointRobot::held) and counts for links.
// Every outcome carries the round's stats (NLPs, nodes, the incumbent and relaxation
// values — uncertified: the problem is nonconvex, Ipopt's optima local — and the wall
// time of the whole round). settings.eta_d is the planned range.
std::vector<PlanOutcome> solveJointRound(IpoptRunner& runner, const PlannerOptions& options,
                                         const scenario::PlannerSettings& settings, long step,
                                         const std::vector<JointRobot>& robots,
                                         const std::vector<const RobotPlan*>& in_force,
                                         const Deadline& deadline);

}  // namespace mvpc::planner
