// The joint round planner (issue 16 item 2): one MINLP over every robot's speeds per
// round (joint_round.h), instead of one robot after another. No decision order and no
// right of way: the joint problem decides who passes first. What every round planner
// keeps about its robots — the robot set, the plans in force and their shifting, arrival,
// frozen robots, progress and stuck tracking — is SequentialPlanner's public bookkeeping
// (the same a distributed node uses to plan its one robot), kept here as `book_`.
#pragma once

#include <map>
#include <vector>

#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/planner/round_planner.h"

namespace mvpc::planner {

class JointRoundPlanner : public RoundPlanner {
 public:
  using RoundPlanner::plan;
  JointRoundPlanner(const scenario::Scenario& scenario, const PlannerOptions& options);

  RoundReport plan(long step, const std::map<int, RobotState>& start) override;

  const std::map<int, RobotPlan>& plans() const override { return book_.plans(); }
  const SolveStats& solveStats(int robot_id) const override { return book_.solveStats(robot_id); }
  bool atGoal(int robot_id, const RobotState& state) const override {
    return book_.atGoal(robot_id, state);
  }
  void addRobot(const scenario::Robot& robot) override { book_.addRobot(robot); }
  void removeRobot(int robot_id) override { book_.removeRobot(robot_id); }
  bool hasRobot(int robot_id) const override { return book_.hasRobot(robot_id); }
  const std::vector<int>& robotIds() const override { return book_.robotIds(); }
  void setFrozen(int robot_id, bool frozen) override { book_.setFrozen(robot_id, frozen); }
  bool frozen(int robot_id) const override { return book_.frozen(robot_id); }
  // Not yet: the joint problem has no obstacle rows. The robot stays frozen (an obstacle
  // at the safety distance that still counts for connectivity).
  DropResult dropOut(int, const Eigen::Vector2d&, double) override { return {}; }
  void forgetPlansBefore(long step) override { book_.forgetPlansBefore(step); }
  void setTimeBudgets(const PlannerOptions& options) override;
  const PlannerOptions& options() const override { return options_; }
  std::vector<StuckRobot> stuckRobots() const override { return book_.stuckRobots(); }
  bool deadlocked(const std::map<int, RobotState>& state) const override {
    return book_.deadlocked(state);
  }

 private:
  scenario::PlannerSettings settings_;  // eta_d: the planned range
  PlannerOptions options_;
  SequentialPlanner book_;
  IpoptRunner runner_;
};

}  // namespace mvpc::planner
