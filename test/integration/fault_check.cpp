// rostest checker of a fault on a running simulation (estop.test, fault_tag_hidden.test).
// At ~fault_at s after the epoch the fault starts, for ~hold s:
//   estop       /estop (latched std_msgs/Bool) engaged for every robot;
//   tag_hidden  robot ~robot's tag hidden from the cameras (its pose goes stale);
//   blocked     robot ~robot commanded but not moving (wheels slip): nothing stops, and
//               only the safety of the others and the completion are asserted.
// From ground truth and the followers' commands, for every affected robot:
//   - cmd_vel exactly zero within one control period of /estop, or within the pose
//     timeout plus one control period of the robot's last pose (plus the sim clock's
//     5 ms resolution, with which the test measures), and zero while the fault lasts;
//   - the true speed under 1 cm/s from the braking time from s_max at the robot's
//     deceleration limit plus 0.2 s after that;
// then the fault clears and the run completes: every robot at its goal, and over the
// whole run no pair closer than d_safe - ~safety_tolerance.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <cstdio>

#include "node_params.h"
#include "run_monitor.h"

using namespace mvpc;

namespace {

struct Command {
  double t = 0.0;  // sim s it was received
  double v = 0.0, w = 0.0;
};

// Spins until `done` or `wall_limit` s of wall time; false on the time limit.
template <typename Done>
bool spinUntil(const Done& done, double wall_limit) {
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && !done()) {
    ros::spinOnce();
    ros::WallDuration(0.002).sleep();
    if ((ros::WallTime::now() - start).toSec() > wall_limit) return false;
  }
  return ros::ok();
}

TEST(Fault, AffectedRobotsStopAndTheRunCompletesOnceItClears) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const std::string fault = pnh.param<std::string>("fault", "estop");
  ASSERT_TRUE(fault == "estop" || fault == "tag_hidden" || fault == "blocked") << fault;
  const int faulty = pnh.param("robot", sc.robots.front().id);
  const double fault_at = pnh.param("fault_at", 8.0);
  const double hold = pnh.param("hold", 4.0);
  const double control_period = 1.0 / pnh.param("follower_rate", 50.0);
  const double pose_timeout = pnh.param("pose_timeout", 0.25);
  const double clock_resolution = 0.005;  // s, sim_node's /clock period
  const double safety_tolerance = pnh.param("safety_tolerance", 0.05);
  ros_adapters::RunMonitor monitor(nh, sc, ros_adapters::RunMonitorSettings());

  std::map<int, std::vector<Command>> commands;
  std::map<int, eval::PositionTrack> truth;
  std::map<int, double> last_pose;  // sim s of each robot's latest measured pose
  std::vector<ros::Subscriber> subs;
  for (const scenario::Robot& r : sc.robots) {
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    subs.push_back(nh.subscribe<geometry_msgs::Twist>(
        ns + "cmd_vel", 100, [&commands, id = r.id](const geometry_msgs::TwistConstPtr& m) {
          commands[id].push_back({ros::Time::now().toSec(), m->linear.x, m->angular.z});
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "pose", 100, [&last_pose, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          last_pose[id] = m->header.stamp.toSec();
        }));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "ground_truth", 100, [&truth, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          truth[id].add(m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y});
        }));
  }
  // The fault's switch: latched /estop, or the simulator's tag cover or brake for one robot.
  const std::string topic = fault == "estop" ? "/estop"
                            : "/robot_" + std::to_string(faulty) +
                                  (fault == "blocked" ? "/sim/blocked" : "/sim/tag_hidden");
  ros::Publisher fault_switch = nh.advertise<std_msgs::Bool>(topic, 1, true);

  ASSERT_TRUE(spinUntil([&] { return monitor.started() && monitor.sinceEpoch() >= fault_at; }, 60.0));
  std_msgs::Bool on;
  on.data = true;
  const double t_fault = ros::Time::now().toSec();
  fault_switch.publish(on);
  ASSERT_TRUE(spinUntil([&] { return ros::Time::now().toSec() >= t_fault + hold; }, 3 * hold));

  for (const scenario::Robot& r : sc.robots) {
    if (fault == "blocked" || (fault != "estop" && r.id != faulty)) continue;
    // From when the robot had to stop: the stop itself, or its last pose.
    const double since = fault == "estop" ? t_fault : last_pose.at(r.id);
    const double allowed = fault == "estop" ? control_period
                                            : pose_timeout + control_period + clock_resolution;
    ASSERT_LT(since, t_fault + hold) << "robot " << r.id << ": poses kept coming";
    const auto& cmds = commands[r.id];
    const auto first_zero = std::find_if(cmds.begin(), cmds.end(), [&](const Command& c) {
      return c.t >= since && c.v == 0.0 && c.w == 0.0;
    });
    ASSERT_NE(first_zero, cmds.end()) << "robot " << r.id << ": no zero command";
    std::printf("robot %d (%s): first zero cmd_vel %.4f s after %s (allowed %.4f s)\n", r.id,
                fault.c_str(), first_zero->t - since,
                fault == "estop" ? "/estop" : "its last pose", allowed);
    EXPECT_LE(first_zero->t - since, allowed) << "robot " << r.id;
    for (auto c = first_zero; c != cmds.end() && c->t <= t_fault + hold; ++c)
      EXPECT_TRUE(c->v == 0.0 && c->w == 0.0) << "robot " << r.id << " commanded at " << c->t;
    const double speed_deadline = first_zero->t + r.limits.s_max / -r.limits.a_min + 0.2;
    // True speed over 0.1 s windows from the deadline to the end of the hold.
    const eval::PositionTrack& track = truth.at(r.id);
    for (double t = speed_deadline; t + 0.1 <= std::min(t_fault + hold, track.back()); t += 0.05) {
      const double speed = (track.at(t + 0.1) - track.at(t)).norm() / 0.1;
      EXPECT_LT(speed, 0.01) << "robot " << r.id << " at fault + " << t - t_fault << " s";
    }
  }

  std_msgs::Bool off;
  off.data = false;
  fault_switch.publish(off);
  ASSERT_TRUE(spinUntil([&] { return monitor.allArrived(); }, 120.0))
      << monitor.arrivedCount() << " of " << sc.robots.size() << " robots arrived after the fault";
  const ros_adapters::RunSummary summary = monitor.summarise();
  std::printf("after the fault: every robot at its goal %.1f s after the epoch; min distance %.4f m\n",
              summary.sim_seconds, summary.audit.min_pair_distance);
  EXPECT_GE(summary.audit.min_pair_distance, sc.planner.d_safe - safety_tolerance);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fault_check");
  return RUN_ALL_TESTS();
}
