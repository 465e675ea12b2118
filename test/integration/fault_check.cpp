// rostest checker of a fault on a running simulation (estop.test, fault_*.test).
// At ~fault_at s after the epoch the fault starts, for ~hold s:
//   estop           /estop (latched std_msgs/Bool) engaged for every robot;
//   tag_hidden      robot ~robot's tag hidden from the cameras (its pose goes stale);
//   tag_lost        the same, for good (~hold is then only how long its stop is watched):
//                   the robot drops out ~drop_timeout s after its last pose (drop_*.test);
//   camera_dropped  camera ~camera's frames dropped (every robot it sees goes stale);
//   planner_killed  the planner node ~planner_node killed with SIGKILL (roslaunch respawns
//                   it): the plans expire; the fault lasts until its first new plans take
//                   effect, not ~hold; ~planner_robot (distributed: the one robot that node
//                   plans for; 0, the default: every robot, centralised);
//   blocked         robot ~robot commanded but not moving (wheels slip);
//   links_degraded  latency and loss on every plan and cmd_vel link (the link relays);
//   plans_late      distributed: the links that carry one robot's plans to the other
//                   planners delayed past their wait (the link relays' ~degrade), so the
//                   robots after it in the order publish their shifted plans (4.18);
//                   for these three nothing stops, and only the safety and the completion
//                   are asserted, and for plans_late also that shifted plans were published
//                   while the fault held and that over the whole run every robot had
//                   n_conn others within eta_d + ~connectivity_tolerance at every step
//                   instant (ground truth): the links in force bind both their ends.
// From ground truth and the followers' commands, for every affected robot:
//   - cmd_vel exactly zero within one control period of /estop, within the pose timeout
//     plus one control period of the robot's last pose, or within one control period of
//     its last plan's expiry (plus the sim clock's 5 ms resolution, with which the test
//     measures), and zero from then until the fault ends;
//   - the true speed under 1 cm/s from the braking time from s_max at the robot's
//     deceleration limit plus 0.2 s after that;
// then the fault clears and the run completes: every robot at its goal, and over the
// whole run no pair closer than d_safe - ~safety_tolerance.
// tag_lost: the fault does not clear; the robot left the fleet at its last pose + the
// planner's drop_timeout (t_drop), and from t_drop + 2 dt (the plans made without it in
// force) no other robot comes closer to its last measured pose than d_safe + its growth,
// s_max x the planner's pose_timeout + s_max^2 / (2 |a_min|), less ~safety_tolerance.
// With ~stranded (a robot id) the drop leaves that robot with no neighbour: its plans say
// "stranded", it is still (true speed under 1 cm/s over 1 s windows: it rests on a plan,
// not at its goal) from its braking time after the first such plan to the end, and it
// leaves the fleet too; every other robot reaches its goal. Without it, every other robot
// reaches its goal and the connectivity audit, counting only the robots still in the
// fleet, finds no shortfall.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/network.h>
#include <signal.h>
#include <std_msgs/Bool.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

#include "mvpc_testbed/RobotPlan.h"
#include "node_params.h"
#include "run_monitor.h"
#include "spin_until.h"

using namespace mvpc;

namespace {

struct Command {
  double t = 0.0;  // sim s it was received
  double v = 0.0, w = 0.0;
};

// The process id of a running node, from its XML-RPC server (0: not found).
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return 0;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return 0;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.size() < 3) return 0;
  return static_cast<int>(pid_result[2]);
}

// True speed of `track` under 1 cm/s over `window` s windows (every 0.05 s) from `from` to
// `to`; the windows.
int expectStill(const eval::PositionTrack& track, double from, double to, int id,
                double window = 0.1) {
  int windows = 0;
  for (double t = from; t + window <= std::min(to, track.back()); t += 0.05, ++windows) {
    const double speed = (track.at(t + window) - track.at(t)).norm() / window;
    EXPECT_LT(speed, 0.01) << "robot " << id << " at " << t << " s";
  }
  return windows;
}

