// The one safety distance: what the planner enforces between two robots at its checked
// instants (safety_subsamples per step), so that they never come closer than d_safe at
// any instant in between. The loader (starts, goals, coordination diagrams), the planner
// and the audits' reports all take it from here.
#pragma once

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::scenario {

// Distance enforced between robots with limits `a` and `b` at every checked instant,
// at rest included (a constant: the planner's rows do not know the speeds).
double enforcedSafeDistance(const PlannerSettings& settings, const Limits& a, const Limits& b);

}  // namespace mvpc::scenario
