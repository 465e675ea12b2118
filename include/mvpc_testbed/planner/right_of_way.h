// Right of way: where on its path a robot may not come to rest while a robot it gives
// way to still has to pass (conflict zones), and so where its plan may end (resting
// gaps). A robot gives way to every robot of higher priority, and to any robot its goal
// would block for good (SequentialPlanner).
#pragma once

#include <utility>
#include <vector>

#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

// Zones of `robot`'s path against `other`'s, from the pair's coordination diagram: the
// stretches where the robot at rest would come within `distance` of some point of the
// other's path, each with how far the other must be along its path before it no longer
// would (the largest such point over the zone, zones cut so that it spreads by at most
// 5 cm: a robot may follow another through a long shared stretch). By increasing u.
std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance);
// The same from the paths' cells (scenario::pathCells), computed once per robot.
std::vector<ConflictZone> conflictZones(const scenario::PathCells& mine,
                                        const scenario::PathCells& theirs, int other_id,
                                        double distance);

// Whether `robot` at rest at its goal lies in one of `zones` (its zones against one other
// robot): it would block that robot for good once there, so it must let it pass first.
bool blocksAtGoal(const std::vector<ConflictZone>& zones, const scenario::Robot& robot);

// Intervals [lo, hi] of u where the plan may come to rest, best (farthest) first: the
// gaps between the zones ahead whose other robot has not passed yet, within `reach` (m
// from the start). Unrestricted (-kInfinity, kInfinity) comes last, and only when the
// robot's own shifted previous plan does not rest in a gap either (no previous plan, or
// one caught inside a zone): otherwise failing every gap means keeping that plan (4.18),
// which never parks the robot where it blocks another. A loop, or a request without
// zones, rests anywhere.
std::vector<std::pair<double, double>> restingGaps(const PlanRequest& request, double reach);

}  // namespace mvpc::planner
