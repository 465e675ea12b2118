// planner_node: the receding-horizon planner live (DESIGN.md). Every dt from the run's
// epoch it takes every robot's latest pose, predicts its start state for the instant the
// next plans take effect, runs the sequential round and publishes each robot's plan.
//
//   centralised (default): one node plans every robot in decision order.
//   distributed (~mode:=distributed ~robot_id:=<id>): one node per robot; it waits, up to
//     ~wait_budget x dt, for the new plans of the robots before it in the order and
//     publishes its shifted previous plan (4.18) if one is late.
//
// The run's epoch t0: once every robot has a fresh pose near its path start the planner is
// armed; it starts on /start (std_msgs/Empty), or at once with ~auto_start (simulation).
// The plans of step k take effect at t0 + k dt and are computed from t0 + (k-1) dt; step 0
// is computed when the run starts, so t0 = start + dt. The epoch is latched on /run_epoch
// (std_msgs/Time) and the scenario on /scenario (std_msgs/String) by the centralised node,
// or in distributed mode by the node of the first robot in the priority order (the leader);
// the other nodes start from the leader's /run_epoch.
//
// Plans expire ~plan_lifetime x dt after they take effect: a follower whose planner is
// gone stops then rather than drive out the whole horizon. The leader also keeps the epoch
// on the parameter server (/run_epoch), so that a planner restarted mid-run resumes it:
// once every robot has a fresh pose on its path (not all of them at their starts) it plans
// from rest where they stand, for the next step of the same epoch.
//
// The time budgets (~max_cpu_time, ~robot_time_budget, ~round_time_budget) can be tuned
// live (live_settings.h, cfg/Planner.cfg); a change applies from the next round.
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <std_msgs/Time.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "live_settings.h"
#include "mvpc_testbed/PlannerConfig.h"
#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/plan/path_progress.h"
#include "mvpc_testbed/planner/planner.h"
#include "node_diagnostics.h"
#include "node_params.h"
#include "plan_conversions.h"
#include "pose_conversions.h"
#include "solve_stats_conversions.h"

