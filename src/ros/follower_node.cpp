// follower_node: one robot's trajectory follower (control::TrajectoryFollower).
//   rosrun mvpc_testbed follower_node _robot_id:=3 _scenario_file:=FILE [settings...]
//   roslaunch mvpc_testbed follower.launch robot_id:=3 scenario:=FILE
// Topics are absolute, /robot_<id>/{pose, plan, cmd_vel, reference}, so the node works the
// same started in the root namespace or in robot_<id> (as the launch files do).
//
// A control tick runs on every valid pose as it arrives (lowest latency: pose -> cmd_vel
// in the callback) and on a ros::Timer at ~rate (sim time when use_sim_time) in between;
// a timer tick within half a period of the last tick is skipped; a one-shot timer ticks
// just after the watchdog deadline (plan expiry, pose timeout). Every tick publishes
// cmd_vel and, while a plan is in force, the desired pose as reference (stamped with the
// tick time). The rate, pose timeout and gains can be tuned live (live_settings.h,
// cfg/Follower.cfg). Anything but tracking publishes a zero cmd_vel; the reason is warned about,
// throttled. A rejected pose or plan message is warned about (throttled) and not used: a
// robot whose poses are all rejected stops when the last good one times out.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "live_settings.h"
#include "mvpc_testbed/FollowerConfig.h"
#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/health/level.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

constexpr double kWarnPeriod = 2.0;  // s between repeats of one warning

// Private parameters (defaults: FollowerSettings): limit_margin (v_max, w_max default to
// it times the robot's s_max, omega_max) and every field of followerSettingFields, checked
// by checkFollowerSettings (the validator live tuning runs too). Besides them only robot_id,
// scenario_file and the diagnostics' settings (FollowerDiagnosticsSettings) may be set: a
// misspelt gain is refused, not ignored.
const std::vector<std::string> kFollowerParams = {"robot_id",      "scenario_file",  "limit_margin",
                                                  "tracking_warn", "tracking_error", "heading_warn",
                                                  "heading_error"};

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
  refuseUnknownParams(
      nh, namesOf({settingNames(fields), kFollowerParams, kStampCheckParams, kDiagnosticsParams}),
      reconfigureParamNames<mvpc_testbed::FollowerConfig>());
  const double margin = loadBoundedParam(nh, "limit_margin", control::kLimitMargin, 1.0, 3.0);
  return loadSettingParams(nh, fields, control::followerSettingsFor(limits, margin),
                           followerCheck(limits));
}

// The diagnostics' thresholds (config/follower.yaml): peak tracking errors over a
// diagnostic period above *_warn are WARN, above *_error ERROR; the poses' stamp check.
struct FollowerDiagnosticsSettings {
  double tracking_warn = 0.05;             // m, along- or cross-track
  double tracking_error = 0.15;            // m
  double heading_warn = 0.3;               // rad
  double heading_error = 0.6;              // rad
  health::StampCheckSettings pose_stamps;  // latency_budget 0.2 s, future_tolerance 0.25 s
};

// Read with the follower's settings (refuseUnknownParams has checked the names). Throws
// ParameterError.
FollowerDiagnosticsSettings loadFollowerDiagnosticsSettings(const ros::NodeHandle& nh) {
  FollowerDiagnosticsSettings d;
  d.tracking_warn = loadBoundedParam(nh, "tracking_warn", d.tracking_warn, 1e-3, 10.0);
  d.tracking_error =
      loadBoundedParam(nh, "tracking_error", d.tracking_error, d.tracking_warn, 10.0);
  d.heading_warn = loadBoundedParam(nh, "heading_warn", d.heading_warn, 1e-3, M_PI);
  d.heading_error = loadBoundedParam(nh, "heading_error", d.heading_error, d.heading_warn, M_PI);
  d.pose_stamps = loadStampCheckSettings(nh, d.pose_stamps);
  return d;
}

