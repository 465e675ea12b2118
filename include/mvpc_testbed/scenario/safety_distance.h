// The one safety distance: what the planner enforces between two robots at its checked
// instants (safety_subsamples per step), so that they never come closer than d_safe at
// any instant in between, on curved paths too. The loader (starts, goals, coordination
// diagrams), the planner and the audits' reports all take it from here.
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

// A bound of |d2p/dt2| for a robot with these limits moving along its path under the
// planner's constraints: sqrt((omega_max s_max)^2 + max(a_max, -a_min)^2), m/s^2.
double accelerationBound(const Limits& limits);

// Distance enforced between robots with limits `a` and `b` at every checked instant,
// at rest included (a constant: the planner's rows do not know the speeds), margin
// included: sqrt((d_safe + bow)^2 + ((s_a + s_b) tau / 2)^2) + kPlanningMargin, tau =
// dt / safety_subsamples, with the bow of the two curved motions (accelerationBound(a) +
// accelerationBound(b)) tau^2 / 8.
double enforcedSafeDistance(const PlannerSettings& settings, const Limits& a, const Limits& b);

}  // namespace mvpc::scenario
