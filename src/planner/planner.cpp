// The sequential round (seed 4.2.7): robots solve in the decision order, each against
// the new plans of those before it and the shifted plans of those after it.
#include "mvpc_testbed/planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/planner/link_choice.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

SequentialPlanner::SequentialPlanner(const scenario::Scenario& scenario,
                                     const PlannerOptions& options)
    : settings_(scenario.planner), options_(options), solver_(options) {
  // Every link is planned within the planned range, inside eta_d by the planning margin.
  settings_.eta_d = scenario::plannedRange(scenario.planner);
  // Right of way (right_of_way.h): a robot never rests where it would block a robot it
  // gives way to and that has still to pass — every robot ahead of it in this fixed
  // priority (the given decision order; robot ids when the order is random), and any robot
  // its goal would block for good. Resting robots then never block the first robot, so
  // it progresses; once it is done the next one is first, and so on (docs/planner.md).
  priority_ = settings_.order.ids;
  const auto rank = [this](int id) {
    return std::find(priority_.begin(), priority_.end(), id) - priority_.begin();
  };
  for (const scenario::Robot& r : scenario.robots) {
    members_.emplace(std::piecewise_construct, std::forward_as_tuple(r.id),
                     std::forward_as_tuple(r, settings_.dt));
    joined_.push_back(r.id);
  }
  for (auto& [id, mine] : members_) {
    for (const auto& [other_id, theirs] : members_) {
      if (other_id != id) giveWay(mine, theirs, rank(other_id) < rank(id));
    }
  }
}

std::vector<ConflictZone> SequentialPlanner::zonesAgainst(const Member& mine,
                                                          const Member& theirs) const {
  const double d =
      scenario::enforcedSafeDistance(settings_, mine.robot.limits, theirs.robot.limits);
  return conflictZones(mine.cells, theirs.cells, theirs.robot.id, d);
}

void SequentialPlanner::giveWay(Member& mine, const Member& theirs, bool theirs_first) const {
  std::vector<ConflictZone> zones = zonesAgainst(mine, theirs);
  if (!theirs_first && !blocksAtGoal(zones, mine.robot)) return;
  mine.zones.insert(mine.zones.end(), zones.begin(), zones.end());
}

