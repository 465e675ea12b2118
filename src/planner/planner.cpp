// The sequential round (seed 4.2.7): robots solve in the decision order, each against
// the new plans of those before it and the shifted plans of those after it.
#include "mvpc_testbed/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <tuple>
#include <utility>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

SequentialPlanner::SequentialPlanner(const scenario::Scenario& scenario,
                                     const PlannerOptions& options)
    : settings_(scenario.planner), options_(options), solver_(options) {
  // Right of way at crossings: a robot never rests in a zone of a robot ahead of it in
  // this fixed priority (the given decision order; robot ids when the order is random).
  // The first robot is then never blocked by a resting one, so it progresses; once it is
  // done the next one is first, and so on: no cycle of robots waiting for each other.
  priority_ = settings_.order.random ? scenario.robotIds() : settings_.order.ids;
  const auto rank = [this](int id) {
    return std::find(priority_.begin(), priority_.end(), id) - priority_.begin();
  };
  for (const scenario::Robot& r : scenario.robots) {
    members_.emplace(std::piecewise_construct, std::forward_as_tuple(r.id),
                     std::forward_as_tuple(r, settings_.dt));
    joined_.push_back(r.id);
  }
  for (const scenario::Robot& r : scenario.robots) {
    std::vector<ConflictZone>& zones = members_.at(r.id).zones;
    for (const scenario::Robot& other : scenario.robots) {
      if (rank(other.id) >= rank(r.id)) continue;
      for (const ConflictZone& z : zonesAgainst(r, other)) zones.push_back(z);
    }
  }
}

std::vector<ConflictZone> SequentialPlanner::zonesAgainst(const scenario::Robot& later,
                                                          const scenario::Robot& earlier) const {
  const double d = scenario::enforcedSafeDistance(settings_, later.limits, earlier.limits);
  return conflictZones(later, earlier, d + 0.02);
}

void SequentialPlanner::addRobot(const scenario::Robot& robot) {
  MVPC_CHECK_MSG(!hasRobot(robot.id), "robot " + std::to_string(robot.id) + " already plans");
  Member& joining = members_
                        .emplace(std::piecewise_construct, std::forward_as_tuple(robot.id),
                                 std::forward_as_tuple(robot, settings_.dt))
                        .first->second;
  // Last in right of way: it rests clear of every robot already here, and they of none
  // of its zones.
  for (int id : joined_) {
    for (const ConflictZone& z : zonesAgainst(joining.robot, members_.at(id).robot))
      joining.zones.push_back(z);
  }
  joined_.push_back(robot.id);
  priority_.push_back(robot.id);
}

void SequentialPlanner::removeRobot(int robot_id) {
  MVPC_CHECK_MSG(hasRobot(robot_id), "no robot " + std::to_string(robot_id));
  members_.erase(robot_id);
  const auto drop = [robot_id](std::vector<int>* ids) {
    ids->erase(std::remove(ids->begin(), ids->end(), robot_id), ids->end());
  };
  drop(&joined_);
  drop(&priority_);
  for (auto& [id, member] : members_) {
    std::vector<ConflictZone>& zones = member.zones;
    zones.erase(std::remove_if(zones.begin(), zones.end(),
                               [robot_id](const ConflictZone& z) { return z.other == robot_id; }),
                zones.end());
  }
  plans_.erase(robot_id);
  stats_.erase(robot_id);
  frozen_.erase(robot_id);
}

const SequentialPlanner::Member& SequentialPlanner::member(int robot_id) const {
  const auto found = members_.find(robot_id);
  MVPC_CHECK_MSG(found != members_.end(), "no robot " + std::to_string(robot_id));
  return found->second;
}

bool SequentialPlanner::atGoal(int robot_id, const RobotState& state) const {
  const scenario::Robot& r = member(robot_id).robot;
  return !r.loop && state.u >= r.path.length() - options_.arrival_tolerance &&
         state.s <= options_.arrival_tolerance;
}

