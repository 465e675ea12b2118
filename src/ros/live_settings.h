// Live tuning of a node's settings through dynamic_reconfigure, e.g.
//   rosrun dynamic_reconfigure dynparam set /robot_3/follower along_kp 1.2
// A .cfg parameter is the settings field of the same name with '/' and '.' as '_'
// (along/kp: along_kp) and the same bounds; the field table and the node's validator are
// the authority, the .cfg ranges only mirror them. Note that the server itself clamps a
// request to the .cfg range before the node sees it; the validator then rejects what a
// range cannot say (coupled settings, bounds from the scenario).
//
// The server starts from the node's loaded settings, not from the .cfg defaults. A change
// is built from the current settings plus the request, run through the validator the
// loader uses and either applied (`apply`, so it takes effect at the next tick) with one
// line naming what changed, old -> new, or rejected with a warning, the old values kept
// and sent back to the client.
//
// Threads: the server's service runs in the node's spin thread like its other callbacks
// (runNode: ros::spin, one thread), so `apply` never runs during a tick.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::ros_adapters {

// The .cfg name of a settings field: '/' and '.' become '_'.
inline std::string cfgName(std::string name) {
  std::replace_if(
      name.begin(), name.end(), [](char c) { return c == '/' || c == '.'; }, '_');
  return name;
}

template <typename Settings>
const scenario::SettingField<Settings>* fieldForCfg(
    const std::vector<scenario::SettingField<Settings>>& fields, const std::string& cfg_name) {
  for (const scenario::SettingField<Settings>& f : fields)
    if (cfgName(f.name) == cfg_name) return &f;
  return nullptr;
}

// Every parameter of `config` (a generated dynamic_reconfigure config) that names a field:
// `visit(field, value)` with the parameter's value (double, int or bool) by reference.
template <typename Settings, typename Visit>
void forEachCfgField(const std::vector<scenario::SettingField<Settings>>& fields,
                     dynamic_reconfigure::Config& msg, Visit visit) {
  const auto each = [&](auto& params) {
    for (auto& p : params) {
      const scenario::SettingField<Settings>* field = fieldForCfg(fields, p.name);
      if (field != nullptr) visit(*field, p.value);
    }
  };
  each(msg.doubles);
  each(msg.ints);
  each(msg.bools);
}

// A config message's values by parameter name (bools and ints as numbers): what a
// reconfigure reply or update says.
inline std::map<std::string, double> cfgValues(const dynamic_reconfigure::Config& msg) {
  std::map<std::string, double> values;
  const auto each = [&values](const auto& params) {
    for (const auto& p : params) values[p.name] = p.value;
  };
  each(msg.doubles);
  each(msg.ints);
  each(msg.bools);
  return values;
}

// The config holding `settings`' values.
template <typename Config, typename Settings>
Config toConfig(const std::vector<scenario::SettingField<Settings>>& fields,
                const Settings& settings) {
  Config config = Config::__getDefault__();
  dynamic_reconfigure::Config msg;
  config.__toMessage__(msg);
  forEachCfgField(fields, msg, [&settings](const auto& field, auto& value) {
    using Value = std::decay_t<decltype(value)>;
    const double v = field.get(settings);
    if constexpr (std::is_floating_point_v<Value>)
      value = v;
    else
      value = static_cast<Value>(std::lround(v));  // int and bool parameters
  });
  config.__fromMessage__(msg);
  return config;
}

// `settings` with the config's values.
template <typename Config, typename Settings>
Settings fromConfig(const std::vector<scenario::SettingField<Settings>>& fields,
                    const Config& config, Settings settings) {
  dynamic_reconfigure::Config msg;
  config.__toMessage__(msg);
  forEachCfgField(fields, msg, [&settings](const auto& field, const auto& value) {
    field.set(settings, static_cast<double>(value));
  });
  return settings;
}

template <typename Config, typename Settings>
class LiveSettings {
 public:
  using Check = std::function<std::optional<scenario::SettingProblem>(const Settings&)>;
  using Apply = std::function<void(const Settings&)>;

  LiveSettings(const ros::NodeHandle& private_nh,
               std::vector<scenario::SettingField<Settings>> fields, const Settings& loaded,
               Check check, Apply apply)
      : fields_(std::move(fields)),
        current_(loaded),
        check_(std::move(check)),
        apply_(std::move(apply)),
        server_(mutex_, private_nh) {
    // The server came up with the .cfg defaults (or stale values of an earlier run on the
    // parameter server): replace them with the loaded settings before any request counts.
    // setCallback then calls onRequest with exactly those: no change, so `apply` is never
    // called while the owner is still being built.
    server_.updateConfig(toConfig<Config>(fields_, current_));
    server_.setCallback([this](Config& config, uint32_t) { onRequest(config); });
  }

 private:
  void onRequest(Config& config) {
    const Settings candidate = fromConfig(fields_, config, current_);
    if (const std::optional<scenario::SettingProblem> problem = check_(candidate)) {
      ROS_WARN("%s: live change rejected: %s; keeping the old values",
               ros::this_node::getName().c_str(), problem->text().c_str());
      config = toConfig<Config>(fields_, current_);
      return;
    }
    const std::string changes = scenario::describeChanges(fields_, current_, candidate);
    if (changes.empty()) return;
    ROS_INFO("%s: live change: %s", ros::this_node::getName().c_str(), changes.c_str());
    current_ = candidate;
    apply_(current_);
  }

  std::vector<scenario::SettingField<Settings>> fields_;
  Settings current_;
  Check check_;
  Apply apply_;
  boost::recursive_mutex mutex_;  // the server's; given so that updateConfig is safe
  dynamic_reconfigure::Server<Config> server_;
};

}  // namespace mvpc::ros_adapters
