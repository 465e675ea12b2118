// The run protocol of the planner (DESIGN.md "Time"), without ROS: when a run may start,
// its epoch, which step to plan when, and in distributed mode the wait for the plans of
// the robots before this one in the decision order. Times are seconds on the caller's
// clock (ROS time in planner_node), passed in; the coordinator returns decisions and the
// caller carries them out (logs, publishes, sets timers).
//
//   Arming: every robot has a fresh pose within start_tolerance of its path start (a new
//     run), or, when a run is under way (a stored epoch in the past), of its path (resume).
//   Start: on /start (requestStart), or at once once armed with auto_start. A new run's
//     epoch is t0 = start + dt, so that step 0 is planned at the start; a resumed run keeps
//     the stored epoch. Other nodes join with the leader's epoch.
//   Steps: the plans of step k take effect at t0 + k dt and are computed from
//     t0 + (k-1) dt (step k's round). The first step planned is the next one still ahead;
//     then one round per dt, in phase with the epoch.
//   Distributed wait: the own plan of a step is made once every predecessor's plan for it
//     has arrived; if they are not all in by wait_budget x dt after the round began, or a
//     new round begins first, the own shifted plan (4.18) is published instead.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mvpc::run {

// Two instants this close count as one (s): a timer set for an instant fires on it, give
// or take the clock's rounding (ROS time to the ns; a double of ~1.7e9 s to ~0.2 us).
constexpr double kClockSlack = 1e-6;

struct RunSettings {
  double dt = 1.0;                // s: the scenario's step
  bool auto_start = false;        // start once armed, without waiting for /start
  double pose_timeout = 0.5;      // s: older poses do not arm the run
  double start_tolerance = 0.10;  // m: this close to its path start (resuming: its path)
  double wait_budget = 0.6;       // x dt: distributed wait for the predecessors' plans
  int own_robot = -1;             // distributed: the robot this node plans; -1 centralised
};

// What the caller knows of one robot's latest accepted pose.
struct RobotFix {
  int robot_id = -1;
  std::optional<double> stamp;  // s; none: no pose yet
  double from_start = 0.0;      // m from its path's start point
  double off_path = 0.0;        // m from its projection onto its path
};

struct Arming {
  bool armed = false;
  bool resume = false;      // armed: to resume the run under way, not start a new one
  std::string waiting_for;  // not armed: what for, naming the robot
};

struct StartDecision {
  enum class Kind {
    kRunning,        // started or joined already: nothing to do
    kNotArmed,       // arming.waiting_for says what for
    kAwaitingStart,  // armed (arming.resume: to resume); waiting for /start
    kStart,          // started now with `epoch` (arming.resume: the stored one, resumed)
  };
  Kind kind = Kind::kNotArmed;
  Arming arming;
  double epoch = 0.0;  // kStart: t0 (s)
};

// The distributed wait's answer for the own plan of one step.
struct WaitDecision {
  enum class Kind {
    kNone,      // no step waits
    kWait,      // predecessors' plans missing, deadline ahead
    kPlan,      // every predecessor's plan is in: plan the own robot now
    kFallBack,  // publish the own shifted plan (4.18) for `step`; `reason` says why
  };
  Kind kind = Kind::kNone;
  long step = -1;
  std::vector<int> missing;  // predecessors whose plan for `step` has not arrived
  std::string reason;        // kFallBack
};

class RunCoordinator {
 public:
  explicit RunCoordinator(const RunSettings& settings);

  // --- start (the leader: the centralised node, or the first robot's distributed node)
  // `stored_epoch`: the epoch kept on the parameter server by an earlier leader, if any.
  // Robots are checked in the order given; the first not ready is named.
  Arming arming(double now, std::optional<double> stored_epoch,
                const std::vector<RobotFix>& robots) const;
  // /start has arrived: start as soon as armed.
  void requestStart() { start_requested_ = true; }
  StartDecision tryStart(double now, std::optional<double> stored_epoch,
                         const std::vector<RobotFix>& robots);
  // --- or join the leader's epoch (ignored once started, and for a zero epoch). True if
  // adopted.
  bool join(double epoch);

  bool started() const { return epoch_.has_value(); }
  double epoch() const;               // t0 (s); started() only
  double stepTime(long step) const;   // t0 + step dt: step's plans take effect
  double roundTime(long step) const;  // t0 + (step - 1) dt: step's round begins
  // The step to plan at `now`, recorded as planned: the step whose round is under way
  // (the first after starting or joining: the next step still ahead, 0 at the start),
  // never one planned already. A timer that fires more than dt late skips the steps whose
  // plans would take effect before they were made.
  long stepToPlan(double now);
  // When the next round begins: that of the step after the last one planned.
  double nextRoundTime() const { return roundTime(last_planned_ + 1); }

  // --- distributed wait (own_robot set)
  // Opens the wait for the own plan of `step`, whose round begins at `now`; `order` is
  // the step's decision order. A step still waiting is closed: its fallback is returned
  // (else kNone).
  WaitDecision openWait(long step, const std::vector<int>& order, double now);
  // Another robot's plan for `step` arrived (its latest).
  void planReceived(int robot_id, long step) { latest_step_[robot_id] = step; }
  // What to do for the waiting step at `now`; kPlan and kFallBack close the wait.
  WaitDecision poll(double now);
  // The waiting step's deadline (s): its round's start + wait_budget x dt.
  std::optional<double> deadline() const;

 private:
  RunSettings settings_;
  bool start_requested_ = false;
  std::optional<double> epoch_;
  long last_planned_ = -1;
  struct Wait {
    long step = -1;
    std::vector<int> predecessors;
    double deadline = 0.0;
  };
  std::optional<Wait> wait_;
  std::map<int, long> latest_step_;  // robot id -> step of its latest plan received
};

}  // namespace mvpc::run
