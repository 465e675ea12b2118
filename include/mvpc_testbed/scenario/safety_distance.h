// The one safety distance: what the planner enforces between two robots at its checked
// instants (safety_subsamples per step), so that they never come closer than d_safe at
// any instant in between. The loader (starts, goals, coordination diagrams), the planner
// and the audits' reports all take it from here.
#pragma once

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::scenario {

// m: the planner plans this far inside both distances (d_safe out, eta_d in), so that
// plans integrated from Ipopt's solutions — which meet constraints only to within its
// tolerance — still keep d_safe and eta_d exactly when executed and audited.
constexpr double kPlanningMargin = 1e-4;

// The communication range the planner plans links to: eta_d less the margin. The loader's
// n_conn checks use it too.
double plannedRange(const PlannerSettings& settings);

// Distance enforced between robots with limits `a` and `b` at every checked instant,
// at rest included (a constant: the planner's rows do not know the speeds), margin included.
double enforcedSafeDistance(const PlannerSettings& settings, const Limits& a, const Limits& b);

}  // namespace mvpc::scenario
