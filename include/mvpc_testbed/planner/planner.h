// The receding-horizon planner (seed 4.2.7, DESIGN.md): each robot in the decision
// order solves its MINLP against the others' plans — new plans of robots before it,
// shifted previous plans of robots after it — or keeps its shifted previous plan (4.18).
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/scenario.h"
#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::planner {

// The plan type is the plan module's; the planner makes plans of it.
using plan::RobotPlan;
using plan::RobotState;
using plan::SolvePath;

// How one robot's plan was solved for: solver telemetry, beside the plan (it is not part
// of what a plan promises). The plan message carries it for the logs.
struct SolveStats {
  int nlp_solves = 0;        // Ipopt calls (B&B nodes count one each)
  int bb_nodes = 0;          // branch-and-bound nodes explored
  int ipopt_iterations = 0;  // summed over every call
  double wall_ms = 0.0;      // whole robot solve
  std::string failure;       // why the last NLP failed, when it did
};

// A robot's new plan and how it was made.
struct PlanOutcome {
  RobotPlan plan;
  SolveStats stats;
};

// How Ipopt solves its KKT systems.
enum class LinearSolver {
  kDense,  // own dense Bunch-Kaufman (LAPACK, src/planner/dense_kkt) for small systems,
           // MUMPS for large ones and when the dense library cannot be loaded
  kMumps,  // MUMPS for every system
};

// Solver settings (not part of the scenario: how hard to try, not what to solve).
struct PlannerOptions {
  LinearSolver linear_solver = LinearSolver::kDense;
  double max_cpu_time = 0.1;            // s, Ipopt budget per NLP
  double robot_time_budget = 0.25;      // s, all NLPs of one robot in one round
  double round_time_budget = 0.9;       // x dt: a whole round (and its re-ordered retry) ends
                                        // within this; robots whose turn comes after it is
                                        // spent keep their shifted plans (4.18), so the plans
                                        // are out before they take effect
  int max_iterations = 150;             // Ipopt iterations per NLP
  int exploratory_iterations = 40;      // ... per NLP that tries a farther resting gap first
  double tolerance = 1e-6;              // Ipopt tol
  double feasibility_tolerance = 1e-7;  // own check of the returned plan
  int safety_subsamples = 1;            // d_safe enforced at this many instants per step
  int max_bb_nodes = 40;                // branch-and-bound nodes per robot solve
  double bb_gap = 1e-3;                 // m of summed distance-to-goal: closer is optimal enough
  bool fast_path = true;                // fixed-link NLPs before branch-and-bound (off: B&B
                                        // from the root, to test it and measure the saving)
  bool end_at_rest = true;              // s(t+H) = 0 (DESIGN.md; keep on)
  bool reorder_on_fallback = true;      // retry a round with fallen-back robots moved first
  bool keep_relied_links = true;        // later robots keep links earlier new plans count on
                                        // (DESIGN.md; off only to show what it prevents)
  double arrival_tolerance = 1e-3;      // m and m/s: at the goal and at rest
};

// The time budgets (max_cpu_time, robot_time_budget, round_time_budget), the options that
// may change between rounds, named as in config/planner.yaml, with their fixed bounds.
// cfg/Planner.cfg offers them under the same names and bounds.
std::vector<scenario::SettingField<PlannerOptions>> timeBudgetFields();

// The one check of the time budgets, for planner_node's loader and live tuning alike: in
// their bounds, and one NLP's and one robot's budget within the scenario's step dt (s).
std::optional<scenario::SettingProblem> checkTimeBudgets(const PlannerOptions& options, double dt);

// A stretch [from, to] of a robot's path within the (effective) safety distance of
// another robot's path. A robot resting there would block the other, so plans come to
// rest outside the zones of higher-priority robots that still have to pass: the round
// is then free of deadlock (robots stopped in each other's way for good).
struct ConflictZone {
  int other = -1;
  double from = 0.0, to = 0.0;  // m along this robot's path
  double other_until = 0.0;     // m along the other's path: past this, it has passed
};

// Zones of `robot`'s path against `other`'s (sampled every 2 cm).
std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance);

// What one robot in the order sees of another.
struct Neighbour {
  const scenario::Robot* robot = nullptr;
  const RobotPlan* plan = nullptr;  // starting at the same instant as the plan being made
  // counts_on_me[k-1]: the neighbour's plan relies on this robot at step k.
  std::vector<char> counts_on_me;
};

