#include "mvpc_testbed/scenario/safety_distance.h"

#include <cmath>

namespace mvpc::scenario {

double enforcedSafeDistance(const PlannerSettings& settings, const Limits& a, const Limits& b) {
  // Two robots moving (s_a + s_b) dt / m relative to each other between checked instants
  // pass no closer than sqrt(D^2 - (that / 2)^2) (DESIGN.md 4.13*, straight paths).
  const double half_chord = 0.5 * (a.s_max + b.s_max) * settings.dt / settings.safety_subsamples;
  return std::sqrt(settings.d_safe * settings.d_safe + half_chord * half_chord) + kPlanningMargin;
}

double plannedRange(const PlannerSettings& settings) { return settings.eta_d - kPlanningMargin; }

}  // namespace mvpc::scenario
