// What planner_node knows of the robots' motion: each robot's latest accepted pose on
// robot_<id>/pose (stamp-checked, validated, never older than the one before) and its
// progress along its path, and whether /estop (std_msgs/Bool) holds the robots; from
// them, what arming needs and the start states of the next plans. Statuses "robot <id>
// pose" per robot: age of the latest pose (WARN beyond the latency budget, ERROR beyond
// pose_timeout, when the robot is frozen; "dropped out" once it is) and the stamp check.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <vector>

#include "mvpc_testbed/plan/path_progress.h"
#include "mvpc_testbed/planner/drop_out.h"
#include "mvpc_testbed/planner/round_planner.h"
#include "mvpc_testbed/run/run_coordinator.h"
#include "mvpc_testbed/scenario/scenario.h"
#include "node_diagnostics.h"
#include "planner_node_settings.h"

namespace mvpc::ros_adapters {

class MeasuredFleet {
 public:
  // `scenario` must outlive this object.
  MeasuredFleet(ros::NodeHandle& nh, const scenario::Scenario& scenario,
                const PlannerNodeSettings& settings, diagnostic_updater::Updater& updater);

  // What arming needs: each robot's latest stamp and distances from its start and path.
  std::vector<run::RobotFix> fixes() const;
  // Every robot's start state at `at`, the instant its next plan takes effect, carrying
  // its measured offset along the plan in force (step_stamp: when a step takes effect).
  // A robot whose pose is stale (older than pose_timeout, or never seen) is frozen in
  // `planner`: held at rest where it was last seen, so the others plan around it; it
  // thaws when a fresh pose arrives — unless its pose was lost for longer than
  // drop_timeout: then it drops out (RoundPlanner::dropOut, at its last measured position)
  // and has no start state from then on, seen again or not (rejoining is a join, issue 18
  // item 3). While the emergency stop holds the robots, they do
  // not follow their plans: they are taken at rest where they stand, so that a release
  // resumes from the truth.
  std::map<int, plan::RobotState> startStates(
      planner::RoundPlanner& planner, const ros::Time& at,
      const std::function<ros::Time(long step)>& step_stamp);
  // Whether the emergency stop holds the robots.
  bool estop() const { return estop_; }

 private:
  struct Robot {
    Robot(const scenario::Robot& r, double window) : robot(&r), progress(r.path, window) {}
    const scenario::Robot* robot;
    plan::PathProgress progress;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    ros::Time stamp;  // of the latest accepted pose; zero: none yet
  };
  void onPose(int robot_id, const geometry_msgs::PoseStamped& msg);
  bool stale(const Robot& robot, const ros::Time& now) const;
  // Whether robot `id` is out of the planner's fleet now (it drops out at this call when
  // its pose has been lost for longer than drop_timeout); logs the drop and what it left.
  bool out(planner::RoundPlanner& planner, int id, const Robot& robot, const ros::Time& now);
  void addDiagnostics(diagnostic_updater::Updater& updater);

  const PlannerNodeSettings settings_;
  double d_safe_;  // m, the scenario's
  std::map<int, Robot> robots_;
  std::map<int, StampMonitor> stamps_;
  planner::DropWatch drops_;
  bool estop_ = false;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace mvpc::ros_adapters
