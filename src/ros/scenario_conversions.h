// The scenario on /scenario (mvpc_testbed/ScenarioInfo): what the planner latches, and
// what a recording says of its run, from the message or from an old bag's std_msgs/String.
#pragma once

#include <ros/node_handle.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mvpc_testbed/ScenarioInfo.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::ros_adapters {

// name -> value as JSON text, e.g. {"pose_timeout", "0.5"}.
using SettingTexts = std::vector<std::pair<std::string, std::string>>;

// The message for `scenario` (its eta_d as in force) with `settings`.
mvpc_testbed::ScenarioInfo toScenarioInfo(const scenario::Scenario& scenario,
                                          const SettingTexts& settings);

// Every private parameter of the node set on the parameter server, by its name in the
// node's namespace, its value as JSON text; empty when the master cannot be reached.
SettingTexts privateParamTexts(const ros::NodeHandle& private_nh);

// What a recording says of its scenario.
struct RecordedScenario {
  std::string source;           // the file it was read from
  std::string text;             // its YAML
  std::optional<double> eta_d;  // m, in force in the run (an old bag without the header: none)
  SettingTexts settings;        // the planner's as given (none in an old bag)
};

// The same scenario and range: what the parts of one recording share. (The settings may
// differ: a planner restarted mid-run publishes its own, e.g. after a live change.)
bool sameScenario(const RecordedScenario& a, const RecordedScenario& b);

RecordedScenario fromMsg(const mvpc_testbed::ScenarioInfo& msg);

// A bag recorded before ScenarioInfo (ce688f1 and earlier): std_msgs/String holding
//   "# scenario SOURCE; eta_d: X m\n" + the YAML text
// with eta_d printed to 6 significant digits. Without that first line: all YAML, no eta_d.
RecordedScenario fromLegacyScenarioString(const std::string& data);

// The scenario the run used: the text parsed (`label` names it in errors), with the
// recorded eta_d where it differs from the text's by more than 6 significant digits carry
// (a warning then says so). Throws ScenarioError.
scenario::Scenario scenarioOf(const RecordedScenario& recorded, const std::string& label,
                              std::vector<std::string>* warnings);

}  // namespace mvpc::ros_adapters