void SequentialPlanner::addRobot(const scenario::Robot& robot) {
  MVPC_CHECK_MSG(!hasRobot(robot.id), "robot " + std::to_string(robot.id) + " already plans");
  Member& joining = members_
                        .emplace(std::piecewise_construct, std::forward_as_tuple(robot.id),
                                 std::forward_as_tuple(robot, settings_.dt))
                        .first->second;
  // Last in right of way: it gives way to every robot already here, and they to it only
  // where their goals would block it.
  for (int id : joined_) {
    Member& other = members_.at(id);
    giveWay(joining, other, true);
    giveWay(other, joining, false);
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
  stranded_.erase(robot_id);
  progress_.erase(robot_id);
}

namespace {

// `plan` no longer counts on robot `robot_id`.
void releaseLinks(int robot_id, RobotPlan* plan) {
  for (std::vector<int>& at : plan->links)
    at.erase(std::remove(at.begin(), at.end(), robot_id), at.end());
}

}  // namespace

RoundPlanner::DropResult SequentialPlanner::dropOut(int robot_id, const Eigen::Vector2d& last_seen,
                                                    double pose_timeout) {
  const double growth = dropGrowth(member(robot_id).robot.limits, pose_timeout);
  removeRobot(robot_id);
  dropped_.push_back({robot_id, last_seen, growth});
  // Released: no plan in force counts on it any more. Dropping a link only relaxes the
  // problems of the robots at both ends, so every plan in force stays feasible for its
  // robot as far as links go (docs/planner.md, "A robot that drops out").
  for (auto& [id, plan] : plans_) releaseLinks(robot_id, &plan);
  for (auto it = promoted_.begin(); it != promoted_.end();)
    it = it->first == robot_id || it->second == robot_id ? promoted_.erase(it) : std::next(it);
  // Who the rest can still keep n_conn for: where each stands (its plan in force's start,
  // its path's start before the first round).
  DropResult result;
  result.dropped = true;
  std::map<int, Eigen::Vector2d> at;
  for (int id : joined_) {
    const scenario::Robot& r = member(id).robot;
    const auto plan = plans_.find(id);
    at[id] = r.path.position(plan != plans_.end() ? plan->second.start_u : 0.0);
  }
  for (int id : shortOfNeighbours(at, settings_.n_conn, settings_.eta_d)) {
    const auto plan = plans_.find(id);
    const bool arrived = plan != plans_.end() && plan->second.solve_path == SolvePath::kAtGoal;
    if (!arrived && !frozen(id) && stranded_.insert(id).second) result.stranded.push_back(id);
  }
  return result;
}

std::vector<Obstacle> SequentialPlanner::obstaclesFor(const scenario::Robot& mine) const {
  std::vector<Obstacle> obstacles;
  for (const DroppedRobot& d : dropped_)
    obstacles.push_back({d.robot, d.at, dropClearance(settings_, mine.limits, d.growth)});
  return obstacles;
}

bool SequentialPlanner::entersDropDisc(const scenario::Robot& r, const RobotPlan& plan) const {
  for (const DroppedRobot& d : dropped_) {
    const double radius = settings_.d_safe + d.growth;
    if ((r.path.position(plan.start_u) - d.at).norm() < radius) return true;
    for (const Eigen::Vector2d& p : plan.points)
      if ((p - d.at).norm() < radius) return true;
  }
  return false;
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
                                        const std::vector<Neighbour>& others,
                                        const RobotPlan* previous) const {
  RobotPlan hold = plan::restingPlan(robot.path, robot.id, step, settings_.dt, settings_.horizon,
                                     robot.path.length(), 0.0, robot.limits.a_min);
  hold.fallback = false;
  hold.links = holdingLinks(others, hold, previous, settings_.n_conn, settings_.eta_d, Company());
  return hold;
}

std::vector<Neighbour> SequentialPlanner::neighboursOf(
    int id, const std::map<int, RobotPlan>& fresh, const std::map<int, RobotPlan>& previous) const {
  // Others as robot `id` sees them: new plans of robots before it, the plans in force
  // (shifted) of the rest. Every link in force binds both of its ends, whichever planned
  // last (DESIGN.md): the links any of those plans count on `id` with must be kept.
  const int h = settings_.horizon;
  std::vector<Neighbour> others;
  for (int other_id : joined_) {
    if (other_id == id) continue;
    Neighbour nb;
    nb.robot = &members_.at(other_id).robot;
    const auto done = fresh.find(other_id);
    nb.plan = done != fresh.end() ? &done->second : &previous.at(other_id);
    nb.counts_on_me.assign(h, 0);
    for (int k = 0; options_.keep_relied_links && k < h && k < nb.plan->horizon(); ++k) {
      const auto& l = nb.plan->links[k];
      nb.counts_on_me[k] = std::find(l.begin(), l.end(), id) != l.end();
    }
    others.push_back(std::move(nb));
  }
  return others;
}

std::vector<int> SequentialPlanner::decisionOrder(long step,
                                                  const std::map<int, RobotState>& start) const {
  const scenario::DecisionOrder& order = settings_.order;
  std::vector<int> ids = priority_;
  // Ties keep the priority order (stable): so does a loop robot, which has no goal and
  // counts as having nothing left to drive.
  const auto most_first = [&](const auto& key) {
    std::map<int, double> value;
    for (int id : ids) {
      const auto s = start.find(id);
      MVPC_CHECK_MSG(s != start.end(), "no start state for robot " + std::to_string(id));
      const scenario::Robot& r = member(id).robot;
      value[id] = r.loop ? 0.0 : key(r, std::max(0.0, r.path.length() - s->second.u));
    }
    std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) { return value[a] > value[b]; });
  };
  switch (order.policy) {
    case scenario::OrderPolicy::kGiven:
      break;
    case scenario::OrderPolicy::kRandom: {
      ids = joined_;
      std::mt19937 rng(order.seed * 1000003u + static_cast<unsigned>(step));
      std::shuffle(ids.begin(), ids.end(), rng);
      break;
    }
    case scenario::OrderPolicy::kDistanceToGo:
      most_first([](const scenario::Robot&, double to_go) { return to_go; });
      break;
    case scenario::OrderPolicy::kLeastSlack:
      // The robot with the longest time still to go sets the completion time: it has no
      // slack, the others as much as they would finish before it.
      most_first([](const scenario::Robot& r, double to_go) { return to_go / r.limits.s_max; });
      break;
    case scenario::OrderPolicy::kReorderAfterFallback:
      std::stable_partition(ids.begin(), ids.end(), [this](int id) {
        const auto p = plans_.find(id);
        return p != plans_.end() && p->second.fallback &&
               p->second.solve_path == SolvePath::kFallback;
      });
      break;
  }
  return ids;
}

