// What one robot's solve takes (PlanRequest: the robot, its start, the others' plans) and
// gives (PlanOutcome: a plan and how it was made).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

// The plan type is the plan module's; the planner makes plans of it.
using plan::RobotPlan;
using plan::RobotState;
using plan::SolvePath;

// How one robot's plan was solved for: solver telemetry, beside the plan (it is not part
// of what a plan promises). The plan message carries it for the logs.
struct SolveStats {
  int nlp_solves = 0;  // Ipopt calls (B&B nodes count one each)
  int bb_nodes = 0;    // branch-and-bound nodes explored
  // Branch-and-bound's incumbent objective (summed distance to goal, m) and the best
  // relaxation value it saw — not certified: the problem is nonconvex, Ipopt's optima
  // local. NaN where branch-and-bound did not run or found nothing.
  double bb_incumbent = std::numeric_limits<double>::quiet_NaN();
  double bb_relaxation = std::numeric_limits<double>::quiet_NaN();
  int ipopt_iterations = 0;  // summed over every call
  double wall_ms = 0.0;      // whole robot solve
  std::string failure;       // why the last NLP failed, when it did
  bool out_of_time = false;  // a fallback for lack of time (not for infeasibility)
};

// A robot's new plan and how it was made.
struct PlanOutcome {
  RobotPlan plan;
  SolveStats stats;
};

// A stretch [from, to] of a robot's path where, at rest, it would come within the safety
// distance of the other robot's path before `other_until` along it. Plans come to rest
// outside the zones of the robots they give way to until those have passed
// (right_of_way.h), so no robot rests in the way of one it must let by.
struct ConflictZone {
  int other = -1;
  double from = 0.0, to = 0.0;  // m along this robot's path
  double other_until = 0.0;     // m along the other's path: past this, it has passed
};

// m beyond the planned range (eta_d less the planning margin) at which a link still counts
// as kept: a solve meets it only to within its tolerance. Well inside the margin
// (scenario/safety_distance.h), so the audit against eta_d never sees it.
constexpr double kLinkSlack = 1e-6;

// What one robot in the order sees of another.
struct Neighbour {
  const scenario::Robot* robot = nullptr;
  const RobotPlan* plan = nullptr;  // starting at the same instant as the plan being made
  // counts_on_me[k-1]: the neighbour's plan relies on this robot at step k.
  std::vector<char> counts_on_me;
};

// A robot that dropped out (drop_out.h), as the others see it: a fixed point they keep
// `clearance` from at every checked instant. It is no link for anyone.
struct Obstacle {
  int robot = -1;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double clearance = 0.0;  // m, dropClearance
};

struct PlanRequest {
  const scenario::Robot* robot = nullptr;
  const TurnRateCap* cap = nullptr;
  const scenario::PlannerSettings* settings = nullptr;
  long step = 0;
  RobotState start;
  const RobotPlan* previous = nullptr;  // own plan in force (shifted, or resting): the fallback
  std::vector<Neighbour> others;
  std::vector<Obstacle> obstacles;                   // robots that dropped out
  const std::vector<ConflictZone>* zones = nullptr;  // of this robot's path; may be null
  double time_budget = -1.0;  // s for this solve (< 0: PlannerOptions::robot_time_budget);
                              // never more than robot_time_budget
};

// Index in request.others of robot `id`, which must be one of them.
std::size_t neighbourIndex(const PlanRequest& request, int id);

}  // namespace mvpc::planner
