// The receding-horizon planner (seed 4.2.7, DESIGN.md): each robot in the decision
// order solves its MINLP against the others' plans — new plans of robots before it,
// shifted previous plans of robots after it — or keeps its shifted previous plan (4.18).
// RobotSolver puts together the parts of one robot's solve (problem_builder.h,
// link_choice.h, right_of_way.h, branch_and_bound.h, ipopt_runner.h); SequentialPlanner
// runs the round.
#pragma once

#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/deadline.h"
#include "mvpc_testbed/planner/drop_out.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"
#include "mvpc_testbed/planner/right_of_way.h"
#include "mvpc_testbed/planner/round_planner.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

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

class SequentialPlanner : public RoundPlanner {
 public:
  using RoundPlanner::plan;
  // The scenario's robots take part from the start; its planner settings hold throughout.
  SequentialPlanner(const scenario::Scenario& scenario, const PlannerOptions& options);

  // The robot set may change between rounds (robots joining or leaving a run). A robot
  // added takes part from the next round, last in right of way and in a given decision
  // order; one removed is forgotten with its plan, and the others' conflict zones against
  // it go. Whether a robot may join or leave (the coordination-diagram checks, links that
  // counted on it) is the caller's to decide before. Ids must be new, resp. present.
  void addRobot(const scenario::Robot& robot) override;
  void removeRobot(int robot_id) override;
  bool hasRobot(int robot_id) const override { return members_.count(robot_id) > 0; }
  // In the order they joined (the scenario's robots first, in its order).
  const std::vector<int>& robotIds() const override { return joined_; }

  // One RH step: plans for every robot taking effect at `step`, from their start states
  // (predicted for that instant). Plans from the previous round are shifted internally.
  RoundReport plan(long step, const std::map<int, RobotState>& start) override;

  // The parts of a round, for a planner that owns one robot (distributed mode): it
  // receives the new plans of robots before it and plans only its own.
  // Every robot's previous plan shifted to `step` (at rest at `start` where none is known).
  // A plan in force that enters the disc of a robot that dropped out is replaced by braking
  // to rest along the path (a fallback); those robots go into `braking` when given.
  std::map<int, RobotPlan> shiftedPlans(long step, const std::map<int, RobotState>& start,
                                        std::vector<int>* braking = nullptr) const;
  // Robot `id`'s plan for `step` against `fresh` (new plans of robots before it in the
  // order; the links they count on bind) and `previous` (from shiftedPlans) for the rest.
  // time_budget (s, < 0: the robot's own) bounds the solve.
  PlanOutcome planRobot(int id, long step, const RobotState& start,
                        const std::map<int, RobotPlan>& fresh,
                        const std::map<int, RobotPlan>& previous, double time_budget = -1.0);
  // Makes `plan` its robot's latest (another node's plan, or the own one once published);
  // `stats`: how it was made, when this planner made it. Links to robots that dropped out
  // here are released from it.
  void recordPlan(const RobotPlan& plan, const SolveStats& stats = SolveStats());

  // Forgets the plans made for steps before `step` (and how they were made). For robots
  // that have not followed them — held by the emergency stop — they no longer say where
  // the robots are: shifted, they would have them moving where they are not, to the others
  // and as their own fallback (4.18). Without them every robot is taken at rest at its
  // start state (shiftedPlans) and falls back to rest there. Plans for `step` already
  // received (distributed mode) stay.
  void forgetPlansBefore(long step) override;

  // A robot whose pose is stale is frozen: it is not solved for but held at rest at its
  // start state's u (where it was last seen), so the others plan around it.
  void setFrozen(int robot_id, bool frozen) override;
  bool frozen(int robot_id) const override { return frozen_.count(robot_id) > 0; }
  // The robot leaves (removeRobot) and becomes an obstacle (drop_out.h); the robots in
  // range of it stay where they are in the plans in force, their links to it released.
  DropResult dropOut(int robot_id, const Eigen::Vector2d& last_seen, double pose_timeout) override;
  // Held at rest after a drop left it short of n_conn (RoundPlanner::dropOut).
  bool stranded(int robot_id) const { return stranded_.count(robot_id) > 0; }
  const std::vector<DroppedRobot>& droppedRobots() const { return dropped_; }

  const std::map<int, RobotPlan>& plans() const override { return plans_; }
  // How the latest plan of `robot_id` was made (empty for a plan recorded from elsewhere).
  const SolveStats& solveStats(int robot_id) const override { return stats_.at(robot_id); }
  bool atGoal(int robot_id, const RobotState& state) const override;
  // The time budgets of `options` (valid: checkTimeBudgets) from the next round on; the
  // other options stay as constructed.
  void setTimeBudgets(const PlannerOptions& options) override;
  const PlannerOptions& options() const override { return options_; }

