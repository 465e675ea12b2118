#include "mvpc_testbed/planner/planner_options.h"

namespace mvpc::planner {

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
