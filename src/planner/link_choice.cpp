#include "mvpc_testbed/planner/link_choice.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace mvpc::planner {

namespace {
constexpr double kPathSample = 0.05;  // m along a path: well below any eta_d
}  // namespace

Links mustLinks(const PlanRequest& rq) {
  const int h = rq.settings->horizon;
  Links must(h);
  for (const Neighbour& nb : rq.others) {
    for (int k = 0; k < h && k < static_cast<int>(nb.counts_on_me.size()); ++k) {
      if (nb.counts_on_me[k]) must[k].push_back(nb.robot->id);
    }
  }
  return must;
}

std::optional<Eigen::Vector2d> uncoveredPoint(const scenario::Robot& robot, double from_u,
                                              const std::vector<Neighbour>& others, int n_conn,
                                              double eta_d) {
  if (robot.loop || n_conn <= 0) return std::nullopt;
  std::vector<Eigen::Vector2d> goals;
  for (const Neighbour& nb : others)
    if (!nb.robot->loop) goals.push_back(nb.robot->goal());
  const double last = robot.path.length();
  for (double u = std::max(0.0, from_u);; u = std::min(last, u + kPathSample)) {
    const Eigen::Vector2d here = robot.path.position(u);
    const auto covering = std::count_if(goals.begin(), goals.end(),
                                        [&](const auto& g) { return (g - here).norm() <= eta_d; });
    if (covering < n_conn) return here;
    if (u >= last) return std::nullopt;
  }
}

Company::Company(const PlanRequest& rq)
    : Company(*rq.robot, rq.start.u, rq.others, rq.settings->n_conn, rq.settings->eta_d) {}

bool Company::givenBy(const Neighbour& other) const {
  if (!uncovered_ || holdsStill(*other.plan)) return false;
  const auto known = given_.find(other.robot->id);
  if (known != given_.end()) return known->second;
  const path::SplinePath& path = other.robot->path;
  const double length = path.length();
  bool passes = false;
  for (double u = std::max(0.0, other.plan->start_u); !passes;
       u = std::min(length, u + kPathSample)) {
    passes = (path.position(u) - *uncovered_).norm() <= eta_d_;
    if (u >= length) break;
  }
  given_.emplace(other.robot->id, passes);
  return passes;
}

Links declaredLinks(const PlanRequest& rq, const Links& kept, const RobotPlan& plan,
                    const Company& company) {
  const int h = rq.settings->horizon, need = rq.settings->n_conn;
  const double eta = rq.settings->eta_d;
  Links declared(h);
  for (int k = 0; k < h && k < static_cast<int>(kept.size()); ++k) {
    // Any robot in range in the plan as solved may be counted on, not only the links the
    // solve was held to.
    std::vector<std::tuple<int, double, int>> ranked;  // (preference, distance, id)
    for (const Neighbour& nb : rq.others) {
      const int id = nb.robot->id;
      const double d = (nb.plan->points[k] - plan.points[k]).norm();
      const bool kept_link = std::find(kept[k].begin(), kept[k].end(), id) != kept[k].end();
      if (!kept_link && d > eta + kLinkSlack) continue;
      const bool counts_on_me = k < static_cast<int>(nb.counts_on_me.size()) && nb.counts_on_me[k];
      const bool still = holdsStill(*nb.plan);
      const int preference = counts_on_me && !still ? 3 : company.givenBy(nb) ? 0 : still ? 1 : 2;
      ranked.emplace_back(preference, d, id);
    }
    std::sort(ranked.begin(), ranked.end());
    for (int r = 0; r < need && r < static_cast<int>(ranked.size()); ++r)
      declared[k].push_back(std::get<2>(ranked[r]));
    std::sort(declared[k].begin(), declared[k].end());
  }
  return declared;
}

bool holdsStill(const RobotPlan& plan) {
  return plan.solve_path == SolvePath::kAtGoal || plan.solve_path == SolvePath::kFrozen ||
         plan.solve_path == SolvePath::kWaiting;
}

Links holdingLinks(const std::vector<Neighbour>& others, const RobotPlan& hold,
                   const RobotPlan* previous, int n_conn, double eta_d, const Company& company) {
  const int h = hold.horizon();
  Links links(h);
  for (int k = 0; k < h; ++k) {
    std::vector<std::tuple<int, double, int>> ranked;  // (preference, distance, id)
    const std::vector<int>* before =
        previous != nullptr && k < previous->horizon() ? &previous->links[k] : nullptr;
    for (const Neighbour& nb : others) {
      if (k >= nb.plan->horizon()) continue;
      // A link planned to the range is met to within the solver's tolerance.
      const double d = (nb.plan->points[k] - hold.points[k]).norm();
      if (d > eta_d + kLinkSlack) continue;
      const int id = nb.robot->id;
      const bool relied_on =
          before != nullptr && std::find(before->begin(), before->end(), id) != before->end();
      const int preference = company.givenBy(nb)    ? (relied_on ? 0 : 1)
                             : holdsStill(*nb.plan) ? 2
                             : relied_on            ? 3
                                                    : 4;
      ranked.emplace_back(preference, d, id);
    }
    std::sort(ranked.begin(), ranked.end());
    for (int r = 0; r < n_conn && r < static_cast<int>(ranked.size()); ++r)
      links[k].push_back(std::get<2>(ranked[r]));
    std::sort(links[k].begin(), links[k].end());
  }
  return links;
}

