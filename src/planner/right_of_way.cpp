#include "mvpc_testbed/planner/right_of_way.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mvpc_testbed/planner/constraint_set.h"

namespace mvpc::planner {

std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance) {
  std::vector<ConflictZone> zones;
  const double step = 0.02;
  const auto samples = [step](const path::SplinePath& p) {
    std::vector<Eigen::Vector2d> pts;
    const int n = std::max(1, static_cast<int>(std::ceil(p.length() / step)));
    for (int k = 0; k <= n; ++k) pts.push_back(p.position(p.length() * k / n));
    return pts;
  };
  const std::vector<Eigen::Vector2d> mine = samples(robot.path), theirs = samples(other.path);
  // Paths whose sampled bounding boxes stay `distance` apart have no zone.
  const auto box = [](const std::vector<Eigen::Vector2d>& pts) {
    Eigen::AlignedBox2d b;
    for (const Eigen::Vector2d& p : pts) b.extend(p);
    return b;
  };
  if (box(mine).exteriorDistance(box(theirs)) >= distance) return zones;
  const auto nearest = [](const Eigen::Vector2d& q, const std::vector<Eigen::Vector2d>& pts,
                          double* best) {
    int arg = 0;
    *best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double d = (pts[k] - q).squaredNorm();
      if (d < *best) {
        *best = d;
        arg = static_cast<int>(k);
      }
    }
    *best = std::sqrt(*best);
    return arg;
  };
  // The other's path stretch near this one: where it ends, the other has passed.
  double other_until = -1.0;
  for (std::size_t k = 0; k < theirs.size(); ++k) {
    double d = 0.0;
    nearest(theirs[k], mine, &d);
    if (d < distance) other_until = other.path.length() * k / (theirs.size() - 1);
  }
  if (other_until < 0.0) return zones;
  const double mine_step = robot.path.length() / (mine.size() - 1);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    double d = 0.0;
    nearest(mine[k], theirs, &d);
    if (d >= distance) continue;
    const double u = mine_step * k;
    if (!zones.empty() && u - zones.back().to <= 1.5 * mine_step) {
      zones.back().to = u;
    } else {
      zones.push_back({other.id, u, u, other_until + step});
    }
  }
  // Widen by a sample each side: the true boundary lies between samples.
  for (ConflictZone& z : zones) {
    z.from = std::max(0.0, z.from - mine_step);
    z.to = std::min(robot.path.length(), z.to + mine_step);
  }
  return zones;
}

std::vector<std::pair<double, double>> restingGaps(const PlanRequest& rq, double reach) {
  std::vector<std::pair<double, double>> gaps;
  if (rq.zones == nullptr || rq.robot->loop) {
    gaps.emplace_back(-kInfinity, kInfinity);
    return gaps;
  }
  std::vector<std::pair<double, double>> blocked;
  for (const ConflictZone& z : *rq.zones) {
    for (const Neighbour& nb : rq.others) {
      if (nb.robot->id == z.other && nb.plan->start_u < z.other_until)
        blocked.emplace_back(z.from, z.to);
    }
  }
  std::sort(blocked.begin(), blocked.end());
  const double lo = rq.start.u, hi = rq.start.u + reach;
  double free_from = -kInfinity;
  std::vector<std::pair<double, double>> ahead;
  for (const auto& [from, to] : blocked) {
    if (from > free_from) ahead.emplace_back(free_from, from);
    free_from = std::max(free_from, to);
  }
  ahead.emplace_back(free_from, kInfinity);
  // Ipopt meets the terminal bounds only to within its tolerance: allow for that.
  constexpr double kSlack = 1e-5;
  for (auto it = ahead.rbegin(); it != ahead.rend(); ++it) {
    if (it->second < lo - kSlack || it->first > hi) continue;  // out of reach
    gaps.push_back(*it);
  }
  const auto legal = [&ahead](double u) {
    return std::any_of(ahead.begin(), ahead.end(), [u](const auto& g) {
      return u >= g.first - kSlack && u <= g.second + kSlack;
    });
  };
  if (rq.previous == nullptr || !legal(rq.previous->arc_lengths.back())) {
    gaps.emplace_back(-kInfinity, kInfinity);
  }
  return gaps;
}

}  // namespace mvpc::planner
