#include "mvpc_testbed/planner/right_of_way.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvpc_testbed/planner/constraint_set.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"

namespace mvpc::planner {

std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance) {
  return conflictZones(scenario::pathCells(robot.path), scenario::pathCells(other.path), other.id,
                       distance);
}

std::vector<ConflictZone> conflictZones(const scenario::PathCells& mine,
                                        const scenario::PathCells& theirs, int other_id,
                                        double distance) {
  // The pair's coordination diagram with the other's path as rows, blocked generously:
  // every cell any point of which comes within `distance` (an outer approximation, where
  // the loader's diagram is an inner one), so a rest outside the zones surely leaves the
  // other's way free.
  const scenario::DiagramGrid grid =
      scenario::diagramGrid(theirs, mine, distance + (mine.cell + theirs.cell) * (1.0 + 1e-6));
  // until[b]: how far along its path the other must be before this robot may rest in its
  // cell b — past the farthest point at which the two would be too close (-1: never).
  std::vector<double> until(mine.centres.size(), -1.0);
  for (int a = 0; a < static_cast<int>(grid.rows.size()); ++a) {
    for (const scenario::BlockedRun& run : grid.rows[a]) {
      for (int b = run.from; b <= run.to; ++b) until[b] = std::max(until[b], (a + 1) * theirs.cell);
    }
  }
  // Runs of blocked cells, cut where the other's `until` spreads by more than
  // kUntilSpread, each with the largest `until` of its cells: the robot may follow the
  // other into a long shared stretch as the other moves on.
  constexpr double kUntilSpread = 0.05;  // m
  std::vector<ConflictZone> zones;
  double lowest = 0.0;
  for (int b = 0; b < static_cast<int>(until.size()); ++b) {
    if (until[b] < 0.0) continue;
    const bool extends =
        !zones.empty() && zones.back().to >= b * mine.cell - 1e-9 &&
        std::max(zones.back().other_until, until[b]) - std::min(lowest, until[b]) <= kUntilSpread;
    if (extends) {
      zones.back().to = (b + 1) * mine.cell;
      zones.back().other_until = std::max(zones.back().other_until, until[b]);
      lowest = std::min(lowest, until[b]);
    } else {
      zones.push_back({other_id, b * mine.cell, (b + 1) * mine.cell, until[b]});
      lowest = until[b];
    }
  }
  return zones;
}

bool blocksAtGoal(const std::vector<ConflictZone>& zones, const scenario::Robot& robot) {
  return !robot.loop && !zones.empty() && zones.back().to >= robot.path.length() - 1e-9;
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
  const double goal = rq.robot->path.length();
  for (auto it = ahead.rbegin(); it != ahead.rend(); ++it) {
    if (it->second < lo - kSlack || it->first > hi) continue;  // out of reach
    // A zone reaching the goal leaves no room past it: resting at the goal is inside it.
    if (it->first >= goal - kSlack) continue;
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
