// rostest checker of follower_node's live tuning (follower_reconfigure.test). It plays
// localiser and planner for one robot: a plan at a steady 0.1 m/s and poses at 30 Hz on the
// path exactly 5 cm behind its reference, so that with the along-track loop P only
// (follower_reconfigure.yaml: along/kp 1.5, ki 0, kd 0) every tracking cmd_vel has
//   v = s + kp e = 0.1 + kp * 0.05,
// 0.175 m/s at the loaded kp 1.5 and 0.125 m/s at kp 0.5 (below v_max = 1.2 x s_max 0.25).
// Changes go through the node's dynamic_reconfigure service, as dynparam sends them: only
// the parameters that change. Then:
//   1. the server reports the loaded values, not the .cfg defaults (kp 2, rate 50);
//   2. before along_kp := 0.5 every cmd_vel is 0.175; after it, each is 0.175 (computed
//      before the change, still in flight) or 0.125, and from the first 0.125 on all are;
//   3. along_kp := 3 together with cross_ki := 1e5 (the cross-track loop unstable: the
//      validator wants cross_ki < heading_kp x cross_kp = 2000) is rejected whole: the
//      reply holds the old values and cmd_vel stays 0.125, not 0.1 + 3 * 0.05 = 0.25;
//   4. along_kp := -1, outside the .cfg range, is clamped by the server to its bound 0
//      before the node sees it: v = s = 0.1.
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "harness_main.h"
#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/plan/robot_plan.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

using namespace mvpc;

namespace {

constexpr double kPoseRate = 30.0;  // Hz, as the camera localiser
constexpr double kSpeed = 0.1;      // m/s, the plan's steady speed
constexpr double kBehind = 0.05;    // m, poses this far behind the reference
constexpr double kStartU = 0.2;     // m along the path where the plan starts
constexpr double kLoadedKp = 1.5;   // follower_reconfigure.yaml
constexpr double kTunedKp = 0.5;
constexpr double kSpeedTolerance = 1e-3;  // m/s: the pose's projection onto the path

double predictedSpeed(double kp) { return kSpeed + kp * kBehind; }

struct Command {
  ros::Time receipt;
  double v = 0.0;
};

double cfgDouble(const dynamic_reconfigure::Config& config, const std::string& name) {
  for (const dynamic_reconfigure::DoubleParameter& p : config.doubles)
    if (p.name == name) return p.value;
  ADD_FAILURE() << "no parameter " << name << " in the reconfigure reply";
  return std::nan("");
}

class Harness {
 public:
  Harness() : private_nh_("~") {
    scenario_ = ros_adapters::loadScenarioParam(private_nh_);
    robot_id_ = ros_adapters::loadRobotIdParam(private_nh_, scenario_);
    ns_ = "/robot_" + std::to_string(robot_id_) + "/";
    pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>(ns_ + "pose", 10);
    plan_pub_ = nh_.advertise<mvpc_testbed::RobotPlan>(ns_ + "plan", 10, true);
    cmd_sub_ = nh_.subscribe(ns_ + "cmd_vel", 1000, &Harness::onCommand, this,
                             ros::TransportHints().tcpNoDelay());
    reconfigure_ =
        nh_.serviceClient<dynamic_reconfigure::Reconfigure>(ns_ + "follower/set_parameters");
  }
  ~Harness() { stopPoses(); }

  const std::string& ns() const { return ns_; }

  bool waitForFollower(double seconds) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < until) {
      if (pose_pub_.getNumSubscribers() > 0 && plan_pub_.getNumSubscribers() > 0 &&
          cmd_sub_.getNumPublishers() > 0 && reconfigure_.exists())
        return true;
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

  // The steady plan, in force from now, and poses kBehind behind its reference at 30 Hz
  // (stamped when sent) until stopPoses().
  void startTracking() {
    plan::RobotPlan plan;
    plan.robot_id = robot_id_;
    plan.step = 1;
    plan.dt = 1.0;
    plan.start_u = kStartU;
    plan.start_s = kSpeed;
    plan.speeds.assign(20, kSpeed);
    plan.links.assign(plan.speeds.size(), {});
    plan::integrate(robot().path, &plan);
    const ros::Time effective = ros::Time::now();
    plan_pub_.publish(ros_adapters::toMsg(plan, effective));
    posing_ = true;
    pose_thread_ = std::thread([this, plan, effective] {
      ros::Rate rate(kPoseRate);
      while (posing_ && ros::ok()) {
        const ros::Time stamp = ros::Time::now();
        double u = 0.0, s = 0.0;
        plan.stateAt((stamp - effective).toSec(), &u, &s);
        u -= kBehind;
        const Eigen::Vector2d p = robot().path.position(u);
        pose_pub_.publish(ros_adapters::toPoseMsg({p.x(), p.y(), robot().path.heading(u)}, stamp));
        rate.sleep();
      }
    });
  }

  void stopPoses() {
    posing_ = false;
    if (pose_thread_.joinable()) pose_thread_.join();
  }

  // Waits (bounded, so that a dead follower fails the test rather than hangs it) until
  // `count` commands have arrived after `after`, then returns every one after it.
  std::vector<Command> commandsAfter(const ros::Time& after, std::size_t count) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(10.0);
    std::vector<Command> out;
    while (ros::ok() && ros::WallTime::now() < until) {
      out.clear();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Command& c : commands_)
          if (c.receipt > after) out.push_back(c);
      }
      if (out.size() >= count) break;
      ros::WallDuration(0.02).sleep();
    }
    return out;
  }

  // One request with the given doubles (the others unchanged); the reply's config.
  dynamic_reconfigure::Config reconfigure(
      const std::vector<std::pair<std::string, double>>& doubles) {
    dynamic_reconfigure::Reconfigure srv;
    for (const auto& [name, value] : doubles) {
      dynamic_reconfigure::DoubleParameter p;
      p.name = name;
      p.value = value;
      srv.request.config.doubles.push_back(p);
    }
    EXPECT_TRUE(reconfigure_.call(srv)) << "reconfigure service call failed";
    return srv.response.config;
  }

 private:
  const scenario::Robot& robot() const { return scenario_.robot(robot_id_); }

  void onCommand(const geometry_msgs::Twist& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back({ros::Time::now(), msg.linear.x});
  }

  ros::NodeHandle nh_, private_nh_;
  scenario::Scenario scenario_;
  int robot_id_ = -1;
  std::string ns_;
  ros::Publisher pose_pub_, plan_pub_;
  ros::Subscriber cmd_sub_;
  ros::ServiceClient reconfigure_;
  std::atomic<bool> posing_{false};
  std::thread pose_thread_;
  std::mutex mutex_;
  std::vector<Command> commands_;
};

