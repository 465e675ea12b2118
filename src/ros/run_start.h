// How the run's epoch comes to a planner node; run::RunCoordinator decides, this carries
// it out over ROS.
//   The leader arms (checked every 0.1 s of wall time, and on /start), starts on /start
//   (std_msgs/Empty) or at once with auto_start, keeps the epoch on the parameter server
//   (/run_epoch: it outlives the node, so that a leader restarted mid-run resumes it) and
//   latches it on /run_epoch (std_msgs/Time).
//   The other nodes take the leader's latched /run_epoch.
// Either way `begin(t0)` is called once, as soon as this node's ROS clock runs.
#pragma once

#include <ros/ros.h>

#include <functional>
#include <vector>

#include "mvpc_testbed/run/run_coordinator.h"

namespace mvpc::ros_adapters {

class RunStart {
 public:
  // `run` and what `fixes` reads must outlive this object.
  RunStart(ros::NodeHandle& nh, bool leader, run::RunCoordinator& run,
           std::function<std::vector<run::RobotFix>()> fixes,
           std::function<void(const ros::Time& t0)> begin);

 private:
  void tryStart();
  void beginOnClock(const ros::Time& t0);

  ros::NodeHandle nh_;
  run::RunCoordinator& run_;
  std::function<std::vector<run::RobotFix>()> fixes_;
  std::function<void(const ros::Time&)> begin_;
  ros::Publisher epoch_pub_;
  ros::Subscriber start_sub_, epoch_sub_;
  ros::WallTimer arm_timer_, clock_wait_;
};

}  // namespace mvpc::ros_adapters
