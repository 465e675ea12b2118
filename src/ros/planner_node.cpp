// planner_node: the receding-horizon planner live (DESIGN.md). Every dt from the run's
// epoch it takes every robot's latest pose, predicts its start state for the instant the
// next plans take effect, runs the round (~round: the round planner, round_planner.h) and
// publishes each robot's plan.
//
//   centralised (default): one node plans every robot in decision order.
//   distributed (~mode:=distributed ~robot_id:=<id>): one node per robot; it waits, up to
//     ~wait_budget x dt, for the new plans of the robots before it in the order and
//     publishes its shifted previous plan (4.18) if one is late.
//
// The run protocol is run::RunCoordinator's (run_coordinator.h): arming, /start or
// ~auto_start, the epoch t0 = start + dt (the plans of step k take effect at t0 + k dt),
// resuming after a restart, the distributed wait. How the epoch travels from the leader
// (the centralised node, or the first robot's in the priority order) on /run_epoch and
// the parameter server: run_start.h. What the node takes in: measured_fleet.h; what it
// publishes (plans expire ~plan_lifetime x dt after they take effect): plan_output.h.
// The leader also latches the scenario on /scenario (ScenarioInfo).
//
// The time budgets (~max_cpu_time, ~robot_time_budget, ~round_time_budget) can be tuned
// live (live_settings.h, cfg/Planner.cfg); a change applies from the next round.
#include <ros/ros.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "live_settings.h"
#include "measured_fleet.h"
#include "mvpc_testbed/PlannerConfig.h"
#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/run/run_coordinator.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "plan_output.h"
#include "planner_node_settings.h"
#include "run_start.h"
#include "scenario_conversions.h"

namespace mvpc::ros_adapters {
namespace {

double now() { return ros::Time::now().toSec(); }

// From now until `t` (s), at least 1 ms: a timer for an instant that has passed fires at once.
ros::Duration until(double t) {
  return std::max(ros::Time(t) - ros::Time::now(), ros::Duration(1e-3));
}

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : scenario_(loadScenarioParam(pnh)),
        settings_(loadPlannerSettings(pnh, scenario_)),
        leader_(isLeader(settings_, scenario_)),
        planner_(planner::makeRoundPlanner(scenario_, settings_.options)),
        run_(runSettings(settings_, dt())),
        diagnostics_(nh),
        output_(nh, plannedRobots(settings_, scenario_), settings_, dt(), diagnostics_.updater()),
        fleet_(nh, scenario_, settings_, diagnostics_.updater()),
        live_(pnh, planner::timeBudgetFields(), settings_.options, budgetCheck(dt()),
              [this](const planner::PlannerOptions& o) { planner_->setTimeBudgets(o); }),
        nh_(nh),
        start_(
            nh, leader_, run_, [this] { return fleet_.fixes(); },
            [this](const ros::Time& t0) { begin(t0); }) {
    for (const scenario::Robot& r : scenario_.robots)
      if (settings_.distributed && r.id != settings_.robot_id)
        subs_.push_back(nh.subscribe<mvpc_testbed::RobotPlan>(
            "/robot_" + std::to_string(r.id) + "/plan", 10,
            [this, id = r.id](const mvpc_testbed::RobotPlanConstPtr& m) { onPlan(id, *m); }));
    if (leader_) publishScenario(nh, pnh);
    ROS_INFO(
        "planner_node: %s%s, %s round, scenario %s: %zu robots, dt %.3f s, H %d, n_conn %d, "
        "eta_d %.3f m; %s",
        settings_.distributed ? "distributed, robot " : "centralised",
        settings_.distributed ? std::to_string(settings_.robot_id).c_str() : "",
        planner::roundKindName(settings_.options.round).c_str(), scenario_.source.c_str(),
        scenario_.robots.size(), dt(), scenario_.planner.horizon, scenario_.planner.n_conn,
        scenario_.planner.eta_d,
        leader_ ? (settings_.auto_start ? "starts once armed" : "starts on /start once armed")
                : "starts on the leader's /run_epoch");
  }

 private:
  double dt() const { return scenario_.planner.dt; }
  // Distributed mode plans its own robot by the sequential round's parts (the loader
  // refuses another round with it).
  planner::SequentialPlanner& sequential() {
    auto* planner = dynamic_cast<planner::SequentialPlanner*>(planner_.get());
    MVPC_CHECK_MSG(planner != nullptr, "distributed mode without the sequential round");
    return *planner;
  }
  ros::Time stepStamp(long step) const { return epoch_ + ros::Duration(step * dt()); }

  // The scenario as run and the settings in force, latched on /scenario for every bag to
  // describe its own run.
  void publishScenario(ros::NodeHandle& nh, const ros::NodeHandle& pnh) {
    scenario_pub_ = nh.advertise<mvpc_testbed::ScenarioInfo>("/scenario", 1, true);
    scenario_pub_.publish(toScenarioInfo(scenario_, privateParamTexts(pnh)));
  }

  void onPlan(int id, const mvpc_testbed::RobotPlan& msg) {
    plan::ScheduledPlan scheduled;
    const plan::RobotPlan& plan = scheduled.plan;
    std::string error;
    if (msg.robot_id != id)
      error = "robot_id " + std::to_string(msg.robot_id) + " on the topic of robot " +
              std::to_string(id);
    else if (fromMsg(msg, &scheduled, &error) && plan.horizon() != scenario_.planner.horizon)
      error = "horizon " + std::to_string(plan.horizon()) + ", scenario's is " +
              std::to_string(scenario_.planner.horizon);
    if (error.empty() && !sequential().hasRobot(id)) error = "it dropped out";
    if (!error.empty()) {
      ROS_WARN_THROTTLE(2.0, "planner_node: plan of robot %d rejected: %s", id, error.c_str());
      return;
    }
    sequential().recordPlan(plan);
    run_.planReceived(id, plan.step);
    act(run_.poll(now()));
  }