namespace mvpc::ros_adapters {
namespace {

// The run's epoch (s) on the parameter server: it outlives the node that set it.
constexpr const char* kEpochParam = "/run_epoch";

struct PlannerNodeSettings {
  bool distributed = false;         // ~mode: centralised | distributed
  int robot_id = -1;                // ~robot_id: the robot a distributed node plans
  bool auto_start = false;          // start once armed, without waiting for /start
  double pose_timeout = 0.5;        // s: older poses do not arm the run (and are warned of)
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

// The time budgets' validator for a scenario step of dt s (the loader's and live tuning's).
auto budgetCheck(double dt) {
  return [dt](const planner::PlannerOptions& o) { return planner::checkTimeBudgets(o, dt); };
}

PlannerNodeSettings loadSettings(const ros::NodeHandle& pnh, const scenario::Scenario& sc) {
  PlannerNodeSettings s;
  const std::string mode = pnh.param<std::string>("mode", "centralised");
  if (mode != "centralised" && mode != "distributed")
    throw ParameterError("parameter " + pnh.resolveName("mode") + " = '" + mode +
                         "': expected centralised or distributed");
  s.distributed = mode == "distributed";
  if (s.distributed) s.robot_id = loadRobotIdParam(pnh, sc);
  s.auto_start = pnh.param("auto_start", s.auto_start);
  s.pose_timeout = loadBoundedParam(pnh, "pose_timeout", s.pose_timeout, 1e-3, 10.0);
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

// What the node knows of one robot's measured motion.
struct MeasuredRobot {
  explicit MeasuredRobot(const scenario::Robot& r, double window)
      : robot(&r), progress(r.path, window) {}
  const scenario::Robot* robot;
  plan::PathProgress progress;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  ros::Time stamp;  // of the last accepted pose; zero: none yet
};

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : scenario_(loadScenarioParam(pnh)),
        settings_(loadSettings(pnh, scenario_)),
        planner_(scenario_, settings_.options),
        diagnostics_(nh),
        live_(pnh, planner::timeBudgetFields(), settings_.options,
              budgetCheck(scenario_.planner.dt),
              [this](const planner::PlannerOptions& o) { planner_.setTimeBudgets(o); }) {
    const std::vector<int> priority =
        scenario_.planner.order.random ? scenario_.robotIds() : scenario_.planner.order.ids;
    leader_ = !settings_.distributed || settings_.robot_id == priority.front();
    for (const scenario::Robot& r : scenario_.robots) {
      robots_.emplace(r.id, MeasuredRobot(r, settings_.projection_window));
      pose_stamps_.emplace(r.id, StampMonitor("robot " + std::to_string(r.id) + " pose",
                                              settings_.pose_stamps, FutureStamps::kDrop));
      const std::string ns = "/robot_" + std::to_string(r.id) + "/";
      pose_subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
          ns + "pose", 1,
          [this, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) { onPose(id, *m); }));
      if (!settings_.distributed || r.id == settings_.robot_id) {
        plan_pubs_[r.id] = nh.advertise<mvpc_testbed::RobotPlan>(ns + "plan", 1, true);
      } else {
        plan_subs_.push_back(nh.subscribe<mvpc_testbed::RobotPlan>(
            ns + "plan", 10,
            [this, id = r.id](const mvpc_testbed::RobotPlanConstPtr& m) { onPlan(id, *m); }));
      }
    }
    if (leader_) {
      epoch_pub_ = nh.advertise<std_msgs::Time>("/run_epoch", 1, true);
      scenario_pub_ = nh.advertise<std_msgs::String>("/scenario", 1, true);
      std_msgs::String text;
      std::ostringstream head;
      head << "# scenario " << scenario_.source << "; eta_d: " << scenario_.planner.eta_d << " m\n";
      text.data = head.str() + scenario_.text;
      scenario_pub_.publish(text);
      start_sub_ =
          nh.subscribe<std_msgs::Empty>("/start", 1, [this](const std_msgs::EmptyConstPtr&) {
            start_requested_ = true;
            tryStart();
          });
      arm_timer_ = nh.createWallTimer(ros::WallDuration(0.1),
                                      [this](const ros::WallTimerEvent&) { tryStart(); });
    } else {
      epoch_sub_ =
          nh.subscribe<std_msgs::Time>("/run_epoch", 1, [this](const std_msgs::TimeConstPtr& m) {
            if (epoch_.isZero() && !m->data.isZero()) begin(m->data);
          });
    }
    // While the emergency stop holds the robots, they do not follow their plans: the next
    // plans start from rest where they stand, so that a release resumes from the truth.
    estop_sub_ = nh.subscribe<std_msgs::Bool>("/estop", 1, [this](const std_msgs::BoolConstPtr& m) {
      if (m->data != estop_)
        ROS_WARN("planner_node: emergency stop %s",
                 m->data ? "engaged: planning from rest" : "released");
      estop_ = m->data;
    });
    nh_ = nh;
    setUpDiagnostics();
    ROS_INFO(
        "planner_node: %s%s, scenario %s: %zu robots, dt %.3f s, H %d, n_conn %d, "
        "eta_d %.3f m; %s",
        settings_.distributed ? "distributed, robot " : "centralised",
        settings_.distributed ? std::to_string(settings_.robot_id).c_str() : "",
        scenario_.source.c_str(), scenario_.robots.size(), scenario_.planner.dt,
        scenario_.planner.horizon, scenario_.planner.n_conn, scenario_.planner.eta_d,
        leader_ ? (settings_.auto_start ? "starts once armed" : "starts on /start once armed")
                : "starts on the leader's /run_epoch");
  }

 private:
  double dt() const { return scenario_.planner.dt; }
  ros::Time stepTime(long step) const { return epoch_ + ros::Duration(step * dt()); }

