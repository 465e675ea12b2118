// Right of way at crossings: where on its path a robot may not come to rest while a
// robot of higher priority still has to pass (conflict zones), and so where its plan
// may end (resting gaps).
#pragma once

#include <utility>
#include <vector>

#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

// Zones of `robot`'s path against `other`'s: where the two paths come closer than
// `distance` (sampled every 2 cm, widened by a sample each side).
std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance);

// Intervals [lo, hi] of u where the plan may come to rest, best (farthest) first: the
// gaps between the zones ahead whose other robot has not passed yet, within `reach` (m
// from the start). Unrestricted (-kInfinity, kInfinity) comes last, and only when the
// robot's own shifted previous plan does not rest in a gap either (no previous plan, or
// one caught inside a zone): otherwise failing every gap means keeping that plan (4.18),
// which never parks the robot where it blocks another. A loop, or a request without
// zones, rests anywhere.
std::vector<std::pair<double, double>> restingGaps(const PlanRequest& request, double reach);

}  // namespace mvpc::planner
