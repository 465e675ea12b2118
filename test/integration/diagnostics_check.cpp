// rostest checker of the diagnostics (diagnostics.test) on a running simulation:
//   1. once the run has started, one /diagnostics_agg message carries the groups /Robots,
//      /Planner, /Safety and /Simulation (nothing under /Other), every robot's follower,
//      planner and simulator statuses and every node's own, all at OK;
//   2. poses of robot ~robot stamped ~future_offset s ahead of the clock, injected on its
//      pose topic, raise WARN "in the future" in that robot's follower and planner
//      statuses and in the safety monitor's, while the other robots' stay OK;
//   3. poses stamped ~stale_offset s in the past raise WARN "old on arrival" in the same
//      follower and planner statuses.
// Each bad pose is a copy of the robot's latest real one (so only its stamp is wrong),
// sent every 0.5 s of wall time until the statuses show it (one would do: a bad stamp
// holds its WARN for 5 s); the wall-time limits only bound a failing wait.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "node_params.h"
#include "run_monitor.h"
#include "spin_until.h"

using namespace mvpc;
using diagnostic_msgs::DiagnosticStatus;

namespace {

// The latest /diagnostics_agg message, status name -> status.
std::map<std::string, DiagnosticStatus> latest;
long messages = 0;

void onDiagnostics(const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
  latest.clear();
  for (const DiagnosticStatus& s : m->status) latest[s.name] = s;
  ++messages;
}

std::string describe(const std::map<std::string, DiagnosticStatus>& statuses) {
  std::string text;
  for (const auto& [name, s] : statuses)
    text += "  [" + std::to_string(s.level) + "] " + name + ": " + s.message + "\n";
  return text;
}

bool hasLevel(const std::string& name, int level, const std::string& message_part) {
  const auto s = latest.find(name);
  return s != latest.end() && s->second.level == level &&
         s->second.message.find(message_part) != std::string::npos;
}

std::string follower(int id, const std::string& status) {
  return "/Robots/robot_" + std::to_string(id) + " follower: " + status;
}
std::string plannerPose(int id) {
  return "/Planner/planner: robot " + std::to_string(id) + " pose";
}

class Diagnostics : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    nh_ = new ros::NodeHandle;
    ros::NodeHandle pnh("~");
    scenario_ = new scenario::Scenario(ros_adapters::loadScenarioParam(pnh));
    robot_ = pnh.param("robot", 3);
    sub_ = new ros::Subscriber(nh_->subscribe("/diagnostics_agg", 10, &onDiagnostics));
  }

  // Sends copies of robot_'s latest real pose with its stamp moved `offset` s from the
  // clock, every 0.5 s, until `done`; false on the wall-time limit.
  template <typename Done>
  bool injectUntil(double offset, const Done& done) {
    const std::string topic = "/robot_" + std::to_string(robot_) + "/pose";
    geometry_msgs::PoseStamped real;
    bool have_real = false;
    ros::Subscriber poses = nh_->subscribe<geometry_msgs::PoseStamped>(
        topic, 10, [&](const geometry_msgs::PoseStampedConstPtr& m) {
          // Real poses are stamped within a frame of the clock; the injected ones are not.
          if (std::abs((m->header.stamp - ros::Time::now()).toSec()) < 0.1) {
            real = *m;
            have_real = true;
          }
        });
    ros::Publisher inject = nh_->advertise<geometry_msgs::PoseStamped>(topic, 1);
    ros::WallTime next_send;
    const long first_message = messages;
    return spinUntil(
        [&] {
          if (have_real && ros::WallTime::now() >= next_send) {
            geometry_msgs::PoseStamped bad = real;
            bad.header.stamp = ros::Time::now() + ros::Duration(offset);
            inject.publish(bad);
            next_send = ros::WallTime::now() + ros::WallDuration(0.5);
          }
          return messages > first_message && done();
        },
        40.0);
  }

  // Every robot but robot_ (whose poses were tampered with): its follower's stamps OK.
  static void expectOtherRobotsFollowersOk() {
    for (int id : scenario_->robotIds()) {
      if (id == robot_) continue;
      EXPECT_TRUE(hasLevel(follower(id, "pose stamps"), DiagnosticStatus::OK, ""))
          << "robot " << id << ": " << latest[follower(id, "pose stamps")].message;
    }
  }

  static ros::NodeHandle* nh_;
  static scenario::Scenario* scenario_;
  static ros::Subscriber* sub_;
  static int robot_;
};

