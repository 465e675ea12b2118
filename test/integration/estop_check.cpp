// rostest checker (estop.test): the emergency stop on a running simulation. At
// ~estop_at s after the epoch /estop (latched std_msgs/Bool) is engaged; from ground
// truth and the followers' commands:
//   - every follower's cmd_vel is exactly zero within one control period of it, and stays
//     zero while it is engaged;
//   - every robot's true speed is under 1 cm/s within the braking time from s_max at the
//     robot's deceleration limit plus 0.2 s;
// after ~hold s it is released and the run completes: every robot at its goal, no pair
// closer than d_safe - ~safety_tolerance.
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

TEST(Estop, StopsEveryRobotAtOnceAndTheRunCompletesAfterRelease) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const double estop_at = pnh.param("estop_at", 8.0);
  const double hold = pnh.param("hold", 4.0);
  const double control_period = 1.0 / pnh.param("follower_rate", 50.0);
  const double safety_tolerance = pnh.param("safety_tolerance", 0.05);
  ros_adapters::RunMonitor monitor(nh, sc, ros_adapters::RunMonitorSettings());

  std::map<int, std::vector<Command>> commands;
  std::map<int, eval::PositionTrack> truth;
  std::vector<ros::Subscriber> subs;
  double braking = 0.0;  // s, the longest braking time of any robot from s_max
  for (const scenario::Robot& r : sc.robots) {
    braking = std::max(braking, r.limits.s_max / -r.limits.a_min);
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    subs.push_back(nh.subscribe<geometry_msgs::Twist>(
        ns + "cmd_vel", 100, [&commands, id = r.id](const geometry_msgs::TwistConstPtr& m) {
          commands[id].push_back({ros::Time::now().toSec(), m->linear.x, m->angular.z});
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "ground_truth", 100, [&truth, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          truth[id].add(m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y});
        }));
  }
  ros::Publisher estop = nh.advertise<std_msgs::Bool>("/estop", 1, true);

  ASSERT_TRUE(spinUntil([&] { return monitor.started() && monitor.sinceEpoch() >= estop_at; }, 60.0));
  std_msgs::Bool engage;
  engage.data = true;
  const double t_stop = ros::Time::now().toSec();
  estop.publish(engage);
  const double speed_deadline = t_stop + braking + 0.2;
  ASSERT_TRUE(spinUntil([&] { return ros::Time::now().toSec() >= t_stop + hold; }, 3 * hold));

  for (const scenario::Robot& r : sc.robots) {
    const auto& cmds = commands[r.id];
    const auto first_zero = std::find_if(cmds.begin(), cmds.end(), [&](const Command& c) {
      return c.t >= t_stop && c.v == 0.0 && c.w == 0.0;
    });
    ASSERT_NE(first_zero, cmds.end()) << "robot " << r.id << ": no zero command after /estop";
    std::printf("robot %d: first zero cmd_vel %.4f s after /estop\n", r.id, first_zero->t - t_stop);
    EXPECT_LE(first_zero->t - t_stop, control_period) << "robot " << r.id;
    for (auto c = first_zero; c != cmds.end() && c->t <= t_stop + hold; ++c)
      EXPECT_TRUE(c->v == 0.0 && c->w == 0.0) << "robot " << r.id << " commanded at " << c->t;
    // True speed over 0.1 s windows from the deadline to the end of the hold.
    const eval::PositionTrack& track = truth.at(r.id);
    for (double t = speed_deadline; t + 0.1 <= std::min(t_stop + hold, track.back()); t += 0.05) {
      const double speed = (track.at(t + 0.1) - track.at(t)).norm() / 0.1;
      EXPECT_LT(speed, 0.01) << "robot " << r.id << " at /estop + " << t - t_stop << " s";
    }
  }

  std_msgs::Bool release;
  release.data = false;
  estop.publish(release);
  ASSERT_TRUE(spinUntil([&] { return monitor.allArrived(); }, 120.0))
      << monitor.arrivedCount() << " of " << sc.robots.size() << " robots arrived after release";
  const ros_adapters::RunSummary summary = monitor.summarise();
  std::printf("after release: every robot at its goal %.1f s after the epoch; min distance %.4f m\n",
              summary.sim_seconds, summary.audit.min_pair_distance);
  EXPECT_GE(summary.audit.min_pair_distance, sc.planner.d_safe - safety_tolerance);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "estop_check");
  return RUN_ALL_TESTS();
}
