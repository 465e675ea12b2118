#include "node_params.h"

#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "mvpc_testbed/scenario/robot_selection.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

namespace mvpc::ros_adapters {

scenario::Scenario loadScenarioParam(const ros::NodeHandle& private_nh) {
  std::string key = private_nh.resolveName("scenario_file");
  if (!private_nh.hasParam("scenario_file") && !private_nh.searchParam("scenario_file", key))
    throw ParameterError("parameter scenario_file is not set (neither " +
                         private_nh.resolveName("scenario_file") +
                         " nor one up the namespace tree): give the scenario YAML file");
  std::string file;
  if (!private_nh.getParam(key, file) || file.empty())
    throw ParameterError("parameter " + key + " must be a non-empty file path");
  return scenario::loadScenario(file);  // ScenarioError names file and field
}

int loadRobotIdParam(const ros::NodeHandle& private_nh, const scenario::Scenario& scenario) {
  int id = -1;
  const std::string key = private_nh.resolveName("robot_id");
  if (!private_nh.getParam("robot_id", id))
    throw ParameterError("parameter " + key + " (an integer robot id) is required");
  if (!scenario.hasRobot(id)) {
    std::string ids;
    for (int known : scenario.robotIds()) ids += (ids.empty() ? "" : ", ") + std::to_string(known);
    throw ParameterError("parameter " + key + ": robot " + std::to_string(id) +
                         " is not in scenario " + scenario.source + " (ids: " + ids + ")");
  }
  return id;
}

std::vector<int> loadRobotsParam(const ros::NodeHandle& private_nh,
                                 const scenario::Scenario& scenario, const std::string& fallback) {
  const std::string key = private_nh.resolveName("robots");
  const std::string expected = " must be all, real, virtual or a list of robot ids";
  std::string name = fallback;
  std::vector<int> ids;
  std::optional<scenario::RobotSelection> selection;
  if (!private_nh.hasParam("robots") || private_nh.getParam("robots", name)) {
    selection = scenario::robotSelectionNamed(name);
    if (!selection) throw ParameterError("parameter " + key + " = '" + name + "'" + expected);
  } else if (private_nh.getParam("robots", ids)) {
    selection = scenario::RobotSelection{scenario::RobotSelection::Kind::kIds, ids};
  } else {
    throw ParameterError("parameter " + key + expected);
  }
  try {
    return scenario::selectRobots(scenario, *selection);
  } catch (const std::invalid_argument& e) {
    throw ParameterError("parameter " + key + " = " + scenario::describe(*selection) + ": " +
                         e.what());
  }
}

double loadNumberParam(const ros::NodeHandle& nh, const std::string& name, double fallback) {
  double value = fallback;
  if (nh.hasParam(name) && (!nh.getParam(name, value) || !std::isfinite(value)))
    throw ParameterError("parameter " + nh.resolveName(name) + " must be a finite number");
  return value;
}

double loadBoundedParam(const ros::NodeHandle& nh, const std::string& name, double fallback,
                        double min, double max) {
  const double value = loadNumberParam(nh, name, fallback);
  if (value < min || value > max)
    throw ParameterError("parameter " + nh.resolveName(name) + " = " + std::to_string(value) +
                         " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return value;
}

std::vector<std::string> privateParamNames(const ros::NodeHandle& private_nh) {
  std::vector<std::string> all, names;
  if (!ros::param::getParamNames(all)) return names;
  const std::string prefix = private_nh.getNamespace() + "/";
  for (const std::string& name : all)
    if (name.compare(0, prefix.size(), prefix) == 0) names.push_back(name.substr(prefix.size()));
  return names;
}

std::vector<std::string> unknownParamNames(const std::vector<std::string>& names,
                                           const std::vector<std::string>& known) {
  std::vector<std::string> unknown;
  for (const std::string& name : names) {
    const bool covered = std::any_of(known.begin(), known.end(), [&name](const std::string& k) {
      return name == k ||
             (name.size() > k.size() && name.compare(0, k.size(), k) == 0 && name[k.size()] == '/');
    });
    if (!covered) unknown.push_back(name);
  }
  return unknown;
}

std::vector<std::string> namesOf(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> names;
  for (const std::vector<std::string>& list : lists)
    names.insert(names.end(), list.begin(), list.end());
  return names;
}

void refuseUnknownParams(const ros::NodeHandle& private_nh,
                         const std::vector<std::string>& settings,
                         const std::vector<std::string>& left) {
  std::vector<std::string> known = settings;
  known.insert(known.end(), left.begin(), left.end());
  const std::vector<std::string> unknown = unknownParamNames(privateParamNames(private_nh), known);
  if (unknown.empty()) return;
  std::string names;
  for (const std::string& s : settings) names += (names.empty() ? "" : ", ") + s;
  throw ParameterError("parameter " + private_nh.resolveName(unknown.front()) +
                       " is not a setting of this node (known: " + names + ")");
}

int runNode(int argc, char** argv, const std::string& name,
            const std::function<std::shared_ptr<void>(ros::NodeHandle& nh,
                                                      ros::NodeHandle& private_nh)>& make) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, private_nh("~");
  std::shared_ptr<void> node;
  try {
    node = make(nh, private_nh);
  } catch (const std::exception& e) {  // ParameterError, ScenarioError, yaml errors
    ROS_FATAL("%s: refusing to start: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace mvpc::ros_adapters