ros::NodeHandle* Diagnostics::nh_ = nullptr;
scenario::Scenario* Diagnostics::scenario_ = nullptr;
ros::Subscriber* Diagnostics::sub_ = nullptr;
int Diagnostics::robot_ = 3;

TEST_F(Diagnostics, EveryGroupAndStatusIsOkOnceRunning) {
  // The names README "Diagnostics" documents, for the scenario's robots.
  std::set<std::string> expected = {"/Robots",
                                    "/Planner",
                                    "/Safety",
                                    "/Simulation",
                                    "/Planner/planner: round",
                                    "/Safety/safety_monitor: separation",
                                    "/Safety/safety_monitor: pose stamps",
                                    "/Simulation/sim: clock"};
  for (int id : scenario_->robotIds()) {
    for (const char* status : {"tracking", "watchdog", "pose stamps"})
      expected.insert(follower(id, status));
    expected.insert(plannerPose(id));
    expected.insert("/Simulation/sim: robot " + std::to_string(id) + " drive");
  }
  ros_adapters::RunMonitor monitor(*nh_, *scenario_, ros_adapters::RunMonitorSettings());
  ASSERT_TRUE(spinUntil([&] { return monitor.started(); }, 60.0)) << "the run did not start";
  const long since_start = messages;
  const bool all_ok = spinUntil(
      [&] {
        if (messages == since_start) return false;
        for (const std::string& name : expected)
          if (!hasLevel(name, DiagnosticStatus::OK, "")) return false;
        return true;
      },
      60.0);
  ASSERT_TRUE(all_ok) << "no /diagnostics_agg message with every expected status at OK; the "
                      << "latest:\n"
                      << describe(latest);
  for (const auto& [name, status] : latest)
    EXPECT_NE(name.rfind("/Other", 0), 0u) << name << " matched no group";
  std::printf("every one of %zu expected statuses at OK at epoch + %.1f s:\n%s", expected.size(),
              monitor.sinceEpoch(), describe(latest).c_str());
}

TEST_F(Diagnostics, FutureStampedPoseWarnsInItsRobotsStatuses) {
  const double offset = ros::NodeHandle("~").param("future_offset", 2.0);
  const std::string future = "in the future";
  const bool warned = injectUntil(offset, [&] {
    return hasLevel(follower(robot_, "pose stamps"), DiagnosticStatus::WARN, future) &&
           hasLevel(plannerPose(robot_), DiagnosticStatus::WARN, future) &&
           hasLevel("/Safety/safety_monitor: pose stamps", DiagnosticStatus::WARN,
                    "robot " + std::to_string(robot_) + " pose: stamp");
  });
  ASSERT_TRUE(warned) << "robot " << robot_ << "'s statuses did not warn; the latest:\n"
                      << describe(latest);
  expectOtherRobotsFollowersOk();
  for (int id : scenario_->robotIds()) {
    if (id == robot_) continue;
    EXPECT_EQ(latest[plannerPose(id)].message.find(future), std::string::npos)
        << "robot " << id << ": " << latest[plannerPose(id)].message;
  }
  std::printf("future stamps:\n  %s\n  %s\n",
              latest[follower(robot_, "pose stamps")].message.c_str(),
              latest[plannerPose(robot_)].message.c_str());
}

TEST_F(Diagnostics, StalePoseWarnsInItsRobotsStatuses) {
  const double offset = ros::NodeHandle("~").param("stale_offset", 1.0);
  const std::string late = "old on arrival";
  const bool warned = injectUntil(-offset, [&] {
    return hasLevel(follower(robot_, "pose stamps"), DiagnosticStatus::WARN, late) &&
           hasLevel(plannerPose(robot_), DiagnosticStatus::WARN, late);
  });
  ASSERT_TRUE(warned) << "robot " << robot_ << "'s statuses did not warn; the latest:\n"
                      << describe(latest);
  expectOtherRobotsFollowersOk();
  std::printf("stale stamps:\n  %s\n", latest[follower(robot_, "pose stamps")].message.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "diagnostics_check");
  return RUN_ALL_TESTS();
}
