// planner_node's settings: one struct with its defaults, and the loader that reads and
// checks every one of them, refusing to start with a message naming the parameter.
#pragma once

#include <ros/node_handle.h>

#include <functional>
#include <optional>
#include <vector>

#include "mvpc_testbed/health/stamp_check.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/run/run_coordinator.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::ros_adapters {

struct PlannerNodeSettings {
  bool distributed = false;         // ~mode: centralised | distributed
                                    // (~round: options.round; distributed: sequential)
  int robot_id = -1;                // ~robot_id: the robot a distributed node plans
  bool auto_start = false;          // start once armed, without waiting for /start
  double pose_timeout = 0.5;        // s: older poses do not arm the run (and are warned of);
                                    // no shorter than the followers' (a dropped robot's
                                    // obstacle grows by s_max x pose_timeout + braking)
  double drop_timeout = 10.0;       // s without a pose: the robot drops out of the run
                                    // (planner/drop_out.h); > pose_timeout
  double start_tolerance = 0.10;    // m: a robot this close to its path start is ready
  double projection_window = 0.3;   // m either side of the last progress along the path
  double goal_tolerance = 0.02;     // m and m/s: this near the goal at rest counts as there
  double wait_budget = 0.6;         // x dt: distributed wait for earlier robots' plans
  double plan_lifetime = 2.5;       // x dt: a plan expires this long after it takes effect
  planner::PlannerOptions options;  // ~max_cpu_time, ~robot_time_budget, ~round_time_budget
  // Diagnostics: a round longer than round_warn x dt is WARN, longer than dt ERROR (its
  // plans are late); a robot that kept its shifted plan (4.18) more than
  // fallback_warn_rounds rounds in a row is WARN. Poses older than the stamp check's
  // latency_budget on arrival, or last seen longer ago, are WARN; ahead of this clock by
  // more than future_tolerance WARN and dropped.
  double round_warn = 0.8;  // x dt
  int fallback_warn_rounds = 2;
  health::StampCheckSettings pose_stamps;  // latency_budget 0.2 s, future_tolerance 0.25 s
};

// Every setting from the node's private namespace. Throws ParameterError naming the
// parameter.
PlannerNodeSettings loadPlannerSettings(const ros::NodeHandle& pnh, const scenario::Scenario& sc);

// The time budgets' validator for a scenario step of dt s (the loader's and live tuning's).
std::function<std::optional<scenario::SettingProblem>(const planner::PlannerOptions&)> budgetCheck(
    double dt);

// The leader: the centralised node, or the node of the first robot in the priority order.
bool isLeader(const PlannerNodeSettings& settings, const scenario::Scenario& scenario);
// The robots whose plans the node makes: every robot, or (distributed) its own.
std::vector<int> plannedRobots(const PlannerNodeSettings& settings,
                               const scenario::Scenario& scenario);

// The run protocol's share of the settings, for a scenario step of dt s.
run::RunSettings runSettings(const PlannerNodeSettings& settings, double dt);

}  // namespace mvpc::ros_adapters
