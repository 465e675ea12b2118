// Parameter loading shared by the nodes: one place that finds and validates the scenario
// and reads typed, range-checked settings, naming the parameter on every refusal.
#pragma once

#include <ros/node_handle.h>

#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvpc_testbed/scenario/scenario.h"
#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::ros_adapters {

// A node that cannot start: the message names the parameter or file and what is wrong.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The scenario file from `~scenario_file`, else the nearest `scenario_file` up the
// namespace tree (launch files set it once, globally). Throws ParameterError.
scenario::Scenario loadScenarioParam(const ros::NodeHandle& private_nh);

// `~robot_id`: required, and must be one of the scenario's ids. Throws ParameterError.
int loadRobotIdParam(const ros::NodeHandle& private_nh, const scenario::Scenario& scenario);

// `~robots`: the robots a node handles when it handles part of the fleet
// (scenario/robot_selection.h): "all", "real", "virtual" or a list of robot ids; unset:
// `fallback`. Returns their ids, in the scenario's order. Throws ParameterError.
std::vector<int> loadRobotsParam(const ros::NodeHandle& private_nh,
                                 const scenario::Scenario& scenario, const std::string& fallback);

// A finite number from `nh` (default when unset). Throws ParameterError naming the
// resolved parameter.
double loadNumberParam(const ros::NodeHandle& nh, const std::string& name, double fallback);

// A number from `nh` (default when unset) that must lie in [min, max]. Throws
// ParameterError naming the resolved parameter.
double loadBoundedParam(const ros::NodeHandle& nh, const std::string& name, double fallback,
                        double min, double max);

// Settings from `nh`: every field of the table read from the parameter of its name
// (unset: the value in `settings`), then `check`ed — the validator live tuning runs too.
// Throws ParameterError naming the resolved parameter of the first problem.
template <typename Settings, typename Check>
Settings loadSettingParams(const ros::NodeHandle& nh,
                           const std::vector<scenario::SettingField<Settings>>& fields,
                           Settings settings, Check check) {
  for (const scenario::SettingField<Settings>& f : fields)
    f.set(settings, loadNumberParam(nh, f.name, f.get(settings)));
  if (const std::optional<scenario::SettingProblem> problem = check(settings))
    throw ParameterError("parameter " + nh.resolveName(problem->name) + " = " +
                         problem->valueAndWhat());
  return settings;
}

// The names of the node's private parameters on the parameter server, relative to its
// namespace (e.g. "pose_timeout", "speed_bias/3"); empty when the master cannot be reached.
std::vector<std::string> privateParamNames(const ros::NodeHandle& private_nh);

// Of `names`, those that no name of `known` covers; a name covers itself and everything
// under it ("speed_bias" covers "speed_bias/3", a map parameter's entries).
std::vector<std::string> unknownParamNames(const std::vector<std::string>& names,
                                           const std::vector<std::string>& known);

// Refuses a private parameter that is not one of the node's `settings`, so that a typo
// (~pose_timout) stops the node instead of leaving the setting at its default. `left` are
// names that others leave in the node's namespace and the node does not read: its
// dynamic_reconfigure server's copies (reconfigureParamNames), which a respawned node finds
// from its previous life. Throws ParameterError naming the parameter and the settings.
void refuseUnknownParams(const ros::NodeHandle& private_nh,
                         const std::vector<std::string>& settings,
                         const std::vector<std::string>& left = {});

// The parameters a dynamic_reconfigure server of the generated `Config` sets in the node's
// namespace (one per .cfg parameter; the C++ server sets no group entries).
template <typename Config>
std::vector<std::string> reconfigureParamNames() {
  std::vector<std::string> names;
  for (const auto& description : Config::__getParamDescriptions__())
    names.push_back(description->name);
  return names;
}

// The lists one after the other.
std::vector<std::string> namesOf(std::initializer_list<std::vector<std::string>> lists);

// The names of a field table's settings.
template <typename Settings>
std::vector<std::string> settingNames(const std::vector<scenario::SettingField<Settings>>& fields) {
  std::vector<std::string> names;
  for (const scenario::SettingField<Settings>& f : fields) names.push_back(f.name);
  return names;
}

// A node's main: ros::init, then `make` loads and validates the settings and builds the
// node object (kept alive while spinning). A ParameterError or ScenarioError from `make`
// is logged as fatal, naming the problem, and the node exits with status 1.
int runNode(int argc, char** argv, const std::string& name,
            const std::function<std::shared_ptr<void>(ros::NodeHandle& nh,
                                                      ros::NodeHandle& private_nh)>& make);

// runNode for a node class constructed from (nh, private_nh).
template <typename Node>
int runNodeOf(int argc, char** argv, const std::string& name) {
  return runNode(argc, argv, name, [](ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
    return std::make_shared<Node>(nh, private_nh);
  });
}

}  // namespace mvpc::ros_adapters
