// sim_node: the scenario's robots as simulated differential-drive robots, and the sim
// clock. It is the clock source, so it runs in wall time (steady clock): sim time =
// start_time + rate * wall time since start. It publishes /clock at clock_rate and every
// robot's true pose at pose_rate (both in sim Hz); a cmd_vel takes effect at the sim
// instant it is handled, so the command rate and the loop's ticks do not shape the motion.
// Diagnostics: "clock" (sim time and the rate achieved) and "robot <id> drive" per robot
// (WARN while a fault is injected: blocked or tag hidden; commands that timed out).
#include <XmlRpcValue.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "mvpc_testbed/sim/fleet_simulator.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "pose_conversions.h"
#include "sim_camera.h"

namespace mvpc::ros_adapters {
namespace {

using Clock = std::chrono::steady_clock;

struct SimNodeSettings {
  double rate = 1.0;                // sim s per wall s, (0, 20]
  double integration_rate = 500.0;  // Hz, internal step (>= 200)
  double clock_rate = 200.0;        // Hz of sim time, /clock
  double pose_rate = 30.0;          // Hz of sim time, ground_truth (and pose)
  bool publish_pose = true;         // also robot_<id>/pose and base_link tf (no localiser)
  double cmd_timeout = 0.5;         // s of sim time; an older last cmd_vel stops the robot
  double start_time = 1.0;          // s, sim clock start (ros::Time 0 means "no clock")
  unsigned seed = 1;                // process noise
  sim::DriveSettings drive;
  sim::NoiseSettings noise;
  std::map<int, double> speed_bias;                 // robot id -> factor; unlisted robots 1.0
  std::vector<localisation::CameraConfig> cameras;  // ~cameras_file (unset: no camera)
  sim::RenderSettings render;                       // how they render
};

double loadPositiveParam(const ros::NodeHandle& nh, const std::string& name, double fallback,
                         double max) {
  const double value = loadBoundedParam(nh, name, fallback, 0.0, max);
  if (value <= 0.0) throw ParameterError("parameter " + nh.resolveName(name) + " must be > 0");
  return value;
}

bool loadBoolParam(const ros::NodeHandle& nh, const std::string& name, bool fallback) {
  bool value = fallback;
  if (nh.hasParam(name) && !nh.getParam(name, value))
    throw ParameterError("parameter " + nh.resolveName(name) + " must be true or false");
  return value;
}

unsigned loadSeedParam(const ros::NodeHandle& nh) {
  int value = 1;
  if (nh.hasParam("seed") && (!nh.getParam("seed", value) || value < 0))
    throw ParameterError("parameter " + nh.resolveName("seed") + " must be an integer >= 0");
  return static_cast<unsigned>(value);
}

// `~speed_bias`: a map robot id -> factor, e.g. {"3": 1.03}. Factors outside [0.5, 1.5]
// are refused: they are typos (a percentage, a sign), not a wheel-radius error.
std::map<int, double> loadSpeedBiasParam(const ros::NodeHandle& nh,
                                         const scenario::Scenario& scenario) {
  std::map<int, double> biases;
  if (!nh.hasParam("speed_bias")) return biases;
  const std::string key = nh.resolveName("speed_bias");
  XmlRpc::XmlRpcValue map;
  nh.getParam("speed_bias", map);
  if (map.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw ParameterError("parameter " + key +
                         " must be a map robot id -> factor, e.g. {\"3\": 1.03}");
  for (auto& [name, value] : map) {
    const std::string entry = key + "/" + name;
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(name, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != name.size())
      throw ParameterError("parameter " + entry + ": key must be a robot id");
    if (!scenario.hasRobot(id)) {
      // One settings file serves every scenario: a bias for a robot this scenario does
      // not have is not an error, but it is said.
      ROS_WARN("parameter %s: robot %s is not in scenario %s; ignored", entry.c_str(), name.c_str(),
               scenario.source.c_str());
      continue;
    }
    double factor = 0.0;
    if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble)
      factor = static_cast<double>(value);
    else if (value.getType() == XmlRpc::XmlRpcValue::TypeInt)
      factor = static_cast<int>(value);
    else
      throw ParameterError("parameter " + entry + " must be a number");
    if (!std::isfinite(factor) || factor < 0.5 || factor > 1.5)
      throw ParameterError("parameter " + entry + " = " + std::to_string(factor) +
                           " is outside [0.5, 1.5]");
    biases[id] = factor;
  }
  return biases;
}

// Every private parameter loadSimSettings reads besides loadRenderSettings' (an unknown
// one is refused); speed_bias is a map.
const std::vector<std::string> kSimParams = {"scenario_file",
                                             "rate",
                                             "integration_rate",
                                             "clock_rate",
                                             "pose_rate",
                                             "publish_pose",
                                             "cmd_timeout",
                                             "start_time",
                                             "seed",
                                             "wheel_base",
                                             "wheel_radius",
                                             "max_wheel_speed",
                                             "max_wheel_acceleration",
                                             "actuator_time_constant",
                                             "position_noise",
                                             "heading_noise",
                                             "speed_bias",
                                             "cameras_file"};

// Every setting, read and checked in one place.
SimNodeSettings loadSimSettings(const ros::NodeHandle& nh, const scenario::Scenario& scenario) {
  refuseUnknownParams(nh, namesOf({kSimParams, kRenderParams, kDiagnosticsParams}));
  SimNodeSettings s;
  s.rate = loadPositiveParam(nh, "rate", s.rate, 20.0);
  s.integration_rate = loadBoundedParam(nh, "integration_rate", s.integration_rate,
                                        sim::FleetSimulator::kMinIntegrationRate, 20000.0);
  s.clock_rate = loadPositiveParam(nh, "clock_rate", s.clock_rate, s.integration_rate);
  s.pose_rate = loadPositiveParam(nh, "pose_rate", s.pose_rate, s.integration_rate);
  s.publish_pose = loadBoolParam(nh, "publish_pose", s.publish_pose);
  s.cmd_timeout = loadPositiveParam(nh, "cmd_timeout", s.cmd_timeout, 10.0);
  s.start_time = loadPositiveParam(nh, "start_time", s.start_time, 1e9);
  s.seed = loadSeedParam(nh);
  s.drive.wheel_base = loadPositiveParam(nh, "wheel_base", s.drive.wheel_base, 2.0);
  s.drive.wheel_radius = loadPositiveParam(nh, "wheel_radius", s.drive.wheel_radius, 0.5);
  s.drive.max_wheel_speed =
      loadPositiveParam(nh, "max_wheel_speed", s.drive.max_wheel_speed, 1000.0);
  s.drive.max_wheel_acceleration =
      loadPositiveParam(nh, "max_wheel_acceleration", s.drive.max_wheel_acceleration, 1e4);
  s.drive.actuator_time_constant =
      loadBoundedParam(nh, "actuator_time_constant", s.drive.actuator_time_constant, 0.0, 1.0);
  s.noise.position_noise = loadBoundedParam(nh, "position_noise", s.noise.position_noise, 0.0, 1.0);
  s.noise.heading_noise = loadBoundedParam(nh, "heading_noise", s.noise.heading_noise, 0.0, 1.0);
  s.speed_bias = loadSpeedBiasParam(nh, scenario);
  const std::string cameras_file = nh.param<std::string>("cameras_file", "");
  if (!cameras_file.empty()) s.cameras = localisation::loadCameraList(cameras_file);
  s.render = loadRenderSettings(nh);
  return s;
}

geometry_msgs::TransformStamped toTransform(const geometry_msgs::PoseStamped& pose,
                                            const std::string& child) {
  geometry_msgs::TransformStamped transform;
  transform.header = pose.header;
  transform.child_frame_id = child;
  transform.transform.translation.x = pose.pose.position.x;
  transform.transform.translation.y = pose.pose.position.y;
  transform.transform.translation.z = pose.pose.position.z;
  transform.transform.rotation = pose.pose.orientation;
  return transform;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, const scenario::Scenario& scenario, const SimNodeSettings& settings)
      : settings_(settings),
        sim_(settings.integration_rate, settings.drive, settings.noise, settings.seed),
        diagnostics_(nh) {
    const double top_speed = settings.drive.max_wheel_speed * settings.drive.wheel_radius;
    for (const scenario::Robot& robot : scenario.robots) {
      const auto bias = settings.speed_bias.find(robot.id);
      sim_.addRobot(robot.id, {robot.start().x(), robot.start().y(), robot.path.heading(0.0)},
                    bias == settings.speed_bias.end() ? 1.0 : bias->second);
      if (top_speed < robot.limits.s_max)
        ROS_WARN("robot %d: s_max %.3f m/s exceeds the drive's top speed %.3f m/s", robot.id,
                 robot.limits.s_max, top_speed);

      const std::string prefix = "robot_" + std::to_string(robot.id);
      RobotIo& io = robots_[robot.id];
      io.ground_truth_frame = prefix + "/ground_truth";
      io.base_link_frame = prefix + "/base_link";
      io.ground_truth = nh.advertise<geometry_msgs::PoseStamped>(prefix + "/ground_truth", 10);
      if (settings.publish_pose)
        io.pose = nh.advertise<geometry_msgs::PoseStamped>(prefix + "/pose", 10);
      const int id = robot.id;
      io.cmd_vel = nh.subscribe<geometry_msgs::Twist>(
          prefix + "/cmd_vel", 1,
          [this, id](const geometry_msgs::Twist::ConstPtr& msg) { onCommand(id, *msg); },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
      io.blocked = nh.subscribe<std_msgs::Bool>(
          prefix + "/sim/blocked", 1,
          [this, id](const std_msgs::Bool::ConstPtr& msg) { onBlocked(id, msg->data); });
      io.tag_hidden = nh.subscribe<std_msgs::Bool>(
          prefix + "/sim/tag_hidden", 1, [this, id](const std_msgs::Bool::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (msg->data)
              hidden_tags_.insert(id);
            else
              hidden_tags_.erase(id);
            ROS_INFO("robot_%d: tag %s the cameras", id, msg->data ? "hidden from" : "shown to");
          });
    }
    for (const localisation::CameraConfig& camera : settings.cameras)
      cameras_.push_back(
          std::make_unique<SimCameraPublisher>(nh, camera, settings.render, scenario.arena));
    for (const scenario::Robot& robot : scenario.robots) mounts_[robot.id] = robot.tag;
    clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
    ROS_INFO(
        "sim_node: %zu robots, rate %.2f x real time, %.0f Hz integration, /clock %.0f Hz, "
        "poses %.0f Hz (sim), %s",
        robots_.size(), settings.rate, settings.integration_rate, settings.clock_rate,
        settings.pose_rate,
        settings.publish_pose ? "publishing pose and base_link" : "ground truth only");
    wall_start_ = Clock::now();
    setUpDiagnostics();
    loop_ = std::thread([this] { run(); });
  }

  ~SimNode() {
    stopping_ = true;
    loop_.join();
  }

 private:
  struct RobotIo {
    std::string ground_truth_frame, base_link_frame;
    ros::Publisher ground_truth, pose;
    ros::Subscriber cmd_vel, blocked, tag_hidden;
    bool moving_command = false;     // the last command was not a stop: its age is watched
    bool wheels_blocked = false;     // fault injected: the wheels slip
    long command_timeouts = 0;       // robot stopped for want of a fresh command
    double command_time = 0.0;       // s of sim elapsed time it arrived
    Clock::time_point last_warning;  // wall time, throttles this robot's warnings
  };

  // At most one warning per robot and second (a shared ROS_WARN_THROTTLE would hide
  // all robots but the first).
  static bool warningDue(RobotIo& io) {
    const Clock::time_point now = Clock::now();
    if (now - io.last_warning < std::chrono::seconds(1)) return false;
    io.last_warning = now;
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
      double until = target;
      for (const auto& [id, io] : robots_)
        if (io.moving_command) until = std::min(until, io.command_time + settings_.cmd_timeout);
      until = std::max(until, elapsed_);
      sim_.advance(until - elapsed_);
      elapsed_ = until;
      for (auto& [id, io] : robots_) {
        if (io.moving_command && io.command_time + settings_.cmd_timeout <= elapsed_) {
          sim_.setCommand(id, 0.0, 0.0);
          io.moving_command = false;
          ++io.command_timeouts;
          if (warningDue(io))
            ROS_WARN("robot_%d/cmd_vel: no command for %.2f s (sim): robot stopped", id,
                     settings_.cmd_timeout);
        }
      }
    }
  }

