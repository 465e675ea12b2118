#include "scenario_conversions.h"

#include <XmlRpcValue.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "mvpc_testbed/eval/report_json.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/scenario/yaml_reader.h"
#include "node_params.h"

namespace mvpc::ros_adapters {

mvpc_testbed::ScenarioInfo toScenarioInfo(const scenario::Scenario& scenario,
                                          const SettingTexts& settings) {
  mvpc_testbed::ScenarioInfo msg;
  msg.name = scenario.name;
  msg.source = scenario.source;
  msg.text = scenario.text;
  msg.eta_d = scenario.planner.eta_d;
  for (const auto& [key, value] : settings) {
    diagnostic_msgs::KeyValue setting;
    setting.key = key;
    setting.value = value;
    msg.settings.push_back(setting);
  }
  return msg;
}

namespace {

eval::Json toJson(XmlRpc::XmlRpcValue& value) {
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(value);
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<int>(value);
    case XmlRpc::XmlRpcValue::TypeDouble:
      return eval::Json(static_cast<double>(value));
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(value);
    case XmlRpc::XmlRpcValue::TypeArray: {
      eval::Json array = eval::Json::array();
      for (int i = 0; i < value.size(); ++i) array.push_back(toJson(value[i]));
      return array;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      eval::Json object = eval::Json::object();
      for (auto& [key, member] : value) object[key] = toJson(member);
      return object;
    }
    default:  // date-time and binary: no parameter of this project
      return value.toXml();
  }
}

}  // namespace

SettingTexts privateParamTexts(const ros::NodeHandle& private_nh) {
  SettingTexts texts;
  for (const std::string& name : privateParamNames(private_nh)) {
    XmlRpc::XmlRpcValue value;
    if (private_nh.getParam(name, value)) texts.emplace_back(name, toJson(value).dump());
  }
  return texts;
}

bool sameScenario(const RecordedScenario& a, const RecordedScenario& b) {
  return a.source == b.source && a.text == b.text && a.eta_d == b.eta_d;
}

RecordedScenario fromMsg(const mvpc_testbed::ScenarioInfo& msg) {
  RecordedScenario recorded;
  recorded.source = msg.source;
  recorded.text = msg.text;
  recorded.eta_d = msg.eta_d;
  for (const diagnostic_msgs::KeyValue& setting : msg.settings)
    recorded.settings.emplace_back(setting.key, setting.value);
  return recorded;
}

RecordedScenario fromLegacyScenarioString(const std::string& data) {
  RecordedScenario recorded;
  recorded.text = data;  // without the header line: all of it is YAML
  const size_t end_of_line = data.find('\n');
  const std::string first_line = data.substr(0, end_of_line);
  const std::regex header("# scenario (.*); eta_d: ([-+0-9.eE]+) m");
  std::smatch match;
  if (!std::regex_match(first_line, match, header)) return recorded;
  const std::string number = match[2];
  char* end = nullptr;
  const double eta_d = std::strtod(number.c_str(), &end);
  if (*end != '\0' || !std::isfinite(eta_d)) return recorded;
  recorded.source = match[1];
  recorded.eta_d = eta_d;
  recorded.text = end_of_line == std::string::npos ? "" : data.substr(end_of_line + 1);
  return recorded;
}

scenario::Scenario scenarioOf(const RecordedScenario& recorded, const std::string& label,
                              std::vector<std::string>* warnings) {
  scenario::Scenario sc = scenario::parseScenario(recorded.text, label);
  if (!recorded.source.empty()) sc.source = recorded.source;
  if (recorded.eta_d) {
    const double eta_d = *recorded.eta_d;
    // An old bag's header printed it to 6 significant digits.
    if (std::abs(eta_d - sc.planner.eta_d) > 1e-5 * std::max(1.0, std::abs(eta_d))) {
      warnings->push_back("the bag's /scenario announces eta_d " + scenario::formatNumber(eta_d) +
                          " m, its text gives " + std::to_string(sc.planner.eta_d) +
                          " m: using the announced one");
      sc.planner.eta_d = eta_d;
    }
  }
  return sc;
}

}  // namespace mvpc::ros_adapters
