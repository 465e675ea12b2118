#include "run_monitor.h"

#include <geometry_msgs/PoseStamped.h>
#include <std_msgs/Time.h>

#include <algorithm>
#include <cstdio>

namespace mvpc::ros_adapters {

RunMonitor::RunMonitor(ros::NodeHandle& nh, const scenario::Scenario& scenario,
                       const RunMonitorSettings& settings)
    : scenario_(scenario), settings_(settings) {
  subs_.push_back(nh.subscribe<std_msgs::Time>(
      "/run_epoch", 1, [this](const std_msgs::TimeConstPtr& m) { epoch_ = m->data; }));
  for (const scenario::Robot& r : scenario_.robots) {
    RobotLog& log = logs_[r.id];
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + settings_.actual_topic, 100, [&log](const geometry_msgs::PoseStampedConstPtr& m) {
          log.actual.add(m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y});
        }));
    subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "reference", 200, [&log](const geometry_msgs::PoseStampedConstPtr& m) {
          log.reference.push_back(
              {m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y}});
        }));
  }
}

double RunMonitor::sinceEpoch() const {
  return started() ? std::max(0.0, (ros::Time::now() - epoch_).toSec()) : 0.0;
}

bool RunMonitor::allArrived() {
  if (!started()) return false;
  bool all = true;
  for (const scenario::Robot& r : scenario_.robots) {
    RobotLog& log = logs_.at(r.id);
    if (log.arrived_at < 0.0 && !log.actual.empty() && log.actual.back() > epoch_.toSec() + 1.0) {
      const double t = log.actual.back();
      const Eigen::Vector2d here = log.actual.at(t);
      if ((here - r.goal()).norm() < settings_.goal_tolerance &&
          (here - log.actual.at(t - 1.0)).norm() < settings_.rest_speed)
        log.arrived_at = t;
    }
    all = all && (log.arrived_at >= 0.0 || left_at_.count(r.id) > 0);
  }
  return all;
}

int RunMonitor::arrivedCount() const {
  return static_cast<int>(std::count_if(logs_.begin(), logs_.end(),
                                        [](const auto& l) { return l.second.arrived_at >= 0.0; }));
}

RunSummary RunMonitor::summarise() const {
  RunSummary summary;
  const double t0 = epoch_.toSec();
  double end = t0;
  std::map<int, eval::PositionTrack> tracks;
  for (const auto& [id, log] : logs_) {
    end = std::max(end, log.arrived_at);
    tracks[id] = log.actual;
    summary.arrival[id] = log.arrived_at - t0;
    summary.rms_error[id] = eval::rmsError(log.reference, log.actual);
  }
  summary.sim_seconds = end - t0;
  summary.audit = eval::auditTracks(scenario_, tracks, t0, t0, end, 0.01,
                                    settings_.connectivity_tolerance, left_at_);
  char line[200];
  std::string& out = summary.table;
  std::snprintf(line, sizeof line, "robot  arrival_s  rms_tracking_m (reference vs %s)\n",
                settings_.actual_topic.c_str());
  out += line;
  for (const auto& [id, t] : summary.arrival) {
    std::snprintf(line, sizeof line, "%5d  %9.1f  %14.4f\n", id, t, summary.rms_error.at(id));
    out += line;
  }
  for (const auto& [id, t] : left_at_) {
    std::snprintf(line, sizeof line, "robot %d left the fleet at t0 + %.2f s\n", id, t - t0);
    out += line;
  }
  const eval::MeasuredAudit& a = summary.audit;
  std::snprintf(line, sizeof line,
                "min pairwise distance %.4f m (robots %d-%d at t0 + %.2f s); d_safe %.3f m\n",
                a.min_pair_distance, a.closest_a, a.closest_b, a.closest_time - t0,
                scenario_.planner.d_safe);
  out += line;
  std::snprintf(line, sizeof line,
                "connectivity shortfalls %d over %d step instants (n_conn %d, eta_d %.3f m "
                "+ %.3f m)\n",
                a.connectivity_violations, a.step_instants, scenario_.planner.n_conn,
                scenario_.planner.eta_d, settings_.connectivity_tolerance);
  out += line;
  return summary;
}

}  // namespace mvpc::ros_adapters