std::map<int, RobotPlan> SequentialPlanner::shiftedPlans(long step,
                                                         const std::map<int, RobotState>& start,
                                                         std::vector<int>* braking) const {
  const scenario::PlannerSettings& settings = settings_;
  std::map<int, RobotPlan> previous;
  std::vector<int> holding;  // robots without a plan of their own to shift, frozen or stranded
  for (int id : joined_) {
    const scenario::Robot& r = members_.at(id).robot;
    const auto it = plans_.find(r.id);
    bool enters_disc = false;
    if (it != plans_.end() && it->second.step == step - 1 && !frozen(id) && !stranded(id)) {
      RobotPlan in_force = shifted(r.path, it->second);
      enters_disc = entersDropDisc(r, in_force);
      if (!enters_disc) {
        previous.emplace(r.id, std::move(in_force));
        continue;
      }
      if (braking != nullptr) braking->push_back(id);
    }
    // A frozen robot is held at rest where it was last seen (its pose is stale: it is
    // not solved for); one without a plan, or whose plan enters a dropped robot's disc,
    // brakes to rest from its start state; a stranded one too, and it is held there.
    const RobotState& s = start.at(r.id);
    RobotPlan rest = plan::restingPlan(r.path, r.id, step, settings.dt, settings.horizon, s.u,
                                       frozen(id) ? 0.0 : s.s, r.limits.a_min);
    if (frozen(id) || stranded(id)) {
      rest.fallback = false;
      rest.solve_path = frozen(id) ? SolvePath::kFrozen : SolvePath::kStranded;
    } else if (enters_disc) {
      rest.solve_path = SolvePath::kFallback;
    } else if (!atGoal(id, s)) {
      // At rest it stays where it is until it plans; braking, it is not holding still.
      rest.solve_path = s.s > 0.0 ? SolvePath::kFallback : SolvePath::kWaiting;
    }
    previous.emplace(r.id, std::move(rest));
    holding.push_back(id);
  }
  // Their links are chosen before the round, against the others' plans in force, so
  // that every robot solving this round keeps them (a link binds both ends) and such a
  // robot's plan is a feasible one for it to keep.
  for (int id : holding) {
    const auto own = plans_.find(id);
    RobotPlan& hold = previous.at(id);
    const std::vector<Neighbour> others = neighboursOf(id, {}, previous);
    hold.links = holdingLinks(
        others, hold, own != plans_.end() && own->second.step == step - 1 ? &own->second : nullptr,
        settings.n_conn, settings.eta_d,
        Company(members_.at(id).robot, hold.start_u, others, settings.n_conn, settings.eta_d));
  }
  return previous;
}

PlanOutcome SequentialPlanner::planRobot(int id, long step, const RobotState& start,
                                         const std::map<int, RobotPlan>& fresh,
                                         const std::map<int, RobotPlan>& previous,
                                         double time_budget) {
  const scenario::PlannerSettings& settings = settings_;
  const Member& me = member(id);
  const scenario::Robot& r = me.robot;
  // The robot's plan in force: its previous plan shifted, or (none, or frozen) a resting
  // plan with links chosen before the round. Every other robot has kept the links it
  // counts on, so it is a feasible plan to keep (the fallback, 4.18).
  const RobotPlan& in_force = previous.at(id);
  if (frozen(id) || stranded(id)) return {in_force, SolveStats()};
  std::vector<Neighbour> others = neighboursOf(id, fresh, previous);
  if (atGoal(id, start)) return {holdAtGoal(r, step, others, &in_force), SolveStats()};
  PlanRequest rq;
  rq.robot = &r;
  rq.cap = &me.cap;
  rq.settings = &settings;
  rq.step = step;
  rq.start = start;
  rq.zones = &me.zones;
  rq.others = std::move(others);
  rq.obstacles = obstaclesFor(r);
  rq.time_budget = time_budget;
  rq.previous = &in_force;
  PlanOutcome outcome = solver_.solve(rq);
  outcome.plan.step = step;
  return outcome;
}

void SequentialPlanner::forgetPlansBefore(long step) {
  progress_.clear();  // robots held by the emergency stop are not stuck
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
  RobotPlan& recorded = plans_[plan.robot_id] = plan;
  stats_[plan.robot_id] = stats;
  // Made elsewhere before that node saw a drop (distributed mode): released here too.
  for (const DroppedRobot& d : dropped_) releaseLinks(d.robot, &recorded);
}