  void onPose(int id, const geometry_msgs::PoseStamped& msg) {
    if (!pose_stamps_.at(id).accept(msg.header.stamp)) return;
    PlanarPose pose;
    std::string error;
    if (!fromPoseMsg(msg, &pose, &error)) {
      ROS_WARN_THROTTLE(2.0, "planner_node: robot %d: pose rejected: %s", id, error.c_str());
      return;
    }
    MeasuredRobot& m = robots_.at(id);
    if (!m.stamp.isZero() && msg.header.stamp < m.stamp) {
      ROS_WARN_THROTTLE(2.0, "planner_node: robot %d: pose rejected: stamp older than the last",
                        id);
      return;
    }
    m.position = {pose.x, pose.y};
    m.progress.update(m.position);
    m.stamp = msg.header.stamp;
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
    if (!error.empty()) {
      ROS_WARN_THROTTLE(2.0, "planner_node: plan of robot %d rejected: %s", id, error.c_str());
      return;
    }
    planner_.recordPlan(plan);
    if (pending_step_ >= 0) tryPlanOwn();
  }

  // Armed once every robot has a fresh pose near its path start (a new run) or, when the
  // parameter server holds the epoch of a run already under way, near its path (resuming
  // it after a restart). *resume says which.
  bool armed(std::string* waiting_for, bool* resume) const {
    const ros::Time now = ros::Time::now();
    double epoch = 0.0;
    const bool run_under_way =
        ros::param::get(kEpochParam, epoch) && epoch > 0.0 && epoch < now.toSec();
    bool all_at_start = true;
    for (const auto& [id, m] : robots_) {
      if (m.stamp.isZero() || (now - m.stamp).toSec() > settings_.pose_timeout) {
        *waiting_for = "a fresh pose of robot " + std::to_string(id);
        return false;
      }
      const double from_start = (m.position - m.robot->start()).norm();
      const double off = run_under_way ? m.progress.offPath() : from_start;
      if (off > settings_.start_tolerance) {
        std::ostringstream why;
        why << "robot " << id << (run_under_way ? " on its path (" : " at its start (") << off
            << " m away, tolerance " << settings_.start_tolerance << " m)";
        *waiting_for = why.str();
        return false;
      }
      all_at_start = all_at_start && from_start <= settings_.start_tolerance;
    }
    *resume = run_under_way && !all_at_start;
    return true;
  }

  void tryStart() {
    if (!epoch_.isZero() || ros::Time::now().isZero()) return;  // started, or no /clock yet
    std::string waiting_for;
    bool resume = false;
    if (!armed(&waiting_for, &resume)) {
      ROS_INFO_THROTTLE(5.0, "planner_node: not armed: waiting for %s", waiting_for.c_str());
      return;
    }
    if (!settings_.auto_start && !start_requested_) {
      ROS_INFO_THROTTLE(5.0, "planner_node: armed%s; waiting for /start",
                        resume ? " to resume the run under way" : "");
      return;
    }
    arm_timer_.stop();
    ros::Time t0 = ros::Time::now() + ros::Duration(dt());
    if (resume) {
      double epoch = 0.0;
      ros::param::get(kEpochParam, epoch);
      t0.fromSec(epoch);
      ROS_WARN("planner_node: resuming the run of epoch %.3f s from where the robots stand", epoch);
    } else {
      ros::param::set(kEpochParam, t0.toSec());
    }
    std_msgs::Time msg;
    msg.data = t0;
    epoch_pub_.publish(msg);
    begin(t0);
  }

