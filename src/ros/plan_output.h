// What planner_node publishes and reports of its plans: each on robot_<id>/plan
// (latched), stamped with the instant it takes effect and expiring plan_lifetime x dt
// after it (a follower whose planner is gone stops then), warned of when it is late or
// keeps the shifted plan (4.18) after failed solves; each round's report (a warning
// beyond dt, the summary once every robot is at its goal); and the status "round": the
// latest round's time and fallbacks, WARN beyond round_warn x dt and ERROR beyond dt (its
// plans are late), WARN when a robot kept its shifted plan more than fallback_warn_rounds
// rounds in a row.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <map>
#include <vector>

#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/run/round_log.h"
#include "planner_node_settings.h"

namespace mvpc::ros_adapters {

class PlanOutput {
 public:
  // Publishes the plans of `robot_ids` (the robots this node plans).
  PlanOutput(ros::NodeHandle& nh, const std::vector<int>& robot_ids,
             const PlannerNodeSettings& settings, double dt, diagnostic_updater::Updater& updater);

  // `plan` with its solve's telemetry, taking effect at `stamp`.
  void publish(const plan::RobotPlan& plan, const planner::SolveStats& stats,
               const ros::Time& stamp);
  // A plan from the solver: publish, and warn when it kept the shifted plan.
  void publishSolved(const plan::RobotPlan& plan, const planner::SolveStats& stats,
                     const ros::Time& stamp);
  // A round ended, leaving `plans` as every robot's latest.
  void reportRound(long step, double wall_ms, int fallbacks,
                   const std::map<int, plan::RobotPlan>& plans);

 private:
  const PlannerNodeSettings settings_;
  double dt_;
  std::map<int, ros::Publisher> publishers_;
  run::RoundLog rounds_;
};

}  // namespace mvpc::ros_adapters