struct PlanRequest {
  const scenario::Robot* robot = nullptr;
  const TurnRateCap* cap = nullptr;
  const scenario::PlannerSettings* settings = nullptr;
  long step = 0;
  RobotState start;
  const RobotPlan* previous = nullptr;  // own previous plan shifted to this step, if any
  std::vector<Neighbour> others;
  const std::vector<ConflictZone>* zones = nullptr;  // of this robot's path; may be null
  double time_budget = -1.0;  // s for this solve (< 0: PlannerOptions::robot_time_budget);
                              // never more than robot_time_budget
};

// Solves one robot's problem. Owns its Ipopt application and buffers (reused across
// solves); not thread-safe — one per planning thread.
class RobotSolver {
 public:
  explicit RobotSolver(const PlannerOptions& options);
  ~RobotSolver();
  RobotSolver(const RobotSolver&) = delete;
  RobotSolver& operator=(const RobotSolver&) = delete;

  // A fresh plan, or the request's previous plan shifted (fallback) when no solve
  // succeeds in time. Never returns a plan that violates the robot's own limits.
  PlanOutcome solve(const PlanRequest& request);
  // The time budgets of `options` (timeBudgetFields) from the next solve on.
  void setTimeBudgets(const PlannerOptions& options);

  // For the derivative-checker test: Ipopt's own derivative test on the fast-path NLP,
  // or (relaxed) on the branch-and-bound root with every C_j(k) free. Returns Ipopt's
  // printed output.
  std::string checkDerivatives(const PlanRequest& request, bool relaxed = false);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RoundReport {
  long step = 0;
  std::vector<int> order;  // decision order used (robot ids)
  int fallbacks = 0;
  bool retried = false;       // the round was re-ordered and solved again
  bool retry_helped = false;  // ... and the retry had fewer fallbacks (and was kept)
  double wall_ms = 0.0;
};

class SequentialPlanner {
 public:
  SequentialPlanner(const scenario::Scenario& scenario, const PlannerOptions& options);

  // One RH step: plans for every robot taking effect at `step`, from their start states
  // (predicted for that instant). Plans from the previous round are shifted internally.
  RoundReport plan(long step, const std::map<int, RobotState>& start);

  // The parts of a round, for a planner that owns one robot (distributed mode): it
  // receives the new plans of robots before it and plans only its own.
  // Every robot's previous plan shifted to `step` (at rest at `start` where none is known).
  std::map<int, RobotPlan> shiftedPlans(long step, const std::map<int, RobotState>& start) const;
  // Robot `id`'s plan for `step` against `fresh` (new plans of robots before it in the
  // order; the links they count on bind) and `previous` (from shiftedPlans) for the rest.
  // time_budget (s, < 0: the robot's own) bounds the solve.
  PlanOutcome planRobot(int id, long step, const RobotState& start,
                        const std::map<int, RobotPlan>& fresh,
                        const std::map<int, RobotPlan>& previous, double time_budget = -1.0);
  // Makes `plan` its robot's latest (another node's plan, or the own one once published);
  // `stats`: how it was made, when this planner made it.
  void recordPlan(const RobotPlan& plan, const SolveStats& stats = SolveStats());

  // A robot whose pose is stale is frozen: it is not solved for but held at rest at its
  // start state's u (where it was last seen), so the others plan around it.
  void setFrozen(int robot_id, bool frozen);
  bool frozen(int robot_id) const { return frozen_.count(robot_id) > 0; }

  const std::map<int, RobotPlan>& plans() const { return plans_; }
  const RobotPlan& plan(int robot_id) const { return plans_.at(robot_id); }
  // How the latest plan of `robot_id` was made (empty for a plan recorded from elsewhere).
  const SolveStats& solveStats(int robot_id) const { return stats_.at(robot_id); }
  bool atGoal(int robot_id, const RobotState& state) const;
  // The time budgets of `options` (valid: checkTimeBudgets) from the next round on; the
  // other options stay as constructed.
  void setTimeBudgets(const PlannerOptions& options);
  const PlannerOptions& options() const { return options_; }
  // Order to use at `step` (the scenario's, or a seeded random permutation).
  std::vector<int> decisionOrder(long step) const;

 private:
  RobotPlan holdAtGoal(const scenario::Robot& robot, long step,
                       const std::vector<Neighbour>& others) const;
  std::map<int, PlanOutcome> solveRound(long step, const std::map<int, RobotState>& start,
                                        const std::vector<int>& order,
                                        std::chrono::steady_clock::time_point deadline,
                                        int* fallbacks);

  const scenario::Scenario& scenario_;
  PlannerOptions options_;
  std::map<int, TurnRateCap> caps_;
  std::map<int, std::vector<ConflictZone>> zones_;
  std::map<int, RobotPlan> plans_;
  std::map<int, SolveStats> stats_;  // of plans_, by robot
  std::set<int> frozen_;
  RobotSolver solver_;
};

}  // namespace mvpc::planner
