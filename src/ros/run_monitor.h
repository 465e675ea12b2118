// Watches a run from the outside, as a lab would: the simulator's ground truth (or the
// measured poses) and the followers' references from the run's epoch until every robot
// rests at its goal; then audits it. Used by the demo's run_monitor node and by the
// rostest checker of whole runs.
#pragma once

#include <ros/ros.h>

#include <map>
#include <string>

#include "mvpc_testbed/eval/measured_run.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::ros_adapters {

struct RunMonitorSettings {
  std::string actual_topic = "ground_truth";  // per robot: ground_truth or pose
  double goal_tolerance = 0.05;               // m from the goal ...
  double rest_speed = 0.005;                  // ... and moving less than this (m/s, over 1 s)
  double connectivity_tolerance = 0.05;       // m beyond eta_d still counts as a link
};

struct RunSummary {
  double sim_seconds = 0.0;         // epoch to the last arrival
  std::map<int, double> arrival;    // s after the epoch
  std::map<int, double> rms_error;  // m, reference vs actual (-1: no overlap)
  eval::MeasuredAudit audit;
  std::string table;  // printable, one line per robot and the audit
};

class RunMonitor {
 public:
  RunMonitor(ros::NodeHandle& nh, const scenario::Scenario& scenario,
             const RunMonitorSettings& settings);
  bool started() const { return !epoch_.isZero(); }
  double sinceEpoch() const;  // sim s; 0 before the start
  // Robot `id` left the fleet at `t` (sim s; it dropped out, or the drop stranded it):
  // its arrival is not awaited, and from `t` the connectivity audit neither counts it as a
  // neighbour nor asks it for any (eval::auditTracks' left_at).
  void leaves(int id, double t) { left_at_[id] = t; }
  // Updates arrivals from the latest poses; true once every robot in the fleet rests at
  // its goal.
  bool allArrived();
  int arrivedCount() const;
  RunSummary summarise() const;  // after allArrived()

 private:
  struct RobotLog {
    eval::PositionTrack actual;
    std::vector<eval::TimedPoint> reference;
    double arrived_at = -1.0;
  };
  const scenario::Scenario& scenario_;
  RunMonitorSettings settings_;
  std::map<int, RobotLog> logs_;
  std::map<int, double> left_at_;
  std::vector<ros::Subscriber> subs_;
  ros::Time epoch_;
};

}  // namespace mvpc::ros_adapters