// tag_lost: robot `faulty` dropped out (and, with `stranded`, left that robot alone);
// the others keep d_safe from its grown disc and reach their goals (header).
void expectDropOut(const scenario::Scenario& sc, int faulty, int stranded,
                   ros_adapters::RunMonitor* monitor, std::map<int, eval::PositionTrack>* truth,
                   const std::map<int, double>& last_pose,
                   const std::map<int, Eigen::Vector2d>& last_seen,
                   const std::map<int, double>& stranded_from, double drop_timeout,
                   double planner_pose_timeout, double safety_tolerance) {
  const double t_drop = last_pose.at(faulty) + drop_timeout;
  const double t_effect = t_drop + 2.0 * sc.planner.dt;
  monitor->leaves(faulty, t_drop);
  if (stranded != 0) {
    ASSERT_TRUE(spinUntil([&] { return stranded_from.count(stranded) > 0; }, 30.0))
        << "robot " << stranded << ": no stranded plan after robot " << faulty << " dropped out";
    monitor->leaves(stranded, t_drop);
  }
  ASSERT_TRUE(spinUntil([&] { return monitor->allArrived(); }, 120.0))
      << monitor->arrivedCount() << " robots arrived after robot " << faulty << " dropped out";
  const ros_adapters::RunSummary summary = monitor->summarise();
  std::printf("after the drop of robot %d (t0 + %.2f s):\n%s", faulty,
              t_drop - (ros::Time::now().toSec() - monitor->sinceEpoch()), summary.table.c_str());
  EXPECT_GE(summary.audit.min_pair_distance, sc.planner.d_safe - safety_tolerance);
  // The grown disc, worked out here from the scenario's limits (planner/drop_out.h).
  const scenario::Limits& l = sc.robot(faulty).limits;
  const double radius =
      sc.planner.d_safe + l.s_max * planner_pose_timeout + l.s_max * l.s_max / (2.0 * -l.a_min);
  const Eigen::Vector2d& at = last_seen.at(faulty);
  for (const scenario::Robot& r : sc.robots) {
    if (r.id == faulty) continue;
    const eval::PositionTrack& track = truth->at(r.id);
    double closest = std::numeric_limits<double>::infinity();
    for (double t = t_effect; t <= track.back(); t += 0.01)
      closest = std::min(closest, (track.at(t) - at).norm());
    std::printf("robot %d: closest to robot %d's last pose %.4f m (disc radius %.4f m)\n", r.id,
                faulty, closest, radius);
    EXPECT_GE(closest, radius - safety_tolerance) << "robot " << r.id;
  }
  if (stranded != 0) {
    const double from = stranded_from.at(stranded) +
                        sc.robot(stranded).limits.s_max / -sc.robot(stranded).limits.a_min + 0.2;
    const eval::PositionTrack& track = truth->at(stranded);
    std::printf("robot %d stranded from t0 + %.2f s\n", stranded,
                stranded_from.at(stranded) - (ros::Time::now().toSec() - monitor->sinceEpoch()));
    // Over 1 s windows, as an arrival is judged: resting on a plan away from its goal, the
    // follower still corrects the along-track error of noisy poses by millimetres.
    EXPECT_GT(expectStill(track, from, track.back(), stranded, 1.0), 0)
        << "robot " << stranded << ": not watched after its braking time";
  } else {
    EXPECT_EQ(summary.audit.connectivity_violations, 0)
        << "(robot, step instant) pairs of the robots in the fleet with fewer than n_conn "
        << sc.planner.n_conn << " others within eta_d";
  }
}