  // The first step is planned at once (step 0, or on joining or resuming a run under way
  // the next step); then a round every dt in phase with the epoch: the one for step k
  // starts at t0 + (k-1) dt.
  void begin(const ros::Time& t0) {
    if (ros::Time::now().isZero()) {  // a follower node may hear the epoch before /clock
      pending_epoch_ = t0;
      epoch_wait_ =
          nh_.createWallTimer(ros::WallDuration(0.01), [this](const ros::WallTimerEvent&) {
            if (!ros::Time::now().isZero() && epoch_.isZero()) {
              epoch_wait_.stop();
              begin(pending_epoch_);
            }
          });
      return;
    }
    epoch_ = t0;
    const long first =
        std::max(0L, std::lround(std::floor((ros::Time::now() - epoch_).toSec() / dt())) + 1);
    ROS_INFO("planner_node: run epoch t0 = %.3f s; planning from step %ld (t0 + %.1f s)",
             t0.toSec(), first, first * dt());
    planStep(first);
    // The round of step first + 1 starts when step `first` takes effect.
    const ros::Duration to_next = stepTime(first) - ros::Time::now();
    round_timer_ = nh_.createTimer(
        std::max(to_next, ros::Duration(1e-3)), [this](const ros::TimerEvent&) { startRounds(); },
        true);
  }

  void startRounds() {
    const long next =
        std::lround(std::floor((ros::Time::now() - epoch_).toSec() / dt() + 1e-6)) + 1;
    planStep(next);
    round_timer_ = nh_.createTimer(ros::Duration(dt()), [this](const ros::TimerEvent& e) {
      planStep(std::lround((e.current_expected - epoch_).toSec() / dt()) + 1);
    });
  }

  // Start states at the instant step `step` takes effect. A robot whose pose is stale
  // (or that was never seen) is frozen: held at rest where it was last seen, so the
  // others plan around it; it thaws when a fresh pose arrives.
  std::map<int, plan::RobotState> startStates(long step) {
    const ros::Time at = stepTime(step);
    std::map<int, plan::RobotState> start;
    for (const auto& [id, m] : robots_) {
      const bool stale =
          m.stamp.isZero() || (ros::Time::now() - m.stamp).toSec() > settings_.pose_timeout;
      if (stale != planner_.frozen(id)) {
        if (stale)
          ROS_WARN("planner_node: robot %d: %s: frozen where last seen", id,
                   m.stamp.isZero() ? "no pose yet" : "pose stale");
        else
          ROS_INFO("planner_node: robot %d: fresh pose again: planned again", id);
        planner_.setFrozen(id, stale);
      }
      const auto plan = planner_.plans().find(id);
      const bool follows_plan = plan != planner_.plans().end() && !estop_ && !stale;
      start[id] =
          plan::predictStart(*m.robot, follows_plan ? &plan->second : nullptr,
                             follows_plan ? stepTime(plan->second.step).toSec() : 0.0,
                             m.progress.u(), m.stamp.toSec(), at.toSec(), settings_.goal_tolerance);
    }
    return start;
  }

  void planStep(long step) {
    if (settings_.distributed) {
      if (pending_step_ >= 0)
        publishOwnFallback("still waiting for step " + std::to_string(pending_step_));
      pending_step_ = step;
      pending_start_ = startStates(step);
      const ros::Duration budget(settings_.wait_budget * dt());
      deadline_timer_ = nh_.createTimer(
          budget,
          [this, step](const ros::TimerEvent&) {
            if (pending_step_ == step) publishOwnFallback("earlier robots' plans late");
          },
          true);
      tryPlanOwn();
      return;
    }
    const planner::RoundReport report = planner_.plan(step, startStates(step));
    for (const auto& [id, plan] : planner_.plans()) {
      const planner::SolveStats& stats = planner_.solveStats(id);
      publish(plan, stats);
      if (plan.fallback && plan.solve_path == plan::SolvePath::kFallback)
        ROS_WARN_THROTTLE(2.0,
                          "planner_node: robot %d step %ld: keeping the shifted plan (4.18): %s",
                          id, step, stats.failure.c_str());
    }
    reportRound(report.step, report.wall_ms, report.fallbacks);
  }

