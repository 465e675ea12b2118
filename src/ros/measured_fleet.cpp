#include "measured_fleet.h"

#include <std_msgs/Bool.h>

#include <string>

#include "pose_conversions.h"

namespace mvpc::ros_adapters {

MeasuredFleet::MeasuredFleet(ros::NodeHandle& nh, const scenario::Scenario& scenario,
                             const PlannerNodeSettings& settings,
                             diagnostic_updater::Updater& updater)
    : settings_(settings), d_safe_(scenario.planner.d_safe), drops_(settings.drop_timeout) {
  for (const scenario::Robot& r : scenario.robots) {
    robots_.emplace(r.id, Robot(r, settings.projection_window));
    stamps_.emplace(r.id, StampMonitor("robot " + std::to_string(r.id) + " pose",
                                       settings.pose_stamps, FutureStamps::kDrop));
    subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        "/robot_" + std::to_string(r.id) + "/pose", 1,
        [this, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) { onPose(id, *m); }));
  }
  subs_.push_back(
      nh.subscribe<std_msgs::Bool>("/estop", 1, [this](const std_msgs::BoolConstPtr& m) {
        if (m->data != estop_)
          ROS_WARN("planner_node: emergency stop %s",
                   m->data ? "engaged: planning from rest" : "released");
        estop_ = m->data;
      }));
  addDiagnostics(updater);
}

void MeasuredFleet::onPose(int id, const geometry_msgs::PoseStamped& msg) {
  if (!stamps_.at(id).accept(msg.header.stamp)) return;
  PlanarPose pose;
  std::string error;
  if (!fromPoseMsg(msg, &pose, &error)) {
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d: pose rejected: %s", id, error.c_str());
    return;
  }
  Robot& m = robots_.at(id);
  if (!m.stamp.isZero() && msg.header.stamp < m.stamp) {
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d: pose rejected: stamp older than the last", id);
    return;
  }
  m.position = {pose.x, pose.y};
  m.progress.update(m.position);
  m.stamp = msg.header.stamp;
}

bool MeasuredFleet::stale(const Robot& robot, const ros::Time& now) const {
  return robot.stamp.isZero() || (now - robot.stamp).toSec() > settings_.pose_timeout;
}

std::vector<run::RobotFix> MeasuredFleet::fixes() const {
  std::vector<run::RobotFix> fixes;
  for (const auto& [id, m] : robots_) {
    run::RobotFix fix;
    fix.robot_id = id;
    if (!m.stamp.isZero()) fix.stamp = m.stamp.toSec();
    fix.from_start = (m.position - m.robot->start()).norm();
    fix.off_path = m.progress.offPath();
    fixes.push_back(fix);
  }
  return fixes;
}

std::map<int, plan::RobotState> MeasuredFleet::startStates(
    planner::RoundPlanner& planner, const ros::Time& at,
    const std::function<ros::Time(long step)>& step_stamp) {
  std::map<int, plan::RobotState> start;
  for (const auto& [id, m] : robots_) {
    if (out(planner, id, m, ros::Time::now())) continue;
    const bool is_stale = stale(m, ros::Time::now());
    if (is_stale != planner.frozen(id)) {
      if (is_stale)
        ROS_WARN("planner_node: robot %d: %s: frozen where last seen", id,
                 m.stamp.isZero() ? "no pose yet" : "pose stale");
      else
        ROS_INFO("planner_node: robot %d: fresh pose again: planned again", id);
      planner.setFrozen(id, is_stale);
    }
    const auto plan = planner.plans().find(id);
    const bool follows_plan = plan != planner.plans().end() && !estop_ && !is_stale;
    start[id] =
        plan::predictStart(*m.robot, follows_plan ? &plan->second : nullptr,
                           follows_plan ? step_stamp(plan->second.step).toSec() : 0.0,
                           m.progress.u(), m.stamp.toSec(), at.toSec(), settings_.goal_tolerance);
  }
  return start;
}

bool MeasuredFleet::out(planner::RoundPlanner& planner, int id, const Robot& m,
                        const ros::Time& now) {
  using Verdict = planner::DropWatch::Verdict;
  const Verdict verdict = drops_.update(id, now.toSec(), m.stamp.isZero() ? -1.0 : m.stamp.toSec());
  if (verdict == Verdict::kSeenAgain && !planner.hasRobot(id))
    ROS_WARN(
        "planner_node: robot %d seen again; rejoining needs the join checks (issue 18 item "
        "3): it stays out",
        id);
  if (verdict != Verdict::kDrops) return !planner.hasRobot(id);
  const double lost = (now - m.stamp).toSec();
  const planner::RoundPlanner::DropResult drop =
      planner.dropOut(id, m.position, settings_.pose_timeout);
  if (!drop.dropped) {
    ROS_WARN(
        "planner_node: robot %d: no pose for %.1f s, but this round planner cannot plan "
        "around a robot that dropped out: it stays frozen where last seen",
        id, lost);
    return false;
  }
  const double radius = planner::dropGrowth(m.robot->limits, settings_.pose_timeout) + d_safe_;
  ROS_WARN(
      "planner_node: robot %d dropped out: no pose for %.1f s (drop_timeout %.1f s); an "
      "obstacle for the others at (%.3f, %.3f), radius %.3f m; its links released",
      id, lost, settings_.drop_timeout, m.position.x(), m.position.y(), radius);
  for (int stranded : drop.stranded)
    ROS_ERROR(
        "planner_node: robot %d: after robot %d dropped out fewer than n_conn robots are "
        "in range: it cannot keep n_conn, and brakes to rest and holds there (stranded)",
        stranded, id);
  return true;
}

void MeasuredFleet::addDiagnostics(diagnostic_updater::Updater& updater) {
  for (const auto& [robot_id, measured] : robots_) {
    updater.add("robot " + std::to_string(robot_id) + " pose",
                [this, id = robot_id](DiagnosticStatusWrapper& status) {
                  const Robot& m = robots_.at(id);
                  if (m.stamp.isZero()) {
                    summarise(status, health::Level::kError, "no pose yet");
                  } else {
                    const double age = (ros::Time::now() - m.stamp).toSec();
                    const health::Level level = health::levelAbove(
                        age, settings_.pose_stamps.latency_budget, settings_.pose_timeout);
                    summarisef(status, level, "last pose %.3f s ago%s", age,
                               drops_.out(id)                   ? ": dropped out"
                               : level == health::Level::kError ? ": frozen where last seen"
                                                                : "");
                    status.addf("last pose age (s)", "%.3f", age);
                  }
                  stamps_.at(id).report(status);
                });
  }
}

}  // namespace mvpc::ros_adapters
