#include "plan_output.h"

#include <limits>
#include <string>

#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/eval/statistics.h"
#include "node_diagnostics.h"
#include "plan_conversions.h"
#include "solve_stats_conversions.h"

namespace mvpc::ros_adapters {
namespace {

void addRoundStatus(diagnostic_updater::Updater& updater, const run::RoundLog& rounds, double dt,
                    double round_warn, int fallback_warn_rounds) {
  updater.add("round", [&rounds, dt, round_warn,
                        fallback_warn_rounds](DiagnosticStatusWrapper& status) {
    const run::RoundLog::Round& last = rounds.last();
    if (last.step < 0) {
      summarise(status, health::Level::kOk, "waiting for the run to start");
      return;
    }
    const run::RoundLog::Streak streak = rounds.longestFallbackStreak();
    const double dt_ms = 1e3 * dt;
    const health::Level time_level = health::levelAbove(last.wall_ms, round_warn * dt_ms, dt_ms);
    const health::Level fallback_level = health::levelAbove(
        streak.rounds, fallback_warn_rounds, std::numeric_limits<double>::infinity());
    summarisef(status, time_level, "step %ld: %.1f ms (dt %.0f ms)", last.step, last.wall_ms,
               dt_ms);
    if (fallback_level != health::Level::kOk)
      mergeSummary(status, fallback_level,
                   "robot " + std::to_string(streak.robot_id) + " kept its shifted plan " +
                       std::to_string(streak.rounds) + " rounds in a row");
    status.add("step", last.step);
    status.addf("round time (ms)", "%.1f", last.wall_ms);
    status.addf("warn above (ms)", "%.1f", round_warn * dt_ms);
    status.add("fallbacks in the round", last.fallbacks);
    status.add("fallbacks since the start", rounds.fallbacks());
    status.add("most fallbacks in a row", streak.rounds);
  });
}

}  // namespace

PlanOutput::PlanOutput(ros::NodeHandle& nh, const std::vector<int>& robot_ids,
                       const PlannerNodeSettings& settings, double dt,
                       diagnostic_updater::Updater& updater)
    : settings_(settings), dt_(dt) {
  for (int id : robot_ids)
    publishers_[id] =
        nh.advertise<mvpc_testbed::RobotPlan>("/robot_" + std::to_string(id) + "/plan", 1, true);
  addRoundStatus(updater, rounds_, dt, settings.round_warn, settings.fallback_warn_rounds);
}

void PlanOutput::publish(const plan::RobotPlan& plan, const planner::SolveStats& stats,
                         const ros::Time& stamp) {
  if (ros::Time::now() > stamp)
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d's plan for step %ld is %.3f s late",
                      plan.robot_id, plan.step, (ros::Time::now() - stamp).toSec());
  rounds_.planPublished(plan.robot_id, plan.fallback);
  mvpc_testbed::RobotPlan msg =
      toMsg(plan, stamp, stamp + ros::Duration(settings_.plan_lifetime * dt_));
  setSolveStats(stats, &msg);
  publishers_.at(plan.robot_id).publish(msg);
}

void PlanOutput::publishSolved(const plan::RobotPlan& plan, const planner::SolveStats& stats,
                               const ros::Time& stamp) {
  publish(plan, stats, stamp);
  if (plan.fallback && plan.solve_path == plan::SolvePath::kFallback)
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d step %ld: keeping the shifted plan (4.18): %s",
                      plan.robot_id, plan.step, stats.failure.c_str());
}

void PlanOutput::reportRound(long step, double wall_ms, int fallbacks,
                             const std::map<int, plan::RobotPlan>& plans) {
  if (wall_ms > 1e3 * dt_)
    ROS_WARN_THROTTLE(2.0, "planner_node: step %ld took %.0f ms, longer than dt", step, wall_ms);
  ROS_DEBUG("planner_node: step %ld planned in %.1f ms, %d fallback(s)", step, wall_ms, fallbacks);
  bool all_at_goal = true;
  for (const auto& [id, plan] : plans)
    all_at_goal = all_at_goal && plan.solve_path == plan::SolvePath::kAtGoal;
  if (!rounds_.roundDone({step, wall_ms, fallbacks}, all_at_goal)) return;
  const std::vector<double>& ms = rounds_.roundTimes();
  ROS_INFO(
      "planner_node: every robot at its goal at step %ld (t0 + %.1f s); %s round "
      "time median %.1f ms, p99 %.1f ms, max %.1f ms over %zu rounds",
      step, step * dt_, settings_.distributed ? "own" : "whole", eval::percentile(ms, 0.5),
      eval::percentile(ms, 0.99), eval::percentile(ms, 1.0), ms.size());
}

}  // namespace mvpc::ros_adapters
