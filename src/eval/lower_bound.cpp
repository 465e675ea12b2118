#include "mvpc_testbed/eval/lower_bound.h"

#include <algorithm>
#include <cmath>

#include "mvpc_testbed/check/check.h"

namespace mvpc::eval {

long minimalSoloSteps(double distance, double start_speed, const scenario::Limits& limits,
                      double dt, double tolerance) {
  MVPC_CHECK(dt > 0.0 && limits.s_max > 0.0 && limits.a_max > 0.0 && limits.a_min < 0.0);
  MVPC_CHECK(start_speed >= 0.0 && start_speed <= limits.s_max && tolerance >= 0.0);
  const double target = distance - tolerance;
  const double brake = -limits.a_min * dt;  // m/s of speed shed per step at most
  // Fewer steps than it takes to brake from the start speed to the tolerance, and the
  // envelope would start below the start speed: no admissible sequence.
  const long k_brake =
      static_cast<long>(std::ceil(std::max(0.0, start_speed - tolerance) / brake - 1e-12));
  // The most distance in `steps` steps (the envelope's trapezoidal sum).
  const auto most = [&](long steps) {
    double covered = 0.0;
    for (long k = 0; k <= steps; ++k) {
      const double e = std::min({start_speed + limits.a_max * dt * k, limits.s_max,
                                 tolerance + brake * static_cast<double>(steps - k)});
      covered += (k == 0 || k == steps ? 0.5 : 1.0) * e * dt;
    }
    return covered;
  };
  // 1e-9 m of slack for the rounding of the sum: a bound may err low, never high.
  const auto reaches = [&](long steps) { return most(steps) >= target - 1e-9; };
  if (reaches(k_brake)) return k_brake;
  // most() does not decrease: double until it reaches, then bisect (lo fails, hi reaches).
  long lo = k_brake, hi = std::max(1L, 2 * k_brake);
  while (!reaches(hi)) lo = hi, hi *= 2;
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    (reaches(mid) ? hi : lo) = mid;
  }
  return hi;
}

std::optional<CompletionBound> completionLowerBound(const scenario::Scenario& scenario,
                                                    double tolerance) {
  std::optional<CompletionBound> bound;
  for (const scenario::Robot& r : scenario.robots) {
    if (r.loop) continue;
    const long steps =
        minimalSoloSteps(r.path.length(), r.start_speed, r.limits, scenario.planner.dt, tolerance);
    const double time = steps * scenario.planner.dt;
    if (!bound || time > bound->time) bound = CompletionBound{time, r.id};
  }
  return bound;
}

}  // namespace mvpc::eval
