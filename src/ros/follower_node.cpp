// follower_node: one robot's trajectory follower (control::TrajectoryFollower).
//   rosrun mvpc_testbed follower_node _robot_id:=3 _scenario_file:=FILE [settings...]
//   roslaunch mvpc_testbed follower.launch robot_id:=3 scenario:=FILE
// Topics are absolute, /robot_<id>/{pose, plan, cmd_vel, reference}, so the node works the
// same started in the root namespace or in robot_<id> (as the launch files do).
//
// A control tick runs on every valid pose as it arrives (lowest latency: pose -> cmd_vel
// in the callback) and on a ros::Timer at ~rate (sim time when use_sim_time) in between;
// a timer tick within half a period of the last tick is skipped. Every tick publishes
// cmd_vel and, while a plan is in force, the desired pose as reference (stamped with the
// tick time). The rate, pose timeout and gains can be tuned live (live_settings.h,
// cfg/Follower.cfg). Anything but tracking publishes a zero cmd_vel; the reason is warned about,
// throttled. A rejected pose or plan message is warned about (throttled) and not used: a
// robot whose poses are all rejected stops when the last good one times out.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/param.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "mvpc_testbed/FollowerConfig.h"
#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/control/trajectory_follower.h"
#include "live_settings.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

constexpr double kWarnPeriod = 2.0;  // s between repeats of one warning

// Private parameters (defaults: FollowerSettings): limit_margin (v_max, w_max default to
// it times the robot's s_max, omega_max) and every field of followerSettingFields, checked
// by checkFollowerSettings (the validator live tuning runs too). Besides them only robot_id,
// scenario_file and the reconfigure server's own copies of the fields (their .cfg names)
// may be set: a misspelt gain is refused, not ignored.
void refuseUnknownParams(
    const ros::NodeHandle& private_nh,
    const std::vector<scenario::SettingField<control::FollowerSettings>>& fields) {
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names)) return;  // master unreachable: nothing to check
  std::vector<std::string> known = {"robot_id", "scenario_file"};
  std::string settings = "limit_margin";
  for (const auto& f : fields) {
    known.insert(known.end(), {f.name, cfgName(f.name)});
    settings += ", " + f.name;
  }
  known.push_back("limit_margin");
  const std::string prefix = private_nh.getNamespace() + "/";
  for (const std::string& name : names) {
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string relative = name.substr(prefix.size());
    if (std::find(known.begin(), known.end(), relative) == known.end())
      throw ParameterError("parameter " + name + " is not a follower setting (known: " +
                           settings + ")");
  }
}

// The validator for a robot of these limits (the loader's and live tuning's).
auto followerCheck(const scenario::Limits& limits) {
  return [limits](const control::FollowerSettings& s) {
    return control::checkFollowerSettings(s, limits);
  };
}

// Throws ParameterError.
control::FollowerSettings loadFollowerSettings(const ros::NodeHandle& nh,
                                               const scenario::Limits& limits) {
  const auto fields = control::followerSettingFields(limits);
  refuseUnknownParams(nh, fields);
  const double margin = loadBoundedParam(nh, "limit_margin", control::kLimitMargin, 1.0, 3.0);
  return loadSettingParams(nh, fields, control::followerSettingsFor(limits, margin),
                           followerCheck(limits));
}

class FollowerNode {
 public:
  FollowerNode(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
               const scenario::Scenario& scenario, int robot_id)
      : robot_id_(robot_id),
        follower_(scenario.robot(robot_id),
                  loadFollowerSettings(private_nh, scenario.robot(robot_id).limits)),
        live_(private_nh, control::followerSettingFields(scenario.robot(robot_id).limits),
              follower_.settings(), followerCheck(scenario.robot(robot_id).limits),
              [this](const control::FollowerSettings& s) {
                follower_.setSettings(s);
                timer_.setPeriod(ros::Duration(1.0 / s.rate));
              }) {
    const std::string ns = "/robot_" + std::to_string(robot_id) + "/";
    const control::FollowerSettings& s = follower_.settings();
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>(ns + "cmd_vel", 1);
    reference_pub_ = nh.advertise<geometry_msgs::PoseStamped>(ns + "reference", 10);
    // Latest pose only, no Nagle delay: it is the latency-critical input.
    pose_sub_ = nh.subscribe(ns + "pose", 1, &FollowerNode::onPose, this,
                             ros::TransportHints().tcpNoDelay());
    plan_sub_ = nh.subscribe(ns + "plan", 10, &FollowerNode::onPlan, this);
    // Latched: a follower started while the stop is engaged holds from its first tick.
    estop_sub_ = nh.subscribe("/estop", 1, &FollowerNode::onEstop, this,
                              ros::TransportHints().tcpNoDelay());
    timer_ = nh.createTimer(ros::Duration(1.0 / s.rate), &FollowerNode::onTimer, this);
    ROS_INFO("follower robot %d: %s at %.0f Hz, pose timeout %.3f s, v_max %.3f m/s, "
             "w_max %.3f rad/s",
             robot_id, (ns + "{pose,plan} -> cmd_vel, reference").c_str(), s.rate,
             s.pose_timeout, s.v_max, s.w_max);
  }