  // Robots stuck now (StuckRobot), with what holds each, from the latest plans.
  std::vector<StuckRobot> stuckRobots() const override;
  // Every robot not at its goal is stuck: nothing moves, so nothing will change — the
  // scenario cannot be finished this way (a deadlock the planner could not resolve).
  bool deadlocked(const std::map<int, RobotState>& state) const override;
  // Order to solve in at `step`, robots starting from `start`: the scenario's policy
  // (scenario::OrderPolicy) over the right-of-way priority.
  std::vector<int> decisionOrder(long step, const std::map<int, RobotState>& start) const;

  // For a round planner that keeps its robots here (JointRoundPlanner): robot `id` and
  // its path's turn-rate cap, and the progress tracking of a round at `step` — counts
  // deadlocks detected (a robot stuck) and resolved (it moved on again).
  const scenario::Robot& robot(int id) const { return member(id).robot; }
  const TurnRateCap& turnCap(int id) const { return member(id).cap; }
  void trackProgress(long step, const std::map<int, RobotState>& start, RoundReport* report);

 private:
  // One robot taking part: its path's turn-rate cap (which points into `robot`, so a
  // member never moves: they live in a map) and its conflict zones against robots before
  // it in right of way.
  struct Member {
    Member(const scenario::Robot& r, double dt)
        : robot(r), cap(robot.path, robot.limits, dt), cells(scenario::pathCells(robot.path)) {}
    Member(const Member&) = delete;
    Member& operator=(const Member&) = delete;
    scenario::Robot robot;
    TurnRateCap cap;
    scenario::PathCells cells;  // its path's cells of the coordination diagrams
    std::vector<ConflictZone> zones;
  };
  const Member& member(int robot_id) const;
  // Zones of robot `mine`'s path against robot `theirs`'s.
  std::vector<ConflictZone> zonesAgainst(const Member& mine, const Member& theirs) const;
  // Adds to `mine`'s zones those against `theirs` if it gives way to it: `theirs` comes
  // first in right of way, or `mine` at its goal would block it for good.
  void giveWay(Member& mine, const Member& theirs, bool theirs_first) const;
  // Others as robot `id` sees them, with the links their plans count on it with.
  std::vector<Neighbour> neighboursOf(int id, const std::map<int, RobotPlan>& fresh,
                                      const std::map<int, RobotPlan>& previous) const;
  RobotPlan holdAtGoal(const scenario::Robot& robot, long step,
                       const std::vector<Neighbour>& others, const RobotPlan* previous) const;
  std::map<int, PlanOutcome> solveRound(long step, const std::map<int, RobotState>& start,
                                        const std::vector<int>& order, const Deadline& deadline,
                                        int* fallbacks, std::vector<int>* braking);
  // The dropped robots as robot `mine` keeps out of them.
  std::vector<Obstacle> obstaclesFor(const scenario::Robot& mine) const;
  // Whether `plan` (of robot `r`) comes, at its start or a step instant, within d_safe plus
  // the growth of a dropped robot's last pose.
  bool entersDropDisc(const scenario::Robot& r, const RobotPlan& plan) const;

  std::vector<std::string> waitsOf(int robot_id) const;
  // A robot stuck that gives way by priority to a robot that has still to pass its zone
  // ahead, and is stuck too, moves just above that robot in priority — once per pair, so promotions
  // are finite and the fixed-priority argument holds for the priority finally reached
  // (docs/planner.md). Waits for a goal (blocksAtGoal) are never undone.
  // Returns whether it moved.
  bool promote(int robot_id);

  struct Progress {
    double u = 0.0;  // where it last moved on
    long step = 0;   // ... and when
    bool stuck = false;
  };

  scenario::PlannerSettings settings_;
  PlannerOptions options_;
  std::map<int, Member> members_;
  std::vector<int> joined_;    // member ids in the order they joined
  std::vector<int> priority_;  // right of way, first = highest: the given decision order
                               // (ids when it is random), robots that joined later after
  std::map<int, RobotPlan> plans_;
  std::map<int, SolveStats> stats_;  // of plans_, by robot
  std::set<int> frozen_;
  std::vector<DroppedRobot> dropped_;
  std::set<int> stranded_;
  std::map<int, Progress> progress_;
  std::set<std::pair<int, int>> promoted_;     // (robot, robot it was moved above)
  long last_promotion_ = -1, last_step_ = -1;  // rounds
  RobotSolver solver_;
};

}  // namespace mvpc::planner