  // Plans the first step at once, then a round every dt (planStep).
  void begin(const ros::Time& t0) {
    epoch_ = t0;
    const long first = run_.stepToPlan(now());
    ROS_INFO("planner_node: run epoch t0 = %.3f s; planning from step %ld (t0 + %.1f s)",
             t0.toSec(), first, first * dt());
    planStep(first);
  }

  std::map<int, plan::RobotState> startStates(long step) {
    // Robots held by the emergency stop follow no plan: everyone plans, and falls back,
    // from rest where they stand (the plans before this step no longer describe them).
    if (fleet_.estop()) planner_->forgetPlansBefore(step);
    return fleet_.startStates(*planner_, stepStamp(step), [this](long k) { return stepStamp(k); });
  }

  // Plans step `step`, setting the next round's timer for when this step takes effect.
  // Distributed: the own plan waits for the predecessors' (its deadline is a timer).
  void planStep(long step) {
    round_timer_ = nh_.createTimer(
        until(run_.nextRoundTime()),
        [this](const ros::TimerEvent&) { planStep(run_.stepToPlan(now())); }, true);
    if (settings_.distributed) {
      pending_start_ = startStates(step);
      // The own robot dropped out: no plan of it any more (its follower stops).
      if (!sequential().hasRobot(settings_.robot_id)) return;
      // One still waiting is answered (fallback) by openWait.
      act(run_.openWait(step, sequential().decisionOrder(step, pending_start_), now()));
      deadline_timer_ = nh_.createTimer(
          until(*run_.deadline()), [this](const ros::TimerEvent&) { act(run_.poll(now())); }, true);
      act(run_.poll(now()));
      return;
    }
    const planner::RoundReport report = planner_->plan(step, startStates(step));
    for (int id : report.braking_for_dropped)
      ROS_WARN(
          "planner_node: robot %d step %ld: its plan in force enters the disc of a robot "
          "that dropped out: braking to rest along its path",
          id, step);
    for (const auto& [id, plan] : planner_->plans())
      output_.publishSolved(plan, planner_->solveStats(id), stepStamp(plan.step));
    output_.reportRound(report.step, report.wall_ms, report.fallbacks, planner_->plans());
  }

  // Distributed: the wait's decision for the own plan (none once the own robot dropped out).
  void act(const run::WaitDecision& decision) {
    if (!sequential().hasRobot(settings_.robot_id)) return;
    if (decision.kind == run::WaitDecision::Kind::kPlan) planOwn(decision.step);
    if (decision.kind == run::WaitDecision::Kind::kFallBack)
      publishOwnFallback(decision.step, decision.reason);
  }

  // Solves the own robot against the predecessors' new plans for the step.
  void planOwn(long step) {
    planner::SequentialPlanner& planner = sequential();
    std::map<int, plan::RobotPlan> fresh;
    for (int id : planner.decisionOrder(step, pending_start_)) {
      if (id == settings_.robot_id) break;
      MVPC_CHECK_MSG(planner.plan(id).step == step, "robot " + std::to_string(id) +
                                                        "'s plan is not for step " +
                                                        std::to_string(step) + ", the wait's");
      fresh.emplace(id, planner.plan(id));
    }
    const auto t0 = ros::WallTime::now();
    const auto previous = planner.shiftedPlans(step, pending_start_);
    const planner::PlanOutcome own = planner.planRobot(
        settings_.robot_id, step, pending_start_.at(settings_.robot_id), fresh, previous);
    planner.recordPlan(own.plan, own.stats);
    output_.publishSolved(own.plan, own.stats, stepStamp(step));
    output_.reportRound(step, (ros::WallTime::now() - t0).toSec() * 1e3, own.plan.fallback ? 1 : 0,
                        planner.plans());
  }

  void publishOwnFallback(long step, const std::string& why) {
    plan::RobotPlan own = sequential().shiftedPlans(step, pending_start_).at(settings_.robot_id);
    own.fallback = true;
    planner::SolveStats stats;
    stats.failure = why;
    sequential().recordPlan(own, stats);
    output_.publish(own, stats, stepStamp(step));
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d step %ld: %s; keeping the shifted plan (4.18)",
                      own.robot_id, step, why.c_str());
  }

  scenario::Scenario scenario_;
  PlannerNodeSettings settings_;
  bool leader_;                                     // latches /run_epoch and /scenario
  std::unique_ptr<planner::RoundPlanner> planner_;  // settings_.options.round's
  run::RunCoordinator run_;
  NodeDiagnostics diagnostics_;
  PlanOutput output_;
  MeasuredFleet fleet_;
  LiveSettings<mvpc_testbed::PlannerConfig, planner::PlannerOptions> live_;  // the budgets
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher scenario_pub_;
  ros::Timer round_timer_, deadline_timer_;
  ros::Time epoch_;  // t0 as stamped and published (run_'s, to the ns)
  std::map<int, plan::RobotState> pending_start_;  // distributed: of the waiting step
  RunStart start_;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNodeOf<PlannerNode>(argc, argv, "planner");
}
