// How hard the planner tries (not what it solves: that is the scenario's).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::planner {

// How Ipopt solves its KKT systems.
enum class LinearSolver {
  kDense,  // own dense Bunch-Kaufman (LAPACK, src/planner/dense_kkt) for small systems,
           // MUMPS for large ones and when the dense library cannot be loaded
  kMumps,  // MUMPS for every system
};

// Which round planner makes the plans (round_planner.h).
enum class RoundKind {
  kSequential,  // the seed's: robots solve one after another in the decision order
  kJoint,       // one MINLP over every robot's speeds per round (joint_planner.h)
};

// The names of RoundKind as settings spell them ("sequential").
std::string roundKindName(RoundKind kind);
std::vector<std::string> roundKindNames();
// The kind named `name`; nullopt if none is.
std::optional<RoundKind> roundKindNamed(const std::string& name);
// "expected sequential or joint": the choices, for a message refusing another name.
std::string expectedRoundKinds();

// Solver settings (not part of the scenario: how hard to try, not what to solve).
struct PlannerOptions {
  RoundKind round = RoundKind::kSequential;  // ~round / --round: which round planner
  LinearSolver linear_solver = LinearSolver::kDense;
  double max_cpu_time = 0.1;            // s, Ipopt budget per NLP
  double robot_time_budget = 0.25;      // s, all NLPs of one robot in one round
  double round_time_budget = 0.9;       // x dt: a whole round (and its re-ordered retry) ends
                                        // within this; robots whose turn comes after it is
                                        // spent keep their shifted plans (4.18), so the plans
                                        // are out before they take effect
  bool deterministic = false;           // no wall-clock budget (the three above unused): only
                                        // max_iterations, exploratory_iterations and
                                        // max_bb_nodes bound a solve, so two runs give the
                                        // same plans whatever the machine's load
  int max_iterations = 150;             // Ipopt iterations per NLP
  int exploratory_iterations = 40;      // ... per NLP that tries a farther resting gap first
  double tolerance = 1e-6;              // Ipopt tol
  double feasibility_tolerance = 1e-7;  // own check of the returned plan
  int max_bb_nodes = 40;                // branch-and-bound nodes per robot solve
  double bb_gap = 1e-3;                 // m of summed distance-to-goal: closer is optimal enough
  bool fast_path = true;                // fixed-link NLPs before branch-and-bound (off: B&B
                                        // from the root, to test it and measure the saving)
  bool end_at_rest = true;              // s(t+H) = 0 (DESIGN.md; keep on)
  bool reorder_on_fallback = true;      // retry a round with fallen-back robots moved first
  bool keep_relied_links = true;        // later robots keep links earlier new plans count on
                                        // (DESIGN.md; off only to show what it prevents)
  double arrival_tolerance = 1e-3;      // m and m/s: at the goal and at rest
  int stuck_steps = 20;                 // a robot not at its goal that has not moved on for
                                        // this many rounds is stuck (a deadlock detected):
                                        // it solves first until it moves again
};

// The time budgets (max_cpu_time, robot_time_budget, round_time_budget), the options that
// may change between rounds, named as in config/planner.yaml, with their fixed bounds.
// cfg/Planner.cfg offers them under the same names and bounds.
std::vector<scenario::SettingField<PlannerOptions>> timeBudgetFields();

// The one check of the time budgets, for planner_node's loader and live tuning alike: in
// their bounds, and one NLP's and one robot's budget within the scenario's step dt (s).
std::optional<scenario::SettingProblem> checkTimeBudgets(const PlannerOptions& options, double dt);

// The time budgets of `from` into `to`; every other option of `to` stays.
void copyTimeBudgets(const PlannerOptions& from, PlannerOptions* to);

}  // namespace mvpc::planner