RobotPlan SequentialPlanner::holdAtGoal(const scenario::Robot& robot, long step,
                                        const std::vector<Neighbour>& others) const {
  const scenario::PlannerSettings& settings = settings_;
  const int h = settings.horizon;
  RobotPlan hold = plan::restingPlan(robot.path, robot.id, step, settings.dt, h,
                                     robot.path.length(), 0.0, robot.limits.a_min);
  hold.fallback = false;
  // An arrived robot still needs n_conn neighbours. It counts on those that already count
  // on it, then on robots at rest at their goals, then on the nearest others whose plans
  // stay in range; the robots it counts on must then keep those links.
  const Eigen::Vector2d here = robot.path.position(robot.path.length());
  for (int k = 0; k < h; ++k) {
    std::vector<std::tuple<int, double, int>> ranked;  // (preference, distance, id)
    for (const Neighbour& nb : others) {
      const double d = (nb.plan->points[k] - here).norm();
      if (d > settings.eta_d) continue;
      const bool resting = nb.plan->solve_path == SolvePath::kAtGoal;
      ranked.emplace_back(nb.counts_on_me[k] ? 0 : resting ? 1 : 2, d, nb.robot->id);
    }
    std::sort(ranked.begin(), ranked.end());
    for (const auto& [preference, d, id] : ranked) {
      if (static_cast<int>(hold.links[k].size()) >= settings.n_conn && preference > 0) break;
      hold.links[k].push_back(id);
    }
    std::sort(hold.links[k].begin(), hold.links[k].end());
  }
  return hold;
}

std::vector<int> SequentialPlanner::decisionOrder(long step) const {
  const scenario::DecisionOrder& order = settings_.order;
  if (!order.random) return priority_;
  std::vector<int> ids = joined_;
  std::mt19937 rng(order.seed * 1000003u + static_cast<unsigned>(step));
  std::shuffle(ids.begin(), ids.end(), rng);
  return ids;
}

std::map<int, RobotPlan> SequentialPlanner::shiftedPlans(
    long step, const std::map<int, RobotState>& start) const {
  const scenario::PlannerSettings& settings = settings_;
  std::map<int, RobotPlan> previous;
  for (int id : joined_) {
    const scenario::Robot& r = members_.at(id).robot;
    const auto it = plans_.find(r.id);
    if (it != plans_.end() && it->second.step == step - 1) {
      previous.emplace(r.id, shifted(r.path, it->second));
    } else {
      const RobotState& s = start.at(r.id);
      previous.emplace(r.id, plan::restingPlan(r.path, r.id, step, settings.dt, settings.horizon,
                                               s.u, s.s, r.limits.a_min));
    }
  }
  return previous;
}

PlanOutcome SequentialPlanner::planRobot(int id, long step, const RobotState& start,
                                         const std::map<int, RobotPlan>& fresh,
                                         const std::map<int, RobotPlan>& previous,
                                         double time_budget) {
  const scenario::PlannerSettings& settings = settings_;
  const int h = settings.horizon;
  const Member& me = member(id);
  const scenario::Robot& r = me.robot;
  // Others as this robot sees them: new plans of robots before it, shifted previous
  // plans of robots after it. The links the new plans count on must be kept (DESIGN.md);
  // those of shifted plans are not binding — their robots choose again after this one.
  std::vector<Neighbour> others;
  for (int other_id : joined_) {
    if (other_id == id) continue;
    const scenario::Robot& other = members_.at(other_id).robot;
    Neighbour nb;
    nb.robot = &other;
    const auto done = fresh.find(other.id);
    nb.plan = done != fresh.end() ? &done->second : &previous.at(other.id);
    nb.counts_on_me.assign(h, 0);
    const bool binding = done != fresh.end() && options_.keep_relied_links;
    for (int k = 0; binding && k < h && k < nb.plan->horizon(); ++k) {
      const auto& l = nb.plan->links[k];
      nb.counts_on_me[k] = std::find(l.begin(), l.end(), id) != l.end();
    }
    others.push_back(std::move(nb));
  }
  if (frozen(id)) {
    RobotPlan held =
        plan::restingPlan(r.path, id, step, settings.dt, h, start.u, 0.0, r.limits.a_min);
    held.fallback = false;
    held.solve_path = SolvePath::kFrozen;
    return {held, SolveStats()};
  }
  if (atGoal(id, start)) return {holdAtGoal(r, step, others), SolveStats()};
  PlanRequest rq;
  rq.robot = &r;
  rq.cap = &me.cap;
  rq.settings = &settings;
  rq.step = step;
  rq.start = start;
  rq.zones = &me.zones;
  rq.others = std::move(others);
  rq.time_budget = time_budget;
  const auto prev = plans_.find(id);
  rq.previous = prev != plans_.end() && prev->second.step == step - 1 ? &previous.at(id) : nullptr;
  PlanOutcome outcome = solver_.solve(rq);
  outcome.plan.step = step;
  return outcome;
}

