#include "mvpc_testbed/run/run_coordinator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mvpc_testbed/check/check.h"

namespace mvpc::run {

RunCoordinator::RunCoordinator(const RunSettings& settings) : settings_(settings) {
  MVPC_CHECK(settings_.dt > 0.0);
}

Arming RunCoordinator::arming(double now, std::optional<double> stored_epoch,
                              const std::vector<RobotFix>& robots) const {
  const bool run_under_way = stored_epoch && *stored_epoch > 0.0 && *stored_epoch < now;
  const double tolerance = settings_.start_tolerance;
  Arming result;
  bool all_at_start = true;
  for (const RobotFix& robot : robots) {
    if (!robot.stamp || now - *robot.stamp > settings_.pose_timeout) {
      result.waiting_for = "a fresh pose of robot " + std::to_string(robot.robot_id);
      return result;
    }
    const double off = run_under_way ? robot.off_path : robot.from_start;
    if (off > tolerance) {
      std::ostringstream why;
      why << "robot " << robot.robot_id << (run_under_way ? " on its path (" : " at its start (")
          << off << " m away, tolerance " << tolerance << " m)";
      result.waiting_for = why.str();
      return result;
    }
    all_at_start = all_at_start && robot.from_start <= tolerance;
  }
  result.armed = true;
  // A stored epoch with every robot at its start is an earlier run's (the robots were
  // put back, or it had barely begun): a new run, with a new epoch.
  result.resume = run_under_way && !all_at_start;
  return result;
}

StartDecision RunCoordinator::tryStart(double now, std::optional<double> stored_epoch,
                                       const std::vector<RobotFix>& robots) {
  StartDecision decision;
  if (started()) {
    decision.kind = StartDecision::Kind::kRunning;
    return decision;
  }
  decision.arming = arming(now, stored_epoch, robots);
  if (!decision.arming.armed) return decision;  // kNotArmed
  if (!settings_.auto_start && !start_requested_) {
    decision.kind = StartDecision::Kind::kAwaitingStart;
    return decision;
  }
  decision.kind = StartDecision::Kind::kStart;
  decision.epoch = decision.arming.resume ? *stored_epoch : now + settings_.dt;
  epoch_ = decision.epoch;
  return decision;
}

bool RunCoordinator::join(double epoch) {
  if (started() || epoch <= 0.0) return false;
  epoch_ = epoch;
  return true;
}

double RunCoordinator::epoch() const {
  MVPC_CHECK_MSG(started(), "the run has no epoch before it starts");
  return *epoch_;
}

double RunCoordinator::stepTime(long step) const {
  return epoch() + static_cast<double>(step) * settings_.dt;
}

double RunCoordinator::roundTime(long step) const { return stepTime(step - 1); }

long RunCoordinator::stepToPlan(double now) {
  // The round under way at `now` is that of step k with t0 + (k-1) dt <= now < t0 + k dt.
  const long under_way = std::lround(std::floor((now - epoch() + kClockSlack) / settings_.dt)) + 1;
  last_planned_ = std::max({0L, under_way, last_planned_ + 1});
  return last_planned_;
}

namespace {

std::vector<int> missingPlans(const std::vector<int>& predecessors, long step,
                              const std::map<int, long>& latest_step) {
  std::vector<int> missing;
  for (int id : predecessors) {
    const auto latest = latest_step.find(id);
    if (latest == latest_step.end() || latest->second != step) missing.push_back(id);
  }
  return missing;
}

}  // namespace

WaitDecision RunCoordinator::openWait(long step, const std::vector<int>& order, double now) {
  MVPC_CHECK_MSG(settings_.own_robot >= 0, "the distributed wait needs the own robot");
  const auto own = std::find(order.begin(), order.end(), settings_.own_robot);
  MVPC_CHECK_MSG(own != order.end(),
                 "robot " + std::to_string(settings_.own_robot) + " not in the decision order");
  WaitDecision superseded;
  if (wait_) {
    superseded.kind = WaitDecision::Kind::kFallBack;
    superseded.step = wait_->step;
    superseded.missing = missingPlans(wait_->predecessors, wait_->step, latest_step_);
    superseded.reason = "still waiting for step " + std::to_string(wait_->step);
  }
  wait_ =
      Wait{step, std::vector<int>(order.begin(), own), now + settings_.wait_budget * settings_.dt};
  return superseded;
}

WaitDecision RunCoordinator::poll(double now) {
  WaitDecision decision;
  if (!wait_) return decision;  // kNone
  decision.step = wait_->step;
  decision.missing = missingPlans(wait_->predecessors, wait_->step, latest_step_);
  if (decision.missing.empty()) {
    decision.kind = WaitDecision::Kind::kPlan;
  } else if (now + kClockSlack >= wait_->deadline) {
    decision.kind = WaitDecision::Kind::kFallBack;
    decision.reason = "earlier robots' plans late";
  } else {
    decision.kind = WaitDecision::Kind::kWait;
    return decision;
  }
  wait_.reset();
  return decision;
}

std::optional<double> RunCoordinator::deadline() const {
  if (!wait_) return std::nullopt;
  return wait_->deadline;
}

}  // namespace mvpc::run