  // Distributed: solve once every robot before this one has its plan for the step.
  void tryPlanOwn() {
    const long step = pending_step_;
    const std::vector<int> order = planner_.decisionOrder(step);
    std::map<int, plan::RobotPlan> fresh;
    for (int id : order) {
      if (id == settings_.robot_id) break;
      const auto plan = planner_.plans().find(id);
      if (plan == planner_.plans().end() || plan->second.step != step) return;  // not yet
      fresh.emplace(id, plan->second);
    }
    pending_step_ = -1;
    deadline_timer_.stop();
    const auto t0 = ros::WallTime::now();
    const auto previous = planner_.shiftedPlans(step, pending_start_);
    const planner::PlanOutcome own = planner_.planRobot(
        settings_.robot_id, step, pending_start_.at(settings_.robot_id), fresh, previous);
    planner_.recordPlan(own.plan, own.stats);
    publish(own.plan, own.stats);
    if (own.plan.fallback && own.plan.solve_path == plan::SolvePath::kFallback)
      ROS_WARN_THROTTLE(2.0, "planner_node: robot %d step %ld: keeping the shifted plan (4.18): %s",
                        own.plan.robot_id, step, own.stats.failure.c_str());
    reportRound(step, (ros::WallTime::now() - t0).toSec() * 1e3, own.plan.fallback ? 1 : 0);
  }

  void publishOwnFallback(const std::string& why) {
    const long step = pending_step_;
    pending_step_ = -1;
    const int id = settings_.robot_id;
    const auto previous = planner_.shiftedPlans(step, pending_start_);
    plan::RobotPlan own = previous.at(id);
    own.fallback = true;
    planner::SolveStats stats;
    stats.failure = why;
    planner_.recordPlan(own, stats);
    publish(own, stats);
    ROS_WARN_THROTTLE(2.0, "planner_node: robot %d step %ld: %s; keeping the shifted plan (4.18)",
                      id, step, why.c_str());
  }

  void publish(const plan::RobotPlan& plan, const planner::SolveStats& stats) {
    const ros::Time stamp = stepTime(plan.step);
    if (ros::Time::now() > stamp)
      ROS_WARN_THROTTLE(2.0, "planner_node: robot %d's plan for step %ld is %.3f s late",
                        plan.robot_id, plan.step, (ros::Time::now() - stamp).toSec());
    int& in_a_row = consecutive_fallbacks_[plan.robot_id];
    in_a_row = plan.fallback ? in_a_row + 1 : 0;
    fallbacks_ += plan.fallback ? 1 : 0;
    mvpc_testbed::RobotPlan msg =
        toMsg(plan, stamp, stamp + ros::Duration(settings_.plan_lifetime * dt()));
    setSolveStats(stats, &msg);
    plan_pubs_.at(plan.robot_id).publish(msg);
  }

  void reportRound(long step, double wall_ms, int fallbacks) {
    if (wall_ms > 1e3 * dt())
      ROS_WARN_THROTTLE(2.0, "planner_node: step %ld took %.0f ms, longer than dt", step, wall_ms);
    ROS_DEBUG("planner_node: step %ld planned in %.1f ms, %d fallback(s)", step, wall_ms,
              fallbacks);
    if (!finished_) round_ms_.push_back(wall_ms);
    last_round_ = {step, wall_ms, fallbacks};
    bool all_at_goal = true;
    for (const auto& [id, plan] : planner_.plans())
      all_at_goal = all_at_goal && plan.solve_path == plan::SolvePath::kAtGoal;
    if (all_at_goal && !finished_) {
      finished_ = true;
      ROS_INFO(
          "planner_node: every robot at its goal at step %ld (t0 + %.1f s); %s round "
          "time median %.1f ms, p99 %.1f ms, max %.1f ms over %zu rounds",
          step, step * dt(), settings_.distributed ? "own" : "whole",
          eval::percentile(round_ms_, 0.5), eval::percentile(round_ms_, 0.99),
          eval::percentile(round_ms_, 1.0), round_ms_.size());
    }
  }

