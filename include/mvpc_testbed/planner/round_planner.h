// A round planner: given every robot's start state for step t and the plans in force,
// it makes every robot's plan for the next horizon. SequentialPlanner (planner.h) is the
// seed's decision-ordered round; others implement the same interface, and the tools and
// planner_node pick one by PlannerOptions::round (makeRoundPlanner) — nothing else
// changes when one is added. (Not the run coordinator of run/: that decides when a round
// runs, this what it plans.)
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

// A robot not at its goal that has not moved on for PlannerOptions::stuck_steps rounds,
// and what holds it (right of way, links others count on it with, robots in its way).
struct StuckRobot {
  int robot = -1;
  long since_step = 0;             // the round it last moved on
  std::vector<std::string> waits;  // e.g. "gives way to robot 3 (...)"
};

struct RoundReport {
  long step = 0;
  std::vector<int> order;  // decision order used (robot ids; empty for a joint round)
  int fallbacks = 0;
  bool retried = false;        // the round was re-ordered and solved again
  bool retry_helped = false;   // ... and the retry had fewer fallbacks (and was kept)
  int deadlocks_detected = 0;  // waits found this round (robots stuck, or a cycle of waits)
  int deadlocks_resolved = 0;  // ... of which resolved
  // Robots whose plan in force entered the disc of a robot that dropped out (drop_out.h):
  // they brake to rest along their path as their fallback this round.
  std::vector<int> braking_for_dropped;
  double wall_ms = 0.0;
};

class RoundPlanner {
 public:
  virtual ~RoundPlanner() = default;

  // One RH step: plans for every robot taking effect at `step`, from their start states
  // (predicted for that instant). Plans from the previous round are shifted internally.
  virtual RoundReport plan(long step, const std::map<int, RobotState>& start) = 0;

  // The latest plan of every robot, and how each was made (empty stats for a plan
  // recorded from elsewhere).
  virtual const std::map<int, RobotPlan>& plans() const = 0;
  const RobotPlan& plan(int robot_id) const;
  virtual const SolveStats& solveStats(int robot_id) const = 0;
  virtual bool atGoal(int robot_id, const RobotState& state) const = 0;

  // The robot set may change between rounds (robots joining or leaving a run). A robot
  // added takes part from the next round; one removed is forgotten with its plan.
  // Whether a robot may join or leave is the caller's to decide before. Ids must be new,
  // resp. present.
  virtual void addRobot(const scenario::Robot& robot) = 0;
  virtual void removeRobot(int robot_id) = 0;
  virtual bool hasRobot(int robot_id) const = 0;
  // In the order they joined (the scenario's robots first, in its order).
  virtual const std::vector<int>& robotIds() const = 0;

  // A robot whose pose is stale is frozen: it is not solved for but held at rest at its
  // start state's u (where it was last seen), so the others plan around it.
  virtual void setFrozen(int robot_id, bool frozen) = 0;
  virtual bool frozen(int robot_id) const = 0;
  // Robot `robot_id` drops out (drop_out.h; its pose lost for longer than drop_timeout, or
  // the operator removes it), last seen at `last_seen`: it leaves the robot set, and from
  // the next round it is, for the others, a fixed obstacle there grown by dropGrowth(its
  // limits, pose_timeout) — no link for anyone. The links that counted on it are released.
  // `dropped`: false where this round planner cannot plan around it (it is then left as
  // it was); `stranded`: the robots the drop leaves with fewer than n_conn others in range,
  // held at rest (SolvePath::kStranded) from the next round.
  struct DropResult {
    bool dropped = false;
    std::vector<int> stranded;
  };
  virtual DropResult dropOut(int robot_id, const Eigen::Vector2d& last_seen,
                             double pose_timeout) = 0;

  // Forgets the plans made for steps before `step`: for robots held by the emergency
  // stop they no longer say where the robots are (every robot is then taken at rest at
  // its start state).
  virtual void forgetPlansBefore(long step) = 0;

  // The time budgets of `options` (valid: checkTimeBudgets) from the next round on.
  virtual void setTimeBudgets(const PlannerOptions& options) = 0;
  virtual const PlannerOptions& options() const = 0;

  // Robots stuck now, with what holds each, from the latest plans.
  virtual std::vector<StuckRobot> stuckRobots() const = 0;
  // Every robot not at its goal is stuck: nothing will change — the scenario cannot be
  // finished this way (a deadlock the planner could not resolve).
  virtual bool deadlocked(const std::map<int, RobotState>& state) const = 0;
};

// The round planner options.round names, for the scenario's robots.
std::unique_ptr<RoundPlanner> makeRoundPlanner(const scenario::Scenario& scenario,
                                               const PlannerOptions& options);

}  // namespace mvpc::planner