Links chooseLinks(const PlanRequest& rq, const RequestGeometry& geo, const Links& must,
                  const Links* preferred, const RobotPlan& guess) {
  const int h = rq.settings->horizon, need = rq.settings->n_conn;
  const double eta = rq.settings->eta_d;
  Links links = must;
  for (int k = 1; k <= h; ++k) {
    std::vector<int>& chosen = links[k - 1];
    const auto has = [&chosen](int id) {
      return std::find(chosen.begin(), chosen.end(), id) != chosen.end();
    };
    const auto near_guess = [&](std::size_t n) {
      return (geo.instantTarget(n, k) - guess.points[k - 1]).norm();
    };
    if (preferred != nullptr && k - 1 < static_cast<int>(preferred->size())) {
      // Keep a previous choice only where it does not hold the robot back.
      for (int id : (*preferred)[k - 1]) {
        if (static_cast<int>(chosen.size()) >= need) break;
        for (std::size_t n = 0; n < rq.others.size(); ++n) {
          if (rq.others[n].robot->id == id && !has(id) && near_guess(n) <= eta)
            chosen.push_back(id);
        }
      }
    }
    std::vector<std::pair<double, int>> by_distance;
    for (std::size_t n = 0; n < rq.others.size(); ++n) {
      const int id = rq.others[n].robot->id;
      if (has(id) || !geo.withinReach(n, k, eta)) continue;
      by_distance.emplace_back(near_guess(n), id);
    }
    std::sort(by_distance.begin(), by_distance.end());
    for (const auto& [d, id] : by_distance) {
      if (static_cast<int>(chosen.size()) >= need) break;
      chosen.push_back(id);
    }
  }
  return links;
}

RobotPlan freeMotion(const PlanRequest& rq, bool end_at_rest) {
  const scenario::Limits& l = rq.robot->limits;
  const int h = rq.settings->horizon;
  const double dt = rq.settings->dt;
  RobotPlan free;
  free.dt = dt;
  free.start_u = rq.start.u;
  free.start_s = rq.start.s;
  free.speeds.resize(h);
  double s = rq.start.s;
  for (int k = 0; k < h; ++k) free.speeds[k] = s = std::min(l.s_max, s + l.a_max * dt);
  if (end_at_rest) {
    double next = 0.0;
    for (int k = h - 1; k >= 0; --k) {
      free.speeds[k] = next = std::min(free.speeds[k], k == h - 1 ? 0.0 : next - l.a_min * dt);
    }
  }
  plan::integrate(rq.robot->path, &free);
  if (!rq.robot->loop) {
    for (int k = 0; k < h; ++k) {
      free.points[k] =
          rq.robot->path.position(std::min(free.arc_lengths[k], rq.robot->path.length()));
    }
  }
  return free;
}

RobotPlan warmStartMotion(const PlanRequest& rq, const std::vector<double>& speeds) {
  RobotPlan guess;
  guess.dt = rq.settings->dt;
  guess.start_u = rq.start.u;
  guess.start_s = rq.start.s;
  guess.speeds.assign(speeds.begin(), speeds.begin() + rq.settings->horizon);
  plan::integrate(rq.robot->path, &guess);
  return guess;
}

std::string relaxedBinaries(const PlanRequest& rq, const RequestGeometry& geo, const Links& must,
                            std::vector<Binary>* binaries, std::vector<LinkCountRow>* rows) {
  const int h = rq.settings->horizon;
  for (int k = 1; k <= h; ++k) {
    const int need = rq.settings->n_conn - static_cast<int>(must[k - 1].size());
    if (need <= 0) continue;
    LinkCountRow row;
    for (std::size_t n = 0; n < rq.others.size(); ++n) {
      const int id = rq.others[n].robot->id;
      if (std::find(must[k - 1].begin(), must[k - 1].end(), id) != must[k - 1].end()) continue;
      if (!geo.linkable(n, k)) continue;
      row.binaries.push_back(static_cast<int>(binaries->size()));
      binaries->push_back({k, n, id});
    }
    if (static_cast<int>(row.binaries.size()) < need) {
      return "at step " + std::to_string(k) + " only " +
             std::to_string(must[k - 1].size() + row.binaries.size()) +
             " robots can be in range, n_conn is " + std::to_string(rq.settings->n_conn);
    }
    row.rhs = need;
    rows->push_back(row);
  }
  return "";
}

}  // namespace mvpc::planner
