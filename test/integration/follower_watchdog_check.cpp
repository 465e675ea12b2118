// rostest checker of follower_node's watchdogs (follower_watchdog.test), in wall time. It
// plays localiser and planner for one robot: poses at 30 Hz exactly on the reference of a
// plan it publishes, so the follower tracks (non-zero cmd_vel). Then:
//   1. poses stop: the first zero cmd_vel arrives no later than pose_timeout + 2 / rate
//      after the last pose's stamp, and every later one is zero;
//   2. poses resume with a short plan ending at rest: after the plan's end (not replaced),
//      every cmd_vel is exactly zero while fresh poses keep arriving.
// It also measures, not asserts, the latency from publishing a pose to receiving the
// cmd_vel the follower computed from it over loopback (median and p99 in the log).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <chrono>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include "harness_main.h"
#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/eval/statistics.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

using namespace mvpc;
using SteadyClock = std::chrono::steady_clock;

namespace {

constexpr double kPoseRate = 30.0;  // Hz, as the camera localiser

struct Command {
  ros::Time receipt;
  SteadyClock::time_point steady_receipt;
  double v = 0.0, w = 0.0;
  bool zero() const { return v == 0.0 && w == 0.0; }
};

class Harness {
 public:
  Harness() : private_nh_("~") {
    scenario_ = ros_adapters::loadScenarioParam(private_nh_);
    robot_id_ = ros_adapters::loadRobotIdParam(private_nh_, scenario_);
    const std::string ns = "/robot_" + std::to_string(robot_id_) + "/";
    // The follower's own settings (launch/follower.launch loads config/follower.yaml).
    const control::FollowerSettings defaults;
    nh_.param(ns + "follower/pose_timeout", pose_timeout_, defaults.pose_timeout);
    nh_.param(ns + "follower/rate", rate_, defaults.rate);
    pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(ns + "pose", 10);
    plan_pub_ = nh_.advertise<mvpc_testbed::RobotPlan>(ns + "plan", 10, true);
    cmd_sub_ = nh_.subscribe(ns + "cmd_vel", 1000, &Harness::onCommand, this,
                             ros::TransportHints().tcpNoDelay());
  }

  const scenario::Robot& robot() const { return scenario_.robot(robot_id_); }
  double poseTimeout() const { return pose_timeout_; }
  double rate() const { return rate_; }

  bool waitForFollower(double seconds) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < until) {
      if (pose_pub_.getNumSubscribers() > 0 && plan_pub_.getNumSubscribers() > 0 &&
          cmd_sub_.getNumPublishers() > 0)
        return true;
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

  // A plan from rest at u0 for this robot, taking effect at `effective`.
  plan::RobotPlan publishPlan(double u0, const std::vector<double>& speeds, double dt,
                              const ros::Time& effective) {
    plan::RobotPlan plan;
    plan.robot_id = robot_id_;
    plan.step = ++step_;
    plan.dt = dt;
    plan.start_u = u0;
    plan.start_s = 0.0;
    plan.speeds = speeds;
    plan.links.assign(speeds.size(), {});
    plan::integrate(robot().path, &plan);
    plan_pub_.publish(ros_adapters::toMsg(plan, effective));
    return plan;
  }

  // Poses at 30 Hz on the plan's reference (perfect tracking; before the plan takes
  // effect, at its start) until `until`. Returns the last pose's stamp.
  ros::Time publishPoses(const plan::RobotPlan& plan, const ros::Time& effective,
                         const ros::Time& until) {
    ros::Rate rate(kPoseRate);
    ros::Time last_stamp;
    for (ros::Time stamp = ros::Time::now(); ros::ok() && stamp < until; stamp = ros::Time::now()) {
      double u = plan.start_u, s = 0.0;
      plan.stateAt((stamp - effective).toSec(), &u, &s);
      const Eigen::Vector2d p = robot().path.position(u);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        pose_sent_.push_back(SteadyClock::now());
      }
      pose_pub_.publish(ros_adapters::toPoseMsg({p.x(), p.y(), robot().path.heading(u)}, stamp));
      last_stamp = stamp;
      rate.sleep();
    }
    return last_stamp;
  }

  std::vector<Command> commandsAfter(const ros::Time& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Command> out;
    for (const Command& c : commands_)
      if (c.receipt > t) out.push_back(c);
    return out;
  }

  // Pose publish -> first cmd_vel received after it (and before the next pose), ms.
  std::vector<double> latenciesMs() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> ms;
    std::size_t c = 0;
    for (std::size_t i = 0; i < pose_sent_.size(); ++i) {
      while (c < commands_.size() && commands_[c].steady_receipt <= pose_sent_[i]) ++c;
      if (c == commands_.size()) break;
      if (i + 1 < pose_sent_.size() && commands_[c].steady_receipt > pose_sent_[i + 1]) continue;
      ms.push_back(
          std::chrono::duration<double, std::milli>(commands_[c].steady_receipt - pose_sent_[i])
              .count());
    }
    return ms;
  }

 private:
  void onCommand(const geometry_msgs::Twist& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back({ros::Time::now(), SteadyClock::now(), msg.linear.x, msg.angular.z});
  }

  ros::NodeHandle nh_, private_nh_;
  scenario::Scenario scenario_;
  int robot_id_ = -1;
  double pose_timeout_ = 0.0, rate_ = 0.0;
  long step_ = 0;
  ros::Publisher pose_pub_, plan_pub_;
  ros::Subscriber cmd_sub_;
  std::mutex mutex_;
  std::vector<Command> commands_;
  std::vector<SteadyClock::time_point> pose_sent_;
};