class FollowerNode {
 public:
  FollowerNode(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
               const scenario::Scenario& scenario, int robot_id)
      : robot_id_(robot_id),
        follower_(scenario.robot(robot_id),
                  loadFollowerSettings(private_nh, scenario.robot(robot_id).limits)),
        diagnostics_settings_(loadFollowerDiagnosticsSettings(private_nh)),
        diagnostics_(nh),
        pose_stamps_("pose", diagnostics_settings_.pose_stamps, FutureStamps::kDrop),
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
    estop_sub_ =
        nh.subscribe("/estop", 1, &FollowerNode::onEstop, this, ros::TransportHints().tcpNoDelay());
    timer_ = nh.createTimer(ros::Duration(1.0 / s.rate), &FollowerNode::onTimer, this);
    watchdog_timer_ = nh.createTimer(ros::Duration(1.0), &FollowerNode::onWatchdogTimer, this,
                                     /*oneshot=*/true, /*autostart=*/false);
    setUpDiagnostics();
    ROS_INFO(
        "follower robot %d: %s at %.0f Hz, pose timeout %.3f s, v_max %.3f m/s, "
        "w_max %.3f rad/s",
        robot_id, (ns + "{pose,plan} -> cmd_vel, reference").c_str(), s.rate, s.pose_timeout,
        s.v_max, s.w_max);
  }

 private:
  void onPose(const geometry_msgs::PoseStamped& msg) {
    if (!pose_stamps_.accept(msg.header.stamp)) return;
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
    plan::ScheduledPlan scheduled;
    std::string error;
    if (!fromMsg(msg, &scheduled, &error) || !follower_.addPlan(scheduled, &error))
      ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: plan (step %ld) rejected: %s", robot_id_,
                        static_cast<long>(msg.step), error.c_str());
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

  void onWatchdogTimer(const ros::TimerEvent&) { tick(ros::Time::now()); }

  // A watchdog stop (plan expired or stale, pose stale) goes out just after its deadline
  // (the core stops on now > deadline), not at the next periodic tick: with pose ticks
  // in between, that can be up to 1.5 periods later.
  void armWatchdogTick(const ros::Time& now) {
    watchdog_timer_.stop();
    const double wait = follower_.watchdogDeadline() - now.toSec();
    if (!(wait > 0.0) || !std::isfinite(wait)) return;
    watchdog_timer_.setPeriod(ros::Duration(wait + 1e-6));
    watchdog_timer_.start();
  }

  void tick(const ros::Time& now) {
    last_tick_ = now;
    const control::FollowerOutput out = follower_.update(now.toSec());
    armWatchdogTick(now);
    geometry_msgs::Twist cmd;
    cmd.linear.x = out.v;
    cmd.angular.z = out.w;
    cmd_pub_.publish(cmd);
    if (out.has_reference) reference_pub_.publish(toPoseMsg(out.reference, now));
    warn(out.status);
    status_ = out.status;
    if (out.status == control::FollowerStatus::kTracking ||
        out.status == control::FollowerStatus::kAtGoal) {
      along_peak_.add(out.along_error);
      cross_peak_.add(out.cross_error);
      heading_peak_.add(out.heading_error);
    }
  }

  // Statuses "tracking" (peak errors since the last report), "watchdog" (the latest
  // tick's state: stopped by a watchdog is ERROR, the emergency stop WARN) and "pose
  // stamps".
  void setUpDiagnostics() {
    diagnostic_updater::Updater& u = diagnostics_.updater();
    u.add("tracking", [this](DiagnosticStatusWrapper& status) {
      const FollowerDiagnosticsSettings& d = diagnostics_settings_;
      const auto along = along_peak_.take(), cross = cross_peak_.take(),
                 heading = heading_peak_.take();
      if (!along) {
        summarise(status, health::Level::kOk, "not tracking (see watchdog)");
        return;
      }
      const health::Level level = health::worst(
          health::worst(health::levelAbove(*along, d.tracking_warn, d.tracking_error),
                        health::levelAbove(*cross, d.tracking_warn, d.tracking_error)),
          health::levelAbove(*heading, d.heading_warn, d.heading_error));
      summarisef(status, level, "peak errors: along %.3f m, cross %.3f m, heading %.3f rad", *along,
                 *cross, *heading);
      status.addf("along-track error peak (m)", "%.4f", *along);
      status.addf("cross-track error peak (m)", "%.4f", *cross);
      status.addf("heading error peak (rad)", "%.4f", *heading);
      status.addf("warn above (m, rad)", "%.3f, %.3f", d.tracking_warn, d.heading_warn);
      status.addf("error above (m, rad)", "%.3f, %.3f", d.tracking_error, d.heading_error);
    });
    u.add("watchdog", [this](DiagnosticStatusWrapper& status) {
      using control::FollowerStatus;
      const std::string state = control::toString(status_);
      switch (status_) {
        case FollowerStatus::kTracking:
        case FollowerStatus::kAtGoal:
        case FollowerStatus::kNoPlan:  // before the run starts
          summarise(status, health::Level::kOk, state);
          break;
        case FollowerStatus::kEstop:
          summarise(status, health::Level::kWarn, state + ": holding at zero");
          break;
        default:
          summarise(status, health::Level::kError, "stopped: " + state);
      }
      status.add("state", state);
      status.addf("pose timeout (s)", "%.3f", follower_.settings().pose_timeout);
    });
    u.add("pose stamps", [this](DiagnosticStatusWrapper& status) {
      summarise(status, health::Level::kOk, "stamps ok");
      pose_stamps_.report(status);
    });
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
      case FollowerStatus::kOffPath:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
      case FollowerStatus::kEstop:
        ROS_WARN_THROTTLE(kWarnPeriod, "follower robot %d: %s: stopped", robot_id_, why);
        break;
    }
  }

  int robot_id_;
  control::TrajectoryFollower follower_;
  const FollowerDiagnosticsSettings diagnostics_settings_;
  NodeDiagnostics diagnostics_;
  StampMonitor pose_stamps_;
  control::FollowerStatus status_ = control::FollowerStatus::kNoPlan;  // of the latest tick
  health::WindowPeak along_peak_, cross_peak_, heading_peak_;
  LiveSettings<mvpc_testbed::FollowerConfig, control::FollowerSettings> live_;
  ros::Publisher cmd_pub_, reference_pub_;
  ros::Subscriber pose_sub_, plan_sub_, estop_sub_;
  ros::Timer timer_;
  ros::Timer watchdog_timer_;  // one-shot, at the watchdog deadline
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