Harness* g_harness = nullptr;  // made in main, after ros::init
Harness& harness() { return *g_harness; }

// The tracking commands (v > 0) of `commands`, in order.
std::vector<double> trackingSpeeds(const std::vector<Command>& commands) {
  std::vector<double> v;
  for (const Command& c : commands)
    if (c.v > 0.0) v.push_back(c.v);
  return v;
}

TEST(FollowerReconfigure, ServerStartsFromTheLoadedSettings) {
  Harness& h = harness();
  ASSERT_TRUE(h.waitForFollower(30.0)) << "follower_node (or its reconfigure service) not up";
  const dynamic_reconfigure::Config current = h.reconfigure({});  // changes nothing
  EXPECT_EQ(cfgDouble(current, "along_kp"), kLoadedKp);
  EXPECT_EQ(cfgDouble(current, "along_ki"), 0.0);
  EXPECT_EQ(cfgDouble(current, "rate"), 40.0);
  EXPECT_EQ(cfgDouble(current, "cross_kp"), 100.0);  // unset in the yaml: the struct default
  double mirrored = 0.0;
  ASSERT_TRUE(ros::param::get(h.ns() + "follower/along_kp", mirrored));
  EXPECT_EQ(mirrored, kLoadedKp);
}

TEST(FollowerReconfigure, NewAlongGainChangesTheCommandToItsPrediction) {
  Harness& h = harness();
  ASSERT_TRUE(h.waitForFollower(30.0));
  const ros::Time start = ros::Time::now();
  h.startTracking();
  const std::vector<double> before = trackingSpeeds(h.commandsAfter(start, 40));
  ASSERT_GE(before.size(), 20u) << "the follower did not track";
  for (double v : before) EXPECT_NEAR(v, predictedSpeed(kLoadedKp), kSpeedTolerance);

  const dynamic_reconfigure::Config reply = h.reconfigure({{"along_kp", kTunedKp}});
  const ros::Time changed = ros::Time::now();
  EXPECT_EQ(cfgDouble(reply, "along_kp"), kTunedKp);
  const std::vector<double> after = trackingSpeeds(h.commandsAfter(changed, 40));
  std::size_t first_new = 0;
  while (first_new < after.size() &&
         std::abs(after[first_new] - predictedSpeed(kLoadedKp)) <= kSpeedTolerance)
    ++first_new;
  // Commands computed before the change may still be in flight, a few at most.
  EXPECT_LE(first_new, 5u) << "old-gain commands long after the change";
  ASSERT_GE(after.size() - first_new, 20u) << "too few commands at the new gain";
  for (std::size_t i = first_new; i < after.size(); ++i)
    EXPECT_NEAR(after[i], predictedSpeed(kTunedKp), kSpeedTolerance) << "command " << i;
}

TEST(FollowerReconfigure, ChangeTheValidatorRefusesIsRejectedWhole) {
  Harness& h = harness();
  const dynamic_reconfigure::Config reply = h.reconfigure({{"along_kp", 3.0}, {"cross_ki", 1e5}});
  const ros::Time rejected = ros::Time::now();
  EXPECT_EQ(cfgDouble(reply, "along_kp"), kTunedKp);
  EXPECT_EQ(cfgDouble(reply, "cross_ki"), 0.0);
  const std::vector<double> after = trackingSpeeds(h.commandsAfter(rejected, 30));
  ASSERT_GE(after.size(), 20u);
  for (double v : after) EXPECT_NEAR(v, predictedSpeed(kTunedKp), kSpeedTolerance);
}

TEST(FollowerReconfigure, ValueOutsideTheCfgRangeIsClampedToIt) {
  Harness& h = harness();
  const dynamic_reconfigure::Config reply = h.reconfigure({{"along_kp", -1.0}});
  const ros::Time changed = ros::Time::now();
  EXPECT_EQ(cfgDouble(reply, "along_kp"), 0.0);
  const std::vector<double> after = trackingSpeeds(h.commandsAfter(changed, 30));
  ASSERT_GE(after.size(), 20u);
  std::size_t first_new = 0;
  while (first_new < after.size() &&
         std::abs(after[first_new] - predictedSpeed(kTunedKp)) <= kSpeedTolerance)
    ++first_new;
  EXPECT_LE(first_new, 5u);
  for (std::size_t i = first_new; i < after.size(); ++i)
    EXPECT_NEAR(after[i], predictedSpeed(0.0), kSpeedTolerance) << "command " << i;
  h.stopPoses();
}

}  // namespace

int main(int argc, char** argv) {
  return runHarnessChecker(argc, argv, "follower_reconfigure_check", &g_harness);
}
