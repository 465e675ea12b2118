// safety_monitor_node: watches every robot's measured pose and trips the emergency stop
// (/estop, latched std_msgs/Bool true) when any pair comes closer than
// ~trip_fraction x d_safe. It never releases it: a person does, after looking
// (rostopic pub -1 /estop std_msgs/Bool false).
//   ~trip_fraction   (0, 1], default 0.8     ~pose_timeout  s, default 0.5: older poses
//                                              are not compared (a lost robot is the
//                                              followers' and the planner's to handle)
//   ~latency_budget  s, default 0.2     ~future_tolerance  s, default 0.25: the poses'
//                                              stamp check (a future one is dropped)
// Diagnostics: "separation" (closest fresh pair: WARN below d_safe, ERROR below the trip
// distance or while /estop is engaged) and "pose stamps" (every robot's stamp check).
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <cmath>
#include <map>

#include "mvpc_testbed/eval/safety.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

// Every private parameter the node reads (an unknown one is refused).
const std::vector<std::string> kSafetyMonitorParams = {"scenario_file", "trip_fraction",
                                                       "pose_timeout"};

class SafetyMonitorNode {
 public:
  SafetyMonitorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : scenario_(loadScenarioParam(pnh)),
        trip_distance_(loadBoundedParam(pnh, "trip_fraction", 0.8, 1e-3, 1.0) *
                       scenario_.planner.d_safe),
        pose_timeout_(loadBoundedParam(pnh, "pose_timeout", 0.5, 1e-3, 10.0)),
        pose_stamps_(loadStampCheckSettings(pnh, health::StampCheckSettings())),
        diagnostics_(nh) {
    refuseUnknownParams(pnh,
                        namesOf({kSafetyMonitorParams, kStampCheckParams, kDiagnosticsParams}));
    estop_pub_ = nh.advertise<std_msgs::Bool>("/estop", 1, true);
    estop_sub_ = nh.subscribe<std_msgs::Bool>(
        "/estop", 1, [this](const std_msgs::BoolConstPtr& m) { engaged_ = m->data; });
    for (const scenario::Robot& r : scenario_.robots) {
      stamps_.emplace(r.id, StampMonitor("robot " + std::to_string(r.id) + " pose", pose_stamps_,
                                         FutureStamps::kDrop));
      subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
          "/robot_" + std::to_string(r.id) + "/pose", 1,
          [this, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) { onPose(id, *m); }));
    }
    setUpDiagnostics();
    ROS_INFO("safety_monitor: trips /estop below %.3f m between any two of %zu robots",
             trip_distance_, scenario_.robots.size());
  }

 private:
  void onPose(int id, const geometry_msgs::PoseStamped& msg) {
    if (!stamps_.at(id).accept(msg.header.stamp)) return;
    PlanarPose pose;
    std::string error;
    if (!fromPoseMsg(msg, &pose, &error)) {
      ROS_WARN_THROTTLE(2.0, "safety_monitor: robot %d: pose rejected: %s", id, error.c_str());
      return;
    }
    latest_[id] = {msg.header.stamp, Eigen::Vector2d(pose.x, pose.y)};
    std::map<int, Eigen::Vector2d> fresh;
    for (const auto& [rid, seen] : latest_)
      if ((msg.header.stamp - seen.first).toSec() <= pose_timeout_) fresh[rid] = seen.second;
    const eval::PairDistance closest = eval::closestPair(fresh);
    closest_ = closest;
    if (closest.distance < closest_ever_.distance) closest_ever_ = closest;
    if (closest.distance < trip_distance_ && !engaged_) {
      std_msgs::Bool stop;
      stop.data = true;
      estop_pub_.publish(stop);
      engaged_ = true;
      ROS_ERROR("safety_monitor: robots %d and %d are %.3f m apart (trip %.3f m): /estop engaged",
                closest.a, closest.b, closest.distance, trip_distance_);
    }
  }

  void setUpDiagnostics() {
    diagnostic_updater::Updater& u = diagnostics_.updater();
    u.add("separation", [this](DiagnosticStatusWrapper& status) {
      const double d_safe = scenario_.planner.d_safe;
      if (std::isinf(closest_.distance)) {
        summarise(status, health::Level::kOk, "fewer than two fresh poses");
      } else {
        const health::Level level = health::levelBelow(closest_.distance, d_safe, trip_distance_);
        summarisef(status, level, "closest: robots %d and %d, %.3f m", closest_.a, closest_.b,
                   closest_.distance);
        status.addf("min distance (m)", "%.3f", closest_.distance);
      }
      if (engaged_) mergeSummary(status, health::Level::kError, "/estop engaged");
      if (!std::isinf(closest_ever_.distance))
        status.addf("min distance since the start (m)", "%.3f (robots %d and %d)",
                    closest_ever_.distance, closest_ever_.a, closest_ever_.b);
      status.addf("d_safe (m)", "%.3f", d_safe);
      status.addf("trip distance (m)", "%.3f", trip_distance_);
    });
    u.add("pose stamps", [this](DiagnosticStatusWrapper& status) {
      summarise(status, health::Level::kOk, "stamps ok");
      for (const auto& [id, stamps] : stamps_) stamps.report(status);
    });
  }

  scenario::Scenario scenario_;
  double trip_distance_, pose_timeout_;
  health::StampCheckSettings pose_stamps_;
  NodeDiagnostics diagnostics_;
  std::map<int, StampMonitor> stamps_;
  eval::PairDistance closest_, closest_ever_;  // among the latest fresh poses; over the run
  bool engaged_ = false;
  std::map<int, std::pair<ros::Time, Eigen::Vector2d>> latest_;
  ros::Publisher estop_pub_;
  ros::Subscriber estop_sub_;
  std::vector<ros::Subscriber> subs_;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNodeOf<SafetyMonitorNode>(argc, argv, "safety_monitor");
}