  void onCommand(int id, const geometry_msgs::Twist& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    advanceTo(elapsedNow());
    RobotIo& io = robots_.at(id);
    const double v = msg.linear.x, w = msg.angular.z;
    if (!std::isfinite(v) || !std::isfinite(w)) {
      if (warningDue(io))
        ROS_WARN("robot_%d/cmd_vel: non-finite command rejected: robot stopped", id);
      sim_.setCommand(id, 0.0, 0.0);
      io.moving_command = false;
      return;
    }
    sim_.setCommand(id, v, w);
    io.moving_command = v != 0.0 || w != 0.0;
    io.command_time = elapsed_;
  }

  void onBlocked(int id, bool blocked) {
    std::lock_guard<std::mutex> lock(mutex_);
    advanceTo(elapsedNow());
    sim_.setBlocked(id, blocked);
    robots_.at(id).wheels_blocked = blocked;
    ROS_INFO("robot_%d %s", id, blocked ? "blocked: wheels slip, pose frozen" : "released");
  }

  void publishPoses(const std::vector<std::pair<int, path::PlanarPose>>& poses,
                    const ros::Time& stamp) {
    std::vector<geometry_msgs::TransformStamped> transforms;
    for (const auto& [id, pose] : poses) {
      const RobotIo& io = robots_.at(id);
      const geometry_msgs::PoseStamped msg = toPoseMsg(pose, stamp);
      io.ground_truth.publish(msg);
      transforms.push_back(toTransform(msg, io.ground_truth_frame));
      if (settings_.publish_pose) {
        io.pose.publish(msg);
        transforms.push_back(toTransform(msg, io.base_link_frame));
      }
    }
    tf_.sendTransform(transforms);
  }