void SequentialPlanner::forgetPlansBefore(long step) {
  for (auto it = plans_.begin(); it != plans_.end();) {
    if (it->second.step < step) {
      stats_.erase(it->first);
      it = plans_.erase(it);
    } else {
      ++it;
    }
  }
}

void SequentialPlanner::setFrozen(int robot_id, bool frozen) {
  MVPC_CHECK_MSG(hasRobot(robot_id), "no robot " + std::to_string(robot_id));
  if (frozen)
    frozen_.insert(robot_id);
  else
    frozen_.erase(robot_id);
}

void SequentialPlanner::recordPlan(const RobotPlan& plan, const SolveStats& stats) {
  MVPC_CHECK_MSG(hasRobot(plan.robot_id),
                 "plan of robot " + std::to_string(plan.robot_id) + ", not planned for");
  plans_[plan.robot_id] = plan;
  stats_[plan.robot_id] = stats;
}

std::map<int, PlanOutcome> SequentialPlanner::solveRound(long step,
                                                         const std::map<int, RobotState>& start,
                                                         const std::vector<int>& order,
                                                         const Deadline& deadline, int* fallbacks) {
  const std::map<int, RobotPlan> previous = shiftedPlans(step, start);
  std::map<int, RobotPlan> fresh;
  std::map<int, PlanOutcome> outcomes;
  *fallbacks = 0;
  for (int id : order) {
    // What is left of the round's budget bounds this robot's solve; once it is spent the
    // robot keeps its shifted plan (the solver gives up at once). No round budget: the
    // robot's own bounds (none in deterministic mode).
    const double left = deadline.limited() ? std::max(0.0, deadline.secondsLeft()) : -1.0;
    PlanOutcome outcome = planRobot(id, step, start.at(id), fresh, previous, left);
    if (outcome.plan.fallback) ++*fallbacks;
    fresh.emplace(id, outcome.plan);
    outcomes.emplace(id, std::move(outcome));
  }
  return outcomes;
}

void SequentialPlanner::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &options_);
  solver_.setTimeBudgets(options_);
}

RoundReport SequentialPlanner::plan(long step, const std::map<int, RobotState>& start) {
  const Deadline::Clock::time_point t0 = Deadline::Clock::now();
  RoundReport report;
  report.step = step;
  report.order = decisionOrder(step);
  int fallbacks = 0;
  const Deadline deadline = options_.deterministic
                                ? Deadline::none()
                                : Deadline::after(t0, options_.round_time_budget * settings_.dt);
  std::map<int, PlanOutcome> round = solveRound(step, start, report.order, deadline, &fallbacks);
  // The decision order can make a later robot's problem infeasible (seed): retry once
  // with the robots that fell back moved to the front.
  if (fallbacks > 0 && options_.reorder_on_fallback && !deadline.passed()) {
    std::vector<int> reordered;
    for (int id : report.order) {
      const RobotPlan& plan = round.at(id).plan;
      if (plan.fallback && plan.solve_path == SolvePath::kFallback) reordered.push_back(id);
    }
    for (int id : report.order) {
      if (std::find(reordered.begin(), reordered.end(), id) == reordered.end())
        reordered.push_back(id);
    }
    if (reordered != report.order) {
      report.retried = true;
      int retry_fallbacks = 0;
      std::map<int, PlanOutcome> retry =
          solveRound(step, start, reordered, deadline, &retry_fallbacks);
      if (retry_fallbacks < fallbacks) {
        report.retry_helped = true;
        report.order = reordered;
        round = std::move(retry);
        fallbacks = retry_fallbacks;
      }
    }
  }
  report.fallbacks = fallbacks;
  plans_.clear();
  stats_.clear();
  for (auto& [id, outcome] : round) {
    plans_.emplace(id, std::move(outcome.plan));
    stats_.emplace(id, std::move(outcome.stats));
  }
  report.wall_ms = millisecondsSince(t0);
  return report;
}

}  // namespace mvpc::planner
