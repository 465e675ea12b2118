// sim_node: the scenario's robots (or those of ~robots: all, real, virtual, a list of ids)
// as simulated differential-drive robots, and the sim clock. It is the clock source, so it
// runs in wall time (steady clock): sim time = start_time + rate * wall time since start.
// With /use_sim_time false (a mixed run, launch/mixed.launch) it is no clock source: rate 1,
// stamps from the wall clock at its start, no /clock (run_clock.h refuses the rest). It
// publishes /clock at clock_rate and every robot's true pose at pose_rate (both in sim Hz);
// a cmd_vel takes effect at the sim instant it is handled, so the command rate and the
// loop's ticks do not shape the motion. A robot whose last moving cmd_vel is older than
// cmd_timeout stops, at that instant (run::CommandTimeouts). Settings: sim_node_settings.h;
// what it publishes and when: sim_outputs.h; its statuses: sim_diagnostics.h.
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mvpc_testbed/run/command_timeouts.h"
#include "mvpc_testbed/scenario/robot_selection.h"
#include "mvpc_testbed/sim/fleet_simulator.h"
#include "node_bodies.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "sim_diagnostics.h"
#include "sim_node_settings.h"
#include "sim_outputs.h"

namespace mvpc::ros_adapters {
namespace {

using Clock = std::chrono::steady_clock;

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, const ros::NodeHandle& private_nh,
          const scenario::Scenario& scenario, const SimNodeSettings& settings)
      : settings_(settings),
        sim_(settings.integration_rate, settings.drive, settings.noise, settings.seed),
        timeouts_(settings.cmd_timeout),
        outputs_(nh, scenario, settings),
        diagnostics_(nh, private_nh) {
    for (const scenario::Robot& robot : scenario.robots) {
      const auto bias = settings.speed_bias.find(robot.id);
      sim_.addRobot(robot.id, {robot.start().x(), robot.start().y(), robot.path.heading(0.0)},
                    bias == settings.speed_bias.end() ? 1.0 : bias->second);
      robots_[robot.id].mount = robot.tag;
      const std::string prefix = "robot_" + std::to_string(robot.id);
      const int id = robot.id;
      subs_.push_back(nh.subscribe<geometry_msgs::Twist>(
          prefix + "/cmd_vel", 1,
          [this, id](const geometry_msgs::Twist::ConstPtr& msg) { onCommand(id, *msg); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
      subs_.push_back(nh.subscribe<std_msgs::Bool>(
          prefix + "/sim/blocked", 1,
          [this, id](const std_msgs::Bool::ConstPtr& msg) { onBlocked(id, msg->data); }));
      subs_.push_back(nh.subscribe<std_msgs::Bool>(
          prefix + "/sim/tag_hidden", 1, [this, id](const std_msgs::Bool::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            robots_.at(id).tag_hidden = msg->data;
            ROS_INFO("robot_%d: tag %s the cameras", id, msg->data ? "hidden from" : "shown to");
          }));
    }
    ROS_INFO(
        "sim_node: %zu robots, %s, rate %.2f x real time, %.0f Hz integration, poses %.0f Hz "
        "(sim), %s",
        robots_.size(),
        settings.clock == run::RunClock::kWallTime ? "wall time" : "sim time (/clock)",
        settings.rate, settings.integration_rate, settings.pose_rate,
        settings.publish_pose ? "publishing pose and base_link" : "ground truth only");
    wall_start_ = Clock::now();
    // On wall time the simulation's clock is the wall clock, from this instant.
    const double start_time = settings.clock == run::RunClock::kWallTime
                                  ? ros::WallTime::now().toSec()
                                  : settings.start_time;
    outputs_.setStartTime(start_time);
    addSimDiagnostics(
        diagnostics_.updater(), scenario.robotIds(), start_time, settings.rate,
        [this] {
          std::lock_guard<std::mutex> lock(mutex_);
          return elapsed_;
        },
        [this] { return std::chrono::duration<double>(Clock::now() - wall_start_).count(); },
        [this](int id) {
          std::lock_guard<std::mutex> lock(mutex_);
          const Robot& robot = robots_.at(id);
          return DriveStatus{timeouts_.moving(id), robot.wheels_blocked, robot.tag_hidden,
                             timeouts_.timeouts(id), elapsed_ - timeouts_.lastCommand(id)};
        });
    loop_ = std::thread([this] { run(); });
  }

  ~SimNode() {
    stopping_ = true;
    loop_.join();
  }

 private:
  struct Robot {
    scenario::TagMount mount;
    bool wheels_blocked = false;     // fault injected: the wheels slip
    bool tag_hidden = false;         // fault injected: the cameras do not see its tag
    Clock::time_point last_warning;  // wall time, throttles this robot's warnings
  };

  // At most one warning per robot and second (a shared ROS_WARN_THROTTLE would hide
  // all robots but the first).
  static bool warningDue(Robot& robot) {
    const Clock::time_point now = Clock::now();
    if (now - robot.last_warning < std::chrono::seconds(1)) return false;
    robot.last_warning = now;
    return true;
  }

  // Sim seconds since start, from the wall clock.
  double elapsedNow() const {
    return settings_.rate * std::chrono::duration<double>(Clock::now() - wall_start_).count();
  }

  // Advances the simulator to `target` (sim s since start), stopping every robot whose
  // last command expires on the way at the instant it expires. Caller holds mutex_.
  void advanceTo(double target) {
    while (elapsed_ < target) {
      const double until = std::clamp(timeouts_.nextTimeout(), elapsed_, target);
      sim_.advance(until - elapsed_);
      elapsed_ = until;
      for (int id : timeouts_.expire(elapsed_)) {
        sim_.setCommand(id, 0.0, 0.0);
        if (warningDue(robots_.at(id)))
          ROS_WARN("robot_%d/cmd_vel: no command for %.2f s (sim): robot stopped", id,
                   settings_.cmd_timeout);
      }
    }
  }

  void onCommand(int id, const geometry_msgs::Twist& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    advanceTo(elapsedNow());
    const double v = msg.linear.x, w = msg.angular.z;
    if (!std::isfinite(v) || !std::isfinite(w)) {
      if (warningDue(robots_.at(id)))
        ROS_WARN("robot_%d/cmd_vel: non-finite command rejected: robot stopped", id);
      sim_.setCommand(id, 0.0, 0.0);
      timeouts_.cancel(id);
      return;
    }
    sim_.setCommand(id, v, w);
    timeouts_.command(id, v != 0.0 || w != 0.0, elapsed_);
  }

  void onBlocked(int id, bool blocked) {
    std::lock_guard<std::mutex> lock(mutex_);
    advanceTo(elapsedNow());
    sim_.setBlocked(id, blocked);
    robots_.at(id).wheels_blocked = blocked;
    ROS_INFO("robot_%d %s", id, blocked ? "blocked: wheels slip, pose frozen" : "released");
  }

  void run() {
    SimOutputs::Poses poses;
    while (ros::ok() && !stopping_) {
      double now = 0.0, poses_at = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        advanceTo(elapsedNow());
        now = elapsed_;
        if (outputs_.posesDue(now)) {
          poses.clear();
          for (int id : sim_.robotIds()) poses.emplace_back(id, sim_.pose(id));
          poses_at = sim_.time();  // the whole internal step the poses are at
        }
      }
      const double wake = outputs_.publish(now, poses, poses_at, [this, &poses] {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<sim::RobotView> views;
        for (const auto& [id, pose] : poses)
          views.push_back({id, pose, robots_.at(id).mount, !robots_.at(id).tag_hidden});
        return views;
      });
      std::this_thread::sleep_until(wall_start_ +
                                    std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(wake / settings_.rate)));
    }
  }

  const SimNodeSettings settings_;
  std::mutex mutex_;  // guards sim_, timeouts_, robots_' faults and warnings, and elapsed_
  sim::FleetSimulator sim_;
  run::CommandTimeouts timeouts_;  // the cmd_vel watchdog, on sim s since start
  SimOutputs outputs_;
  NodeDiagnostics diagnostics_;
  double elapsed_ = 0.0;  // sim s since start the simulator has been advanced to
  std::map<int, Robot> robots_;
  std::vector<ros::Subscriber> subs_;
  Clock::time_point wall_start_;
  std::atomic<bool> stopping_{false};
  std::thread loop_;
};

}  // namespace

std::shared_ptr<void> makeSimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  const scenario::Scenario scenario = loadScenarioParam(private_nh);
  const SimNodeSettings settings = loadSimSettings(private_nh, scenario);
  return std::make_shared<SimNode>(nh, private_nh, scenario::onlyRobots(scenario, settings.robots),
                                   settings);
}

}  // namespace mvpc::ros_adapters