TEST(Fault, AffectedRobotsStopAndTheRunCompletesOnceItClears) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const std::string fault = pnh.param<std::string>("fault", "estop");
  const std::set<std::string> kFaults = {"estop",      "tag_hidden",     "camera_dropped",
                                         "blocked",    "planner_killed", "links_degraded",
                                         "plans_late", "tag_lost"};
  ASSERT_TRUE(kFaults.count(fault)) << fault;
  const int faulty = pnh.param("robot", sc.robots.front().id);
  const double fault_at = pnh.param("fault_at", 8.0);
  const double hold = pnh.param("hold", 4.0);
  const double control_period = 1.0 / pnh.param("follower_rate", 50.0);
  const double pose_timeout = pnh.param("pose_timeout", 0.25);
  const bool lost = fault == "tag_lost";
  const int stranded = pnh.param("stranded", 0);
  const double clock_resolution = 0.005;  // s, sim_node's /clock period
  const double safety_tolerance = pnh.param("safety_tolerance", 0.05);
  const std::string planner_node = pnh.param<std::string>("planner_node", "/planner");
  const int planner_robot = pnh.param("planner_robot", 0);
  // The robots a killed planner leaves without plans.
  const auto plannedByKilled = [planner_robot](int id) {
    return planner_robot == 0 || id == planner_robot;
  };
  ros_adapters::RunMonitorSettings monitor_settings;
  monitor_settings.connectivity_tolerance =
      pnh.param("connectivity_tolerance", monitor_settings.connectivity_tolerance);
  ros_adapters::RunMonitor monitor(nh, sc, monitor_settings);

  std::map<int, std::vector<Command>> commands;
  std::map<int, eval::PositionTrack> truth;
  std::map<int, double> last_pose;           // sim s of each robot's latest measured pose
  std::map<int, Eigen::Vector2d> last_seen;  // ... and where it was
  std::map<int, double> stranded_from;       // stamp of each robot's first stranded plan
  // Each robot's plans: the latest expiry heard, and the stamp of the first plan heard
  // after `plans_since` (a restarted planner's: respawned 5 s after the kill).
  std::map<int, double> last_expiry, first_new_plan;
  double plans_since = std::numeric_limits<double>::infinity();
  // Shifted plans (4.18) each robot published while the fault held (received then).
  std::map<int, int> fallbacks_held;
  double held_from = std::numeric_limits<double>::infinity(), held_until = held_from;
  std::vector<ros::Subscriber> subs;
  for (const scenario::Robot& r : sc.robots) {
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    subs.push_back(nh.subscribe<geometry_msgs::Twist>(
        ns + "cmd_vel", 100,
        [&commands, id = r.id](const geometry_msgs::TwistConstPtr& m) {
          commands[id].push_back({ros::Time::now().toSec(), m->linear.x, m->angular.z});
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "pose", 100, [&, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          last_pose[id] = m->header.stamp.toSec();
          last_seen[id] = {m->pose.position.x, m->pose.position.y};
        }));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "ground_truth", 100, [&truth, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          truth[id].add(m->header.stamp.toSec(), {m->pose.position.x, m->pose.position.y});
        }));
    subs.push_back(nh.subscribe<mvpc_testbed::RobotPlan>(
        ns + "plan", 10, [&, id = r.id](const mvpc_testbed::RobotPlanConstPtr& m) {
          const double now = ros::Time::now().toSec();
          if (now > plans_since) {
            first_new_plan.emplace(id, m->header.stamp.toSec());
          } else {
            last_expiry[id] = std::max(last_expiry[id], m->expires.toSec());
          }
          if (m->fallback && now >= held_from && now <= held_until) ++fallbacks_held[id];
          if (m->solve_path == "stranded") stranded_from.emplace(id, m->header.stamp.toSec());
        }));
  }
  // The fault's switch: latched /estop, the simulator's tag cover, brake or camera shutter,
  // or the link relays' degradation; the planner is killed instead.
  const std::string camera = pnh.param<std::string>("camera", "overhead");
  const std::map<std::string, std::string> switches = {
      {"estop", "/estop"},
      {"tag_hidden", "/robot_" + std::to_string(faulty) + "/sim/tag_hidden"},
      {"tag_lost", "/robot_" + std::to_string(faulty) + "/sim/tag_hidden"},
      {"blocked", "/robot_" + std::to_string(faulty) + "/sim/blocked"},
      {"camera_dropped", "/" + camera + "/sim/frames_dropped"},
      {"links_degraded", "/sim/links_degraded"},
      {"plans_late", "/sim/links_degraded"}};
  ros::Publisher fault_switch;
  if (switches.count(fault))
    fault_switch = nh.advertise<std_msgs::Bool>(switches.at(fault), 1, true);

  ASSERT_TRUE(
      spinUntil([&] { return monitor.started() && monitor.sinceEpoch() >= fault_at; }, 60.0));
  const double t_fault = ros::Time::now().toSec();
  // tag_lost: the planner's settings in force (its private parameters; it runs by now).
  double drop_timeout = 0.0, planner_pose_timeout = 0.0;
  if (lost) {
    ASSERT_TRUE(nh.getParam(planner_node + "/drop_timeout", drop_timeout)) << planner_node;
    ASSERT_TRUE(nh.getParam(planner_node + "/pose_timeout", planner_pose_timeout)) << planner_node;
  }
  if (fault == "planner_killed") {
    const int pid = nodePid(planner_node);
    ASSERT_GT(pid, 0) << "no pid for " << planner_node;
    // A plan heard in the first second after the kill is the killed planner's, published
    // before it died (a round begins on the epoch's whole seconds, as the kill does).
    plans_since = t_fault + 1.0;
    ASSERT_EQ(::kill(pid, SIGKILL), 0) << "kill " << pid;
    std::printf("planner %s (pid %d) killed at epoch + %.2f s\n", planner_node.c_str(), pid,
                monitor.sinceEpoch());
    // The fault lasts until the respawned planner's plans take effect.
    ASSERT_TRUE(spinUntil(
        [&] {
          for (const scenario::Robot& r : sc.robots) {
            if (!plannedByKilled(r.id)) continue;
            const auto first = first_new_plan.find(r.id);
            if (first == first_new_plan.end() || ros::Time::now().toSec() < first->second)
              return false;
          }
          return true;
        },
        60.0))
        << "the restarted planner's plans did not arrive for every robot";
  } else {
    std_msgs::Bool on;
    on.data = true;
    held_from = t_fault;
    held_until = t_fault + hold;
    fault_switch.publish(on);
    ASSERT_TRUE(spinUntil([&] { return ros::Time::now().toSec() >= t_fault + hold; }, 3 * hold));
  }

  const bool stops_all = fault == "estop" || fault == "camera_dropped" || fault == "planner_killed";
  for (const scenario::Robot& r : sc.robots) {
    if (!stops_all && !((fault == "tag_hidden" || lost) && r.id == faulty)) continue;
    if (fault == "planner_killed" && !plannedByKilled(r.id)) continue;
    // From when the robot had to stop: the stop itself, its last pose, or its plan's end;
    // until the fault ended for it.
    double since = t_fault, allowed = control_period, until = t_fault + hold;
    std::string cause = "/estop";
    if (fault == "tag_hidden" || lost || fault == "camera_dropped") {
      since = last_pose.at(r.id);
      allowed = pose_timeout + control_period + clock_resolution;
      cause = "its last pose";
    } else if (fault == "planner_killed") {
      since = last_expiry.at(r.id);
      allowed = control_period + clock_resolution;
      until = first_new_plan.at(r.id);
      cause = "its last plan's expiry";
    }
    ASSERT_LT(since, until) << "robot " << r.id << ": " << cause
                            << " is not before the fault ended";
    // The stop: the first command of the last run of zeros before the fault ended (a
    // robot waiting on its plan also commands zero now and then, before the fault).
    const auto& cmds = commands[r.id];
    auto stop = cmds.end();
    for (auto c = cmds.begin(); c != cmds.end() && c->t < until; ++c) {
      const bool zero = c->v == 0.0 && c->w == 0.0;
      if (!zero)
        stop = cmds.end();
      else if (stop == cmds.end())
        stop = c;
    }
    ASSERT_NE(stop, cmds.end()) << "robot " << r.id << ": still commanded when the fault ended";
    const double stopped_after = std::max(0.0, stop->t - since);
    std::printf(
        "robot %d (%s): cmd_vel zero from %.4f s after %s until the fault ended "
        "(allowed %.4f s)\n",
        r.id, fault.c_str(), stopped_after, cause.c_str(), allowed);
    EXPECT_LE(stopped_after, allowed) << "robot " << r.id << ": commanded until " << stop->t;
    const double speed_deadline = std::max(stop->t, since) + r.limits.s_max / -r.limits.a_min + 0.2;
    // True speed over 0.1 s windows from the deadline to the end of the fault.
    EXPECT_GT(expectStill(truth.at(r.id), speed_deadline, until, r.id), 0)
        << "robot " << r.id << ": the fault ended before it had to be still";
  }

  if (lost) {
    expectDropOut(sc, faulty, stranded, &monitor, &truth, last_pose, last_seen, stranded_from,
                  drop_timeout, planner_pose_timeout, safety_tolerance);
    return;
  }
  if (fault_switch) {
    std_msgs::Bool off;
    off.data = false;
    fault_switch.publish(off);
  }
  ASSERT_TRUE(spinUntil([&] { return monitor.allArrived(); }, 120.0))
      << monitor.arrivedCount() << " of " << sc.robots.size() << " robots arrived after the fault";
  const ros_adapters::RunSummary summary = monitor.summarise();
  std::printf(
      "after the fault: every robot at its goal %.1f s after the epoch; min distance %.4f m\n",
      summary.sim_seconds, summary.audit.min_pair_distance);
  EXPECT_GE(summary.audit.min_pair_distance, sc.planner.d_safe - safety_tolerance);
  if (fault == "plans_late") {
    int fallbacks = 0;
    for (const auto& [id, n] : fallbacks_held) {
      std::printf("robot %d: %d shifted plans published while the fault held\n", id, n);
      fallbacks += n;
    }
    EXPECT_GT(fallbacks, 0) << "no robot published a shifted plan: no plan was late";
    std::printf("%s", summary.table.c_str());
    EXPECT_EQ(summary.audit.connectivity_violations, 0)
        << "(robot, step instant) pairs with fewer than n_conn " << sc.planner.n_conn
        << " others within eta_d " << sc.planner.eta_d << " m + "
        << monitor_settings.connectivity_tolerance << " m";
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fault_check");
  return RUN_ALL_TESTS();
}