 private:
  void onPose(const geometry_msgs::PoseStamped& msg) {
    PlanarPose pose;
    std::string error;
    if (!fromPoseMsg(msg, &pose, &error)) {
      ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: pose rejected: %s", robot_id_,
                        error.c_str());
      return;
    }
    follower_.setPose(pose, msg.header.stamp.toSec());
    tick(ros::Time::now());
  }

  void onPlan(const mvpc_testbed::RobotPlan& msg) {
    planner::RobotPlan plan;
    std::string error;
    if (!fromMsg(msg, &plan, &error) ||
        !follower_.addPlan(plan, msg.header.stamp.toSec(), &error))
      ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: plan (step %ld) rejected: %s",
                        robot_id_, static_cast<long>(msg.step), error.c_str());
  }

  void onEstop(const std_msgs::Bool& msg) {
    if (msg.data == follower_.estop()) return;
    follower_.setEstop(msg.data);
    if (msg.data)
      ROS_WARN("follower robot %d: emergency stop engaged: holding at zero", robot_id_);
    else
      ROS_INFO("follower robot %d: emergency stop released: tracking again", robot_id_);
    tick(ros::Time::now());  // the zero goes out now, not at the next tick
  }

  void onTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    if (!last_tick_.isZero() && (now - last_tick_).toSec() < 0.5 / follower_.settings().rate)
      return;  // a pose just ticked
    tick(now);
  }

  void tick(const ros::Time& now) {
    last_tick_ = now;
    const control::FollowerOutput out = follower_.update(now.toSec());
    geometry_msgs::Twist cmd;
    cmd.linear.x = out.v;
    cmd.angular.z = out.w;
    cmd_pub_.publish(cmd);
    if (out.has_reference) reference_pub_.publish(toPoseMsg(out.reference, now));
    warn(out.status);
  }

  // One call site per status, so that one reason's throttle does not hide another's.
  void warn(control::FollowerStatus status) const {
    using control::FollowerStatus;
    const char* why = control::toString(status);
    switch (status) {
      case FollowerStatus::kTracking:
        break;
      case FollowerStatus::kAtGoal:
        ROS_INFO_THROTTLE(10.0, "follower robot %d: at goal, stopped", robot_id_);
        break;
      case FollowerStatus::kNoPlan:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kPlanStale:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kPlanExpired:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kNoPose:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kPoseStale:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kPoseInvalid:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kEstop:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
    }
  }

  int robot_id_;
  control::TrajectoryFollower follower_;
  LiveSettings<mvpc_testbed::FollowerConfig, control::FollowerSettings> live_;
  ros::Publisher cmd_pub_, reference_pub_;
  ros::Subscriber pose_sub_, plan_sub_, estop_sub_;
  ros::Timer timer_;
  ros::Time last_tick_;
};

// Node name follower_<id> when robot_id is given on the command line, so that several
// followers started with rosrun in one namespace do not replace each other; launch files
// name it (robot_<id>/follower).
std::string nodeName(int argc, char** argv) {
  constexpr const char* kRobotIdArg = "_robot_id:=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], kRobotIdArg, std::strlen(kRobotIdArg)) == 0)
      return std::string("follower_") + (argv[i] + std::strlen(kRobotIdArg));
  return "follower";
}

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNode(argc, argv, nodeName(argc, argv),
                 [](ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
                   const mvpc::scenario::Scenario scenario = loadScenarioParam(private_nh);
                   const int id = loadRobotIdParam(private_nh, scenario);
                   return std::make_shared<FollowerNode>(nh, private_nh, scenario, id);
                 });
}
