// A robot's broadcast plan: its speed profile along its path for the H step instants
// after the instant the plan takes effect. Speed is linear within a step, so arc length
// integrates trapezoidally: u(k) = u(k-1) + (s(k-1) + s(k)) dt / 2 (DESIGN.md 4.8*).
// The plan module is what every consumer of plans shares (follower, visualiser, audits,
// rmse_report, the planner itself); it does not link the solver.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mvpc_testbed/path/spline_path.h"

namespace mvpc::plan {

// How a plan came about (carried by the plan message as solve_path).
enum class SolvePath {
  kAtGoal,          // arrived: holds its goal, nothing solved
  kFixedLinks,      // fast path: connectivity choices fixed, one NLP
  kNearestLinks,    // second try: choices re-fixed to nearest neighbours, one NLP
  kBranchAndBound,  // NLP-based branch-and-bound over the choices
  kFallback,        // previous plan shifted by one step, at rest at its end (4.18)
  kFrozen,          // its pose is stale: held where last seen, an obstacle to the others
  kWaiting,         // at rest where it stands, giving way: it may rest nowhere farther
  kStranded,        // a robot dropped out and the rest cannot keep n_conn for it: braked to
                    // rest and held there, not driving disconnected (planner/drop_out.h)
};
const char* toString(SolvePath path);
// The SolvePath named `name` (toString's inverse); false for a name it does not know.
bool solvePathFromString(const std::string& name, SolvePath* path);

// Where a robot is along its path and how fast it goes there.
struct RobotState {
  double u = 0.0;  // m along the path (unwrapped for loops)
  double s = 0.0;  // m/s
};

struct RobotPlan {
  int robot_id = -1;
  long step = 0;         // RH step t: the plan takes effect at instant t
  double dt = 1.0;       // s
  double start_u = 0.0;  // m, arc length at the instant the plan takes effect
  double start_s = 0.0;  // m/s, speed then
  // k = 1..H (index k-1): speeds, arc lengths and points at the step instants.
  std::vector<double> speeds;
  std::vector<double> arc_lengths;
  std::vector<Eigen::Vector2d> points;
  // links[k-1]: ids of the robots this plan counts on at step k (its C_j(k) = 1).
  std::vector<std::vector<int>> links;
  bool fallback = false;  // true: not a fresh solve (4.18) — also true for the first plan
  SolvePath solve_path = SolvePath::kFallback;

  int horizon() const { return static_cast<int>(speeds.size()); }
  // Arc length and speed at time tau seconds after the plan takes effect (tau in
  // [0, H dt]; beyond it, at rest at the last point), integrated exactly as planned.
  void stateAt(double tau, double* u, double* s) const;
};

// Fills arc_lengths (unwrapped, so a loop robot's progress keeps growing) and points from
// start_u, start_s and speeds.
void integrate(const path::SplinePath& path, RobotPlan* plan);

// The plan one step later: speeds shifted by one and held at rest at the end, links
// shifted (the last step repeats the previous last step's links). Used by robots later in
// the decision order, and as the fallback of 4.18.
RobotPlan shifted(const path::SplinePath& path, const RobotPlan& plan);

// A plan that holds (u, s = 0) for H steps: robots at their goal, and the first plan.
// A robot starting with speed s0 > 0 brakes at a_min instead.
RobotPlan restingPlan(const path::SplinePath& path, int robot_id, long step, double dt, int horizon,
                      double u, double s, double a_min);

}  // namespace mvpc::plan
