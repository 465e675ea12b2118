#include "planner_node_settings.h"

#include <string>
#include <vector>

#include "mvpc_testbed/PlannerConfig.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"

#include "node_diagnostics.h"
#include "node_params.h"

namespace mvpc::ros_adapters {

std::function<std::optional<scenario::SettingProblem>(const planner::PlannerOptions&)> budgetCheck(
    double dt) {
  return [dt](const planner::PlannerOptions& o) { return planner::checkTimeBudgets(o, dt); };
}

// Every private parameter loadPlannerSettings reads (an unknown one is refused).
const std::vector<std::string> kPlannerParams = {"scenario_file",     "mode",
                                                 "robot_id",          "round",
                                                 "auto_start",        "pose_timeout",
                                                 "drop_timeout",      "start_tolerance",
                                                 "projection_window", "goal_tolerance",
                                                 "wait_budget",       "plan_lifetime",
                                                 "round_warn",        "fallback_warn_rounds"};

PlannerNodeSettings loadPlannerSettings(const ros::NodeHandle& pnh, const scenario::Scenario& sc) {
  scenario::requireCoordination(sc);  // a pair that can never pass each other: refuse to start
  refuseUnknownParams(pnh,
                      namesOf({kPlannerParams, settingNames(planner::timeBudgetFields()),
                               kStampCheckParams, kDiagnosticsParams}),
                      reconfigureParamNames<mvpc_testbed::PlannerConfig>());
  PlannerNodeSettings s;
  const std::string mode = pnh.param<std::string>("mode", "centralised");
  if (mode != "centralised" && mode != "distributed")
    throw ParameterError("parameter " + pnh.resolveName("mode") + " = '" + mode +
                         "': expected centralised or distributed");
  s.distributed = mode == "distributed";
  if (s.distributed) s.robot_id = loadRobotIdParam(pnh, sc);
  const std::string round =
      pnh.param<std::string>("round", planner::roundKindName(s.options.round));
  const auto round_kind = planner::roundKindNamed(round);
  if (!round_kind)
    throw ParameterError("parameter " + pnh.resolveName("round") + " = '" + round +
                         "': " + planner::expectedRoundKinds());
  // One node plans one robot in distributed mode: only the sequential round splits so.
  if (s.distributed && *round_kind != planner::RoundKind::kSequential)
    throw ParameterError("parameter " + pnh.resolveName("round") + " = '" + round + "' needs " +
                         pnh.resolveName("mode") + " = centralised: one node must see every robot");
  s.options.round = *round_kind;
  // Distributed nodes must agree on the order from what each of them knows for sure.
  const scenario::OrderPolicy policy = sc.planner.order.policy;
  if (s.distributed && policy != scenario::OrderPolicy::kGiven &&
      policy != scenario::OrderPolicy::kRandom)
    throw ParameterError("scenario " + sc.source + ": planner.order '" +
                         scenario::orderPolicyName(policy) + "' needs " + pnh.resolveName("mode") +
                         " = centralised (distributed nodes take given or random)");
  s.auto_start = pnh.param("auto_start", s.auto_start);
  s.pose_timeout = loadBoundedParam(pnh, "pose_timeout", s.pose_timeout, 1e-3, 10.0);
  // Past the pose timeout: a robot is frozen first, and drops out only if it stays unseen.
  s.drop_timeout = loadBoundedParam(pnh, "drop_timeout", s.drop_timeout, s.pose_timeout, 600.0);
  if (s.drop_timeout <= s.pose_timeout)
    throw ParameterError("parameter " + pnh.resolveName("drop_timeout") + " = " +
                         std::to_string(s.drop_timeout) + " must exceed " +
                         pnh.resolveName("pose_timeout") + " = " + std::to_string(s.pose_timeout));
  s.start_tolerance = loadBoundedParam(pnh, "start_tolerance", s.start_tolerance, 1e-3, 1.0);
  s.projection_window = loadBoundedParam(pnh, "projection_window", s.projection_window, 0.01, 5.0);
  s.goal_tolerance = loadBoundedParam(pnh, "goal_tolerance", s.goal_tolerance, 1e-4, 0.2);
  s.wait_budget = loadBoundedParam(pnh, "wait_budget", s.wait_budget, 0.05, 0.95);
  // At least one step, or every plan would expire before the next replaces it.
  s.plan_lifetime = loadBoundedParam(pnh, "plan_lifetime", s.plan_lifetime, 1.0,
                                     static_cast<double>(sc.planner.horizon));
  s.options =
      loadSettingParams(pnh, planner::timeBudgetFields(), s.options, budgetCheck(sc.planner.dt));
  s.round_warn = loadBoundedParam(pnh, "round_warn", s.round_warn, 0.01, 1.0);
  s.fallback_warn_rounds = static_cast<int>(
      loadBoundedParam(pnh, "fallback_warn_rounds", s.fallback_warn_rounds, 0, 1000));
  s.pose_stamps = loadStampCheckSettings(pnh, s.pose_stamps);
  if (s.pose_stamps.latency_budget > s.pose_timeout)
    throw ParameterError("parameter " + pnh.resolveName("latency_budget") + " = " +
                         std::to_string(s.pose_stamps.latency_budget) + " must not exceed " +
                         pnh.resolveName("pose_timeout") + " = " + std::to_string(s.pose_timeout));
  return s;
}

bool isLeader(const PlannerNodeSettings& settings, const scenario::Scenario& scenario) {
  return !settings.distributed || settings.robot_id == scenario.planner.order.ids.front();
}

std::vector<int> plannedRobots(const PlannerNodeSettings& settings,
                               const scenario::Scenario& scenario) {
  return settings.distributed ? std::vector<int>{settings.robot_id} : scenario.robotIds();
}

run::RunSettings runSettings(const PlannerNodeSettings& settings, double dt) {
  run::RunSettings run;
  run.dt = dt;
  run.auto_start = settings.auto_start;
  run.pose_timeout = settings.pose_timeout;
  run.start_tolerance = settings.start_tolerance;
  run.wait_budget = settings.wait_budget;
  run.own_robot = settings.distributed ? settings.robot_id : -1;
  return run;
}

}  // namespace mvpc::ros_adapters
