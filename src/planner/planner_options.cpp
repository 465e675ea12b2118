#include "mvpc_testbed/planner/planner_options.h"

#include <utility>

#include "mvpc_testbed/check/check.h"

namespace mvpc::planner {

namespace {
const std::vector<std::pair<RoundKind, std::string>> kRoundKinds = {
    {RoundKind::kSequential, "sequential"},
    {RoundKind::kJoint, "joint"},
};
}  // namespace

std::string roundKindName(RoundKind kind) {
  for (const auto& [k, name] : kRoundKinds)
    if (k == kind) return name;
  MVPC_CHECK_MSG(false, "round kind without a name");
  return {};
}

std::vector<std::string> roundKindNames() {
  std::vector<std::string> names;
  for (const auto& entry : kRoundKinds) names.push_back(entry.second);
  return names;
}

std::string expectedRoundKinds() {
  std::string text = "expected ";
  const std::vector<std::string> names = roundKindNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

std::optional<RoundKind> roundKindNamed(const std::string& name) {
  for (const auto& [kind, n] : kRoundKinds)
    if (n == name) return kind;
  return std::nullopt;
}

std::vector<scenario::SettingField<PlannerOptions>> timeBudgetFields() {
  using scenario::settingField;
  using O = PlannerOptions;
  return {
      settingField<O>(
          "max_cpu_time", 1e-3, 60.0, [](auto& o) -> auto& { return o.max_cpu_time; }),
      settingField<O>(
          "robot_time_budget", 1e-3, 60.0, [](auto& o) -> auto& { return o.robot_time_budget; }),
      // x dt; above 1 the plans would go out after they take effect.
      settingField<O>(
          "round_time_budget", 0.1, 1.0, [](auto& o) -> auto& { return o.round_time_budget; }),
  };
}

std::optional<scenario::SettingProblem> checkTimeBudgets(const PlannerOptions& options, double dt) {
  if (auto problem = scenario::checkBounds(timeBudgetFields(), options)) return problem;
  // A round comes every dt: neither one NLP nor one robot may take longer.
  const auto within_step = [dt](const char* name, double value) {
    return value <= dt
               ? std::nullopt
               : std::optional<scenario::SettingProblem>(scenario::SettingProblem{
                     name, value,
                     "s must be at most the scenario's dt = " + scenario::formatNumber(dt) + " s"});
  };
  if (auto problem = within_step("max_cpu_time", options.max_cpu_time)) return problem;
  return within_step("robot_time_budget", options.robot_time_budget);
}

void copyTimeBudgets(const PlannerOptions& from, PlannerOptions* to) {
  for (const scenario::SettingField<PlannerOptions>& f : timeBudgetFields())
    f.set(*to, f.get(from));
}

}  // namespace mvpc::planner