  // Next due instant after `due` (sim s since start); one that has already passed is
  // skipped, not caught up in a burst.
  static double nextDue(double due, double period, double now) {
    const double next = due + period;
    return next > now ? next : now + period;
  }

  void run() {
    const double clock_period = 1.0 / settings_.clock_rate;
    const double pose_period = 1.0 / settings_.pose_rate;
    double clock_due = 0.0, pose_due = 0.0;  // sim s since start
    std::vector<double> camera_due(cameras_.size(), 0.0);
    std::vector<std::pair<int, path::PlanarPose>> poses;
    while (ros::ok() && !stopping_) {
      double now = 0.0, poses_at = 0.0;
      bool publish_poses = false;
      std::vector<sim::RobotView> views;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        advanceTo(elapsedNow());
        now = elapsed_;
        publish_poses = now >= pose_due;
        const bool camera_frame = std::any_of(camera_due.begin(), camera_due.end(),
                                              [now](double due) { return now >= due; });
        if (publish_poses || camera_frame) {
          poses.clear();
          for (int id : sim_.robotIds()) poses.emplace_back(id, sim_.pose(id));
          poses_at = sim_.time();  // the whole internal step the poses are at
        }
      }
      for (size_t c = 0; c < cameras_.size(); ++c) {
        if (now < camera_due[c]) continue;
        if (views.empty()) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& [id, pose] : poses)
            views.push_back({id, pose, mounts_.at(id), hidden_tags_.count(id) == 0});
        }
        cameras_[c]->submit(views, ros::Time(settings_.start_time + poses_at));
        camera_due[c] = nextDue(camera_due[c], cameras_[c]->period(), now);
      }
      if (now >= clock_due) {
        rosgraph_msgs::Clock clock;
        clock.clock = ros::Time(settings_.start_time + now);
        clock_.publish(clock);
        clock_due = nextDue(clock_due, clock_period, now);
      }
      if (publish_poses) {
        publishPoses(poses, ros::Time(settings_.start_time + poses_at));
        pose_due = nextDue(pose_due, pose_period, now);
      }
      double wake = std::min(clock_due, pose_due);
      for (double due : camera_due) wake = std::min(wake, due);
      wake /= settings_.rate;
      std::this_thread::sleep_until(wall_start_ + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(wake)));
    }
  }

  void setUpDiagnostics() {
    diagnostic_updater::Updater& u = diagnostics_.updater();
    u.add("clock", [this](DiagnosticStatusWrapper& status) {
      double elapsed = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        elapsed = elapsed_;
      }
      const double wall = std::chrono::duration<double>(Clock::now() - wall_start_).count();
      summarisef(status, health::Level::kOk, "sim time %.1f s at %.2f x real time",
                 settings_.start_time + elapsed, settings_.rate);
      status.addf("sim s since start", "%.3f", elapsed);
      status.addf("rate achieved (sim s per wall s)", "%.3f", wall > 0.0 ? elapsed / wall : 0.0);
    });
    for (const auto& [robot_id, io] : robots_) {
      u.add("robot " + std::to_string(robot_id) + " drive",
            [this, id = robot_id](DiagnosticStatusWrapper& status) {
              std::lock_guard<std::mutex> lock(mutex_);
              const RobotIo& robot = robots_.at(id);
              const bool hidden = hidden_tags_.count(id) > 0;
              summarise(status, health::Level::kOk, robot.moving_command ? "driving" : "at rest");
              if (robot.wheels_blocked)
                mergeSummary(status, health::Level::kWarn, "blocked (fault injected)");
              if (hidden) mergeSummary(status, health::Level::kWarn, "tag hidden (fault injected)");
              status.add("command timeouts", robot.command_timeouts);
              status.addf("last command age (sim s)", "%.3f", elapsed_ - robot.command_time);
            });
    }
  }

  const SimNodeSettings settings_;
  std::mutex mutex_;  // guards sim_, robots_' command state and elapsed_
  sim::FleetSimulator sim_;
  NodeDiagnostics diagnostics_;
  double elapsed_ = 0.0;  // sim s since start the simulator has been advanced to
  std::map<int, RobotIo> robots_;
  std::map<int, scenario::TagMount> mounts_;
  std::set<int> hidden_tags_;  // robots whose tag the cameras do not see (guarded by mutex_)
  std::vector<std::unique_ptr<SimCameraPublisher>> cameras_;
  ros::Publisher clock_;
  tf2_ros::TransformBroadcaster tf_;
  Clock::time_point wall_start_;
  std::atomic<bool> stopping_{false};
  std::thread loop_;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNode(argc, argv, "sim_node", [](ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
    const mvpc::scenario::Scenario scenario = loadScenarioParam(private_nh);
    const SimNodeSettings settings = loadSimSettings(private_nh, scenario);
    return std::make_shared<SimNode>(nh, scenario, settings);
  });
}