std::map<int, PlanOutcome> SequentialPlanner::solveRound(long step,
                                                         const std::map<int, RobotState>& start,
                                                         const std::vector<int>& order,
                                                         const Deadline& deadline, int* fallbacks,
                                                         std::vector<int>* braking) {
  const std::map<int, RobotPlan> previous = shiftedPlans(step, start, braking);
  std::map<int, RobotPlan> fresh;
  std::map<int, PlanOutcome> outcomes;
  *fallbacks = 0;
  for (std::size_t turn = 0; turn < order.size(); ++turn) {
    const int id = order[turn];
    // Each robot gets its share of what is left of the round's budget — what is left over
    // the robots still to solve — so what an early robot leaves unused passes on, and the
    // last in the order is not the one that always runs out. No round budget: the robot's
    // own bounds (none in deterministic mode).
    const double share = deadline.limited() ? std::max(0.0, deadline.secondsLeft()) /
                                                  static_cast<double>(order.size() - turn)
                                            : -1.0;
    PlanOutcome outcome = planRobot(id, step, start.at(id), fresh, previous, share);
    if (outcome.plan.fallback) ++*fallbacks;
    fresh.emplace(id, outcome.plan);
    outcomes.emplace(id, std::move(outcome));
  }
  return outcomes;
}

void SequentialPlanner::trackProgress(long step, const std::map<int, RobotState>& start,
                                      RoundReport* report) {
  constexpr double kMovedOn = 1e-3;  // m along its path
  last_step_ = step;
  for (int id : joined_) {
    const RobotState& s = start.at(id);
    Progress& p = progress_.try_emplace(id, Progress{s.u, step, false}).first->second;
    if (atGoal(id, s) || frozen(id) || stranded(id) || s.u > p.u + kMovedOn) {
      if (p.stuck) ++report->deadlocks_resolved;
      p = {s.u, step, false};
    } else if (!p.stuck && step - p.step >= options_.stuck_steps) {
      p.stuck = true;
      ++report->deadlocks_detected;
    }
  }
  // Once every robot's progress is known: a robot waiting on one that is still moving
  // on is not promoted (that one will pass); one waiting on a robot stuck too may be.
  for (int id : joined_)
    if (progress_.at(id).stuck && promote(id)) last_promotion_ = step;
}

bool SequentialPlanner::promote(int id) {
  const auto rank = [this](int robot) {
    return std::find(priority_.begin(), priority_.end(), robot) - priority_.begin();
  };
  const double u = progress_.at(id).u;
  for (const ConflictZone& z : member(id).zones) {
    const auto other = plans_.find(z.other);
    const auto other_progress = progress_.find(z.other);
    if (rank(z.other) > rank(id) || z.to < u || other == plans_.end() ||
        other->second.start_u >= z.other_until || other_progress == progress_.end() ||
        !other_progress->second.stuck || !promoted_.insert({id, z.other}).second)
      continue;
    // Just above the robot it waits for. Zones are rebuilt for every pair with it.
    priority_.erase(priority_.begin() + rank(id));
    priority_.insert(priority_.begin() + rank(z.other), id);
    Member& me = members_.at(id);
    for (auto& [other_id, them] : members_) {
      if (other_id == id) continue;
      const auto drop = [](std::vector<ConflictZone>* zones, int robot) {
        zones->erase(std::remove_if(zones->begin(), zones->end(),
                                    [robot](const ConflictZone& c) { return c.other == robot; }),
                     zones->end());
      };
      drop(&me.zones, other_id);
      drop(&them.zones, id);
      giveWay(me, them, rank(other_id) < rank(id));
      giveWay(them, me, rank(id) < rank(other_id));
    }
    return true;
  }
  return false;
}

std::vector<StuckRobot> SequentialPlanner::stuckRobots() const {
  std::vector<StuckRobot> stuck;
  for (int id : joined_) {
    const auto it = progress_.find(id);
    if (it != progress_.end() && it->second.stuck)
      stuck.push_back({id, it->second.step, waitsOf(id)});
  }
  return stuck;
}

bool SequentialPlanner::deadlocked(const std::map<int, RobotState>& state) const {
  // A promotion gets its stuck_steps rounds to take effect.
  if (last_promotion_ >= 0 && last_step_ - last_promotion_ < options_.stuck_steps) return false;
  bool any = false;
  for (int id : joined_) {
    if (atGoal(id, state.at(id)) || stranded(id)) continue;
    const auto it = progress_.find(id);
    if (it == progress_.end() || !it->second.stuck) return false;
    any = true;
  }
  return any;
}