  // Statuses "round" (the latest round's time and fallbacks) and "robot <id> pose" per
  // robot (age of its latest pose: WARN beyond the latency budget, ERROR beyond
  // pose_timeout, when it is frozen; and the stamp check).
  void setUpDiagnostics() {
    diagnostic_updater::Updater& u = diagnostics_.updater();
    u.add("round", [this](DiagnosticStatusWrapper& status) {
      if (last_round_.step < 0) {
        summarise(status, health::Level::kOk, "waiting for the run to start");
        return;
      }
      int most_in_a_row = 0, robot = -1;
      for (const auto& [id, n] : consecutive_fallbacks_)
        if (n > most_in_a_row) most_in_a_row = n, robot = id;
      const double dt_ms = 1e3 * dt();
      const health::Level time_level =
          health::levelAbove(last_round_.wall_ms, settings_.round_warn * dt_ms, dt_ms);
      const health::Level fallback_level = health::levelAbove(
          most_in_a_row, settings_.fallback_warn_rounds, std::numeric_limits<double>::infinity());
      summarisef(status, time_level, "step %ld: %.1f ms (dt %.0f ms)", last_round_.step,
                 last_round_.wall_ms, dt_ms);
      if (fallback_level != health::Level::kOk)
        mergeSummary(status, fallback_level,
                     "robot " + std::to_string(robot) + " kept its shifted plan " +
                         std::to_string(most_in_a_row) + " rounds in a row");
      status.add("step", last_round_.step);
      status.addf("round time (ms)", "%.1f", last_round_.wall_ms);
      status.addf("warn above (ms)", "%.1f", settings_.round_warn * dt_ms);
      status.add("fallbacks in the round", last_round_.fallbacks);
      status.add("fallbacks since the start", fallbacks_);
      status.add("most fallbacks in a row", most_in_a_row);
    });
    for (const auto& [robot_id, measured] : robots_) {
      u.add("robot " + std::to_string(robot_id) + " pose",
            [this, id = robot_id](DiagnosticStatusWrapper& status) {
              const MeasuredRobot& m = robots_.at(id);
              if (m.stamp.isZero()) {
                summarise(status, health::Level::kError, "no pose yet");
              } else {
                const double age = (ros::Time::now() - m.stamp).toSec();
                const health::Level level = health::levelAbove(
                    age, settings_.pose_stamps.latency_budget, settings_.pose_timeout);
                summarisef(status, level, "last pose %.3f s ago%s", age,
                           level == health::Level::kError ? ": frozen where last seen" : "");
                status.addf("last pose age (s)", "%.3f", age);
              }
              pose_stamps_.at(id).report(status);
            });
    }
  }

  scenario::Scenario scenario_;
  PlannerNodeSettings settings_;
  planner::SequentialPlanner planner_;
  NodeDiagnostics diagnostics_;
  std::map<int, StampMonitor> pose_stamps_;
  struct Round {
    long step = -1;  // -1: none yet
    double wall_ms = 0.0;
    int fallbacks = 0;
  } last_round_;
  std::map<int, int> consecutive_fallbacks_;  // robot id -> rounds in a row on 4.18
  long fallbacks_ = 0;
  LiveSettings<mvpc_testbed::PlannerConfig, planner::PlannerOptions> live_;  // the budgets
  ros::NodeHandle nh_;
  bool leader_ = true;
  std::map<int, MeasuredRobot> robots_;
  std::vector<ros::Subscriber> pose_subs_, plan_subs_;
  std::map<int, ros::Publisher> plan_pubs_;
  ros::Publisher epoch_pub_, scenario_pub_;
  ros::Subscriber start_sub_, epoch_sub_, estop_sub_;
  bool estop_ = false;
  ros::WallTimer arm_timer_, epoch_wait_;
  ros::Timer round_timer_, deadline_timer_;
  ros::Time pending_epoch_;  // heard before /clock ran
  bool start_requested_ = false;
  bool finished_ = false;
  ros::Time epoch_;
  std::vector<double> round_ms_;  // wall time of each round until every robot arrived
  long pending_step_ = -1;        // distributed: the step waiting for earlier robots' plans
  std::map<int, plan::RobotState> pending_start_;
};

}  // namespace
}  // namespace mvpc::ros_adapters

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNodeOf<PlannerNode>(argc, argv, "planner");
}
