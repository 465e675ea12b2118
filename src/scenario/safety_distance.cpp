#include "mvpc_testbed/scenario/safety_distance.h"

#include <algorithm>
#include <cmath>

namespace mvpc::scenario {

double accelerationBound(const Limits& limits) {
  // p'' = kappa s^2 N + a T with T and N orthogonal; the turn-rate cap keeps |kappa| s <=
  // omega_max at every instant of a step and s <= s_max, and a = ds/dt stays within
  // [a_min, a_max] (speed is linear within a step).
  return std::hypot(limits.omega_max * limits.s_max, std::max(limits.a_max, -limits.a_min));
}

double enforcedSafeDistance(const PlannerSettings& settings, const Limits& a, const Limits& b) {
  // Between two checked instants tau apart the relative position r = p_a - p_b leaves the
  // chord between its two checked values by at most bow = (|p_a''| + |p_b''|) tau^2 / 8, and
  // that chord, at most (s_a + s_b) tau long with both ends D from the origin, passes no
  // closer than sqrt(D^2 - (chord / 2)^2). So D^2 = (d_safe + bow)^2 + (chord / 2)^2 keeps
  // |r| >= d_safe at every instant (docs/planner.md "Constraints over the whole step").
  const double tau = settings.dt / settings.safety_subsamples;
  const double bow = (accelerationBound(a) + accelerationBound(b)) * tau * tau / 8.0;
  const double half_chord = 0.5 * (a.s_max + b.s_max) * tau;
  return std::hypot(settings.d_safe + bow, half_chord) + kPlanningMargin;
}

double plannedRange(const PlannerSettings& settings) { return settings.eta_d - kPlanningMargin; }

}  // namespace mvpc::scenario
