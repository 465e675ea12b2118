// Two-robot crossings whose optimum is worked out by hand, for the reference's tests
// (test_reference: the MILP's lower bound; test_planner_reference: with the upper bound).
#pragma once

#include <string>

#include "mvpc_testbed/scenario/scenario_loader.h"

namespace mvpc::test {

// Two straight paths crossing at right angles; s_max 0.2 m/s, a +-0.1 m/s^2, dt 1 s,
// d_safe 0.4 m, no connectivity. `first` and `second` are the waypoint lists; `planner_extra`
// more planner settings (", key: value, ...").
inline scenario::Scenario crossing(const std::string& first, const std::string& second,
                                   const std::string& planner_extra = "") {
  return scenario::parseScenario(R"(
name: crossing
arena: {width: 7, height: 7}
limits: {s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.4, eta_d: 3.0, n_conn: 0)" +
                                     planner_extra + R"(}
robots:
  - {id: 1, tag: {id: 0}, waypoints: )" +
                                     first + R"(}
  - {id: 2, tag: {id: 1}, waypoints: )" +
                                     second + R"(}
)",
                                 "crossing");
}

// Solo, from rest, 4 m: speeds 0, .1, .2, ..., .2, .1, 0 cover .4 + .2 (K - 4) m in K steps:
// K = 22 covers 4.0 m; K = 21 only 3.8 m (3.8015 with the audit's 1 mm / 1 mm/s arrival
// tolerance), short of 3.999. At full speed u(k) = 0.2 k - 0.2 for 2 <= k <= 20.
constexpr long kSoloSteps = 22;

// Robot 1 runs along y = 1 from x = 0.5 to 4.5 (4 m) and meets robot 2's path x = 3.5 at
// u1 = 3.0; robot 2 runs up x = 3.5 from y = 0.3 to 4.3 (4 m) and meets robot 1's path at
// u2 = 0.7. In the diagram the blocked set is the disc of radius 0.4 about (3.0, 0.7).
// Robot 2 first, both at full speed (the solo profiles): the curve is u1 = u2 (the same
// profile), 2.3 / sqrt(2) = 1.63 m from the disc's centre at its nearest: never blocked. So
// the optimum is the solo minimum, 22 s, with robot 2 first. Robot 1 first would cost:
// robot 2 may not pass u2 = 0.7 before robot 1 has passed u1 = 3.4 (step 18), 30 s or so.
// swapped: robot 2 listed first (the fast order is "i first" instead of "j first").
inline scenario::Scenario asymmetricCrossing(bool swapped) {
  const std::string horizontal = "[[0.5, 1.0], [4.5, 1.0]]";
  const std::string vertical = "[[3.5, 0.3], [3.5, 4.3]]";
  return swapped ? crossing(vertical, horizontal) : crossing(horizontal, vertical);
}
constexpr double kAsymmetricOptimum = 22.0;  // s

// Both paths meet at their middles: robot 1 along y = 2 from x = 0 to 4, robot 2 up x = 2
// from y = 0 to 4; the disc of radius 0.4 about (2, 2). Lower: completing in 22 steps
// leaves each robot at most (4.0 + 0.0015) - 3.999 = 2.5 mm short of its full-speed
// profile at every step, so at step 11 both are within 2.5 mm of u = 2.0, the disc's
// centre: 23 s at least. Upper: robot 1 at full speed (22 s) and robot 2 the same profile
// delayed by d steps. Where both are at full speed, robot 2 is 0.2 d m behind: with x = u1
// - 2, the distance sqrt(x^2 + (x - 0.2 d)^2) is least at x = 0.1 d, 0.1 d sqrt(2), which
// is >= 0.4 from d = 3 (0.424 m); so 25 s is feasible. The optimum lies in [23, 25] s.
inline scenario::Scenario symmetricCrossing() {
  return crossing("[[0.0, 2.0], [4.0, 2.0]]", "[[2.0, 0.0], [2.0, 4.0]]");
}
constexpr double kSymmetricAtLeast = 23.0, kSymmetricAtMost = 25.0;  // s

// A long path and a short one whose full-speed profiles meet at the crossing, so the
// order matters. Robot 1 runs along y = 2 from x = 0.5 to 6.5 (6 m; solo 5 L + 2 = 32 s),
// robot 2 up x = 2 from y = 0.5 to 3.5 (3 m; solo 17 s); both reach the crossing at u = 1.5,
// flat out at t = 8.5 s. Ten safety sub-samples a step, so the enforced distance is
// D = hypot(0.4 + 0.447 * 0.1^2 / 8, 0.02) + 1e-4 = 0.4012 m.
// - Robot 1 first: it runs its solo profile and robot 2, delayed, still arrives long
//   before 32 s (delayed by d s both flat out, the nearest approach is 0.1 d sqrt(2), so
//   d = 3 clears D: 17 + 3 = 20 s). The optimum is robot 1's solo time, 32 s.
// - Robot 2 first (the wrong order), it runs its solo profile, u2 = 0.2 (t - 1); robot 1
//   must pass behind it, outside the ellipse (u1 - 1.5)^2 + 0.04 (t - 8.5)^2 < 0.16 in the
//   (t, u1) plane (d_safe at every instant, which D ensures). The fastest such u1 is the
//   line of slope 0.2 (s_max) tangent to it, 0.2 (t - 8.5) + 1.5 - sqrt(0.04 * 4 + 0.16)
//   = 0.2 (t - 1 - 2 sqrt(2)): the solo profile 2.83 s late, arrival >= 34.83 s, so 35 s
//   in whole steps. Delayed by exactly 3 s, robot 1 passes at 0.1 * 3 * sqrt(2) = 0.424 m
//   >= D: 35 s is reached. The wrong order costs 35 - 32 = 3 s.
// long_first: robot 1 listed first (right of way, and the given decision order).
inline scenario::Scenario orderCrossing(bool long_first) {
  return crossing(
      "[[0.5, 2.0], [6.5, 2.0]]", "[[2.0, 0.5], [2.0, 3.5]]",
      std::string(", safety_subsamples: 10, order: ") + (long_first ? "[1, 2]" : "[2, 1]"));
}
constexpr double kOrderOptimum = 32.0, kWrongOrderCompletion = 35.0;  // s

}  // namespace mvpc::test
