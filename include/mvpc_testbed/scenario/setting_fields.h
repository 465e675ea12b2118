// Numeric settings of a plain settings struct as a table: each field's name and inclusive
// bounds, and how to read and write it. A module's table is the one place those bounds
// live: its loader (refusing to start), live tuning (rejecting a change; the .cfg files
// mirror the bounds) and the change log all go through it.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "mvpc_testbed/scenario/yaml_reader.h"

namespace mvpc::scenario {

// What is wrong with one setting, e.g. {"along/kp", 120, "is outside [0, 100]"}, in parts
// so that a loader can name the parameter or file its own way.
struct SettingProblem {
  std::string name;
  double value = 0.0;
  std::string what;
  std::string valueAndWhat() const { return formatNumber(value) + " " + what; }
  std::string text() const { return name + " = " + valueAndWhat(); }
};

template <typename Settings>
struct SettingField {
  std::string name;             // as in the node's YAML file (a/b or a.b); the .cfg uses a_b
  double min = 0.0, max = 0.0;  // inclusive
  std::function<double(const Settings&)> get;
  std::function<void(Settings&, double)> set;
};

// A field from a generic accessor `[](auto& s) -> auto& { return s.member; }`, which serves
// both the const read and the write; double, int and bool members alike.
template <typename Settings, typename Access>
SettingField<Settings> settingField(std::string name, double min, double max, Access access) {
  using Member = std::decay_t<decltype(access(std::declval<Settings&>()))>;
  return {std::move(name), min, max,
          [access](const Settings& s) { return static_cast<double>(access(s)); },
          [access](Settings& s, double v) { access(s) = static_cast<Member>(v); }};
}

// The first field of `s` that is not finite or lies outside its bounds.
template <typename Settings>
std::optional<SettingProblem> checkBounds(const std::vector<SettingField<Settings>>& fields,
                                          const Settings& s) {
  for (const SettingField<Settings>& f : fields) {
    const double v = f.get(s);
    if (!std::isfinite(v) || v < f.min || v > f.max)
      return SettingProblem{
          f.name, v, "is outside [" + formatNumber(f.min) + ", " + formatNumber(f.max) + "]"};
  }
  return std::nullopt;
}

// "name old -> new" for every field that differs, joined by ", "; empty when none does.
template <typename Settings>
std::string describeChanges(const std::vector<SettingField<Settings>>& fields,
                            const Settings& before, const Settings& after) {
  std::string text;
  for (const SettingField<Settings>& f : fields) {
    const double old_value = f.get(before), new_value = f.get(after);
    if (old_value == new_value) continue;
    text += (text.empty() ? "" : ", ") + f.name + " " + formatNumber(old_value) + " -> " +
            formatNumber(new_value);
  }
  return text;
}

}  // namespace mvpc::scenario
