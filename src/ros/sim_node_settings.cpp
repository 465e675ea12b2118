#include "sim_node_settings.h"

#include <XmlRpcValue.h>
#include <ros/console.h>

#include <cmath>
#include <string>
#include <vector>

#include "node_diagnostics.h"
#include "node_params.h"
#include "sim_camera.h"

namespace mvpc::ros_adapters {
namespace {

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
                                             "robots",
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

}  // namespace

SimNodeSettings loadSimSettings(const ros::NodeHandle& nh, const scenario::Scenario& scenario) {
  refuseUnknownParams(nh, namesOf({kSimParams, kRenderParams, kDiagnosticsParams}));
  SimNodeSettings s;
  s.robots = loadRobotsParam(nh, scenario, "all");
  s.rate = loadPositiveParam(nh, "rate", s.rate, 20.0);
  const run::TimeSetting time{nh.param("/use_sim_time", false), s.rate,
                              s.robots.size() == scenario.robots.size()};
  if (const auto problem = run::checkTimeSetting(time))
    throw ParameterError(
        "parameter " +
        (problem->parameter == "rate" ? nh.resolveName("rate") : std::string("/use_sim_time")) +
        " " + problem->what);
  s.clock = run::runClock(time);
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
  const double top_speed = s.drive.max_wheel_speed * s.drive.wheel_radius;
  for (const scenario::Robot& robot : scenario.robots)
    if (top_speed < robot.limits.s_max)
      ROS_WARN("robot %d: s_max %.3f m/s exceeds the drive's top speed %.3f m/s", robot.id,
               robot.limits.s_max, top_speed);
  const std::string cameras_file = nh.param<std::string>("cameras_file", "");
  if (!cameras_file.empty()) s.cameras = localisation::loadCameraList(cameras_file);
  s.render = loadRenderSettings(nh);
  return s;
}

}  // namespace mvpc::ros_adapters