Harness* g_harness = nullptr;  // made in main, after ros::init
Harness& harness() { return *g_harness; }

// Tracks a moving plan, then the poses stop.
TEST(FollowerWatchdog, StopsWithinTwoPeriodsOfAStalePose) {
  Harness& h = harness();
  ASSERT_TRUE(h.waitForFollower(30.0)) << "follower_node not connected";
  const ros::Time effective = ros::Time::now() + ros::Duration(0.3);
  // From rest at the start, up at 0.1 m/s^2 to 0.2 m/s, back to rest by the 10th step.
  const plan::RobotPlan plan =
      h.publishPlan(0.0, {0.1, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.1, 0.0}, 1.0, effective);
  const ros::Time last_pose = h.publishPoses(plan, effective, effective + ros::Duration(2.0));

  int moving = 0;
  for (const Command& c : h.commandsAfter(effective + ros::Duration(1.0)))
    if (c.receipt <= last_pose && c.v > 0.05) ++moving;
  EXPECT_GT(moving, 10) << "the follower did not track the plan (no cmd_vel with v > 0.05)";

  const double bound = h.poseTimeout() + 2.0 / h.rate();
  ros::WallDuration(bound + 0.5).sleep();
  const std::vector<Command> after = h.commandsAfter(last_pose);
  std::size_t first_zero = 0;
  while (first_zero < after.size() && !after[first_zero].zero()) ++first_zero;
  ASSERT_LT(first_zero, after.size()) << "no zero cmd_vel after the pose went stale";
  const double delay = (after[first_zero].receipt - last_pose).toSec();
  ROS_INFO(
      "first zero cmd_vel %.1f ms after the last pose's stamp (timeout %.0f ms, bound "
      "%.0f ms); %zu non-zero before it",
      1e3 * delay, 1e3 * h.poseTimeout(), 1e3 * bound, first_zero);
  EXPECT_LE(delay, bound);
  EXPECT_GT(first_zero, 0u) << "stopped before the pose was stale";
  std::size_t later = 0;
  for (std::size_t i = first_zero; i < after.size(); ++i, ++later)
    EXPECT_TRUE(after[i].zero()) << "non-zero cmd_vel " << after[i].v << ", " << after[i].w
                                 << " after the stop";
  EXPECT_GT(later, static_cast<std::size_t>(0.5 * h.rate() * 0.5));  // the timer keeps on
}

// A short plan from rest to rest, not replaced; fresh poses at its end point go on.
TEST(FollowerWatchdog, HoldsTheRobotAtRestAfterItsPlanEnds) {
  Harness& h = harness();
  ASSERT_TRUE(h.waitForFollower(30.0)) << "follower_node not connected";
  const ros::Time effective = ros::Time::now() + ros::Duration(0.3);
  const double dt = 0.5;
  const plan::RobotPlan plan = h.publishPlan(1.0, {0.1, 0.1, 0.0}, dt, effective);
  const ros::Time end = effective + ros::Duration(plan.horizon() * dt);
  h.publishPoses(plan, effective, end + ros::Duration(2.0));

  int moving = 0, at_rest = 0;
  // cmd_vel computed just before the end may still be in flight: 20 ms of grace.
  const ros::Time settled = end + ros::Duration(0.02);
  for (const Command& c : h.commandsAfter(effective + ros::Duration(0.1))) {
    if (c.receipt < end - ros::Duration(0.6) && c.v > 0.05) ++moving;
    if (c.receipt > settled) {
      ++at_rest;
      EXPECT_TRUE(c.zero()) << "cmd_vel " << c.v << ", " << c.w << " at "
                            << (c.receipt - end).toSec() << " s after the plan's end";
    }
  }
  EXPECT_GT(moving, 5) << "the follower did not drive the plan";
  // Ticks go on at the pose rate and the timer in between: >= rate per second.
  EXPECT_GE(at_rest, static_cast<int>(0.8 * 1.9 * h.rate()));
}

// Measured, not asserted: every pose published by the tests above to the first cmd_vel
// received after it (the follower ticks in its pose callback; its timer skips ticks within
// half a period of one, so the next command after a pose is the pose's own).
TEST(FollowerWatchdog, ReportsPoseToCommandLatency) {
  const std::vector<double> ms = harness().latenciesMs();
  ASSERT_FALSE(ms.empty());
  ROS_INFO(
      "pose -> cmd_vel over loopback: median %.3f ms, p99 %.3f ms, max %.3f ms "
      "(%zu poses)",
      eval::percentile(ms, 0.5), eval::percentile(ms, 0.99), eval::percentile(ms, 1.0), ms.size());
  RecordProperty("latency_median_ms", std::to_string(eval::percentile(ms, 0.5)));
  RecordProperty("latency_p99_ms", std::to_string(eval::percentile(ms, 0.99)));
  RecordProperty("latency_max_ms", std::to_string(eval::percentile(ms, 1.0)));
  RecordProperty("latency_samples", std::to_string(ms.size()));
}

}  // namespace

int main(int argc, char** argv) {
  return runHarnessChecker(argc, argv, "follower_watchdog_check", &g_harness);
}