std::vector<std::string> SequentialPlanner::waitsOf(int robot_id) const {
  std::vector<std::string> waits;
  const auto mine = plans_.find(robot_id);
  if (mine == plans_.end()) return waits;
  const Member& me = member(robot_id);
  const double u = mine->second.start_u;
  const auto metres = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", v);
    return std::string(text);
  };
  // Right of way: the nearest zone ahead whose robot has not passed yet, per robot.
  std::set<int> giving_way;
  for (const ConflictZone& z : me.zones) {
    const auto other = plans_.find(z.other);
    if (other == plans_.end() || z.to < u || other->second.start_u >= z.other_until ||
        !giving_way.insert(z.other).second)
      continue;
    waits.push_back("gives way to robot " + std::to_string(z.other) + ": may not rest in u [" +
                    metres(z.from) + ", " + metres(z.to) + "] m until it passes u = " +
                    metres(z.other_until) + " m (it is at " + metres(other->second.start_u) + ")");
  }
  // Links: robots whose plans count on it (it must stay in their range).
  for (const auto& [id, plan] : plans_) {
    if (id == robot_id) continue;
    const bool counts = std::any_of(
        plan.links.begin(), plan.links.end(),
        [robot_id](const auto& l) { return std::find(l.begin(), l.end(), robot_id) != l.end(); });
    if (counts)
      waits.push_back("keeps the link robot " + std::to_string(id) + " counts on (within " +
                      metres(settings_.eta_d) + " m)");
  }
  // Its own n_conn: a step on along its path, fewer of the others (where they stand) within
  // range than it needs. Nobody at rest holds it there; the group has to move together.
  const double step_on = std::min(u + me.robot.limits.s_max * settings_.dt, me.robot.path.length());
  const Eigen::Vector2d next = me.robot.path.position(step_on);
  const auto in_range = std::count_if(plans_.begin(), plans_.end(), [&](const auto& entry) {
    return entry.first != robot_id && !entry.second.points.empty() &&
           (entry.second.points[0] - next).norm() <= settings_.eta_d;
  });
  if (step_on > u && in_range < settings_.n_conn)
    waits.push_back("needs " + std::to_string(settings_.n_conn) +
                    " robots in range: a step on, at u = " + metres(step_on) + " m, only " +
                    std::to_string(in_range) + " of the others stand within " +
                    metres(settings_.eta_d) + " m");
  // Robots standing within the safety distance of its path ahead.
  const double ahead = me.robot.limits.s_max * settings_.dt * settings_.horizon;
  for (const auto& [id, plan] : plans_) {
    if (id == robot_id) continue;
    const double d =
        scenario::enforcedSafeDistance(settings_, me.robot.limits, member(id).robot.limits);
    const Eigen::Vector2d there = plan.points.empty() ? Eigen::Vector2d::Zero() : plan.points[0];
    for (double a = u; a <= std::min(u + ahead, me.robot.path.length()); a += 0.05) {
      if ((me.robot.path.position(a) - there).norm() < d) {
        waits.push_back("robot " + std::to_string(id) + " is in its way at u = " + metres(a) +
                        " m");
        break;
      }
    }
  }
  return waits;
}

void SequentialPlanner::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &options_);
  solver_.setTimeBudgets(options_);
}

RoundReport SequentialPlanner::plan(long step, const std::map<int, RobotState>& start) {
  const Deadline::Clock::time_point t0 = Deadline::Clock::now();
  RoundReport report;
  report.step = step;
  report.order = decisionOrder(step, start);
  trackProgress(step, start, &report);
  // A stuck robot solves first, with the others' plans in force as they stand (and may
  // have been promoted in right of way: promote).
  std::stable_partition(report.order.begin(), report.order.end(), [this](int id) {
    const auto it = progress_.find(id);
    return it != progress_.end() && it->second.stuck;
  });
  int fallbacks = 0;
  const Deadline deadline = options_.deterministic
                                ? Deadline::none()
                                : Deadline::after(t0, options_.round_time_budget * settings_.dt);
  std::map<int, PlanOutcome> round =
      solveRound(step, start, report.order, deadline, &fallbacks, &report.braking_for_dropped);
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
          solveRound(step, start, reordered, deadline, &retry_fallbacks, nullptr);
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
