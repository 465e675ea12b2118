// A lower bound on a scenario's completion time: the largest of the robots' solo
// discrete-time minima. Alone, a robot still moves by the planner's trapezoidal step
// u(k) = u(k-1) + (s(k-1) + s(k)) dt / 2 with 0 <= s <= s_max and
// a_min dt <= s(k) - s(k-1) <= a_max dt, from its start speed, and has arrived once
// u >= U - tolerance at s <= tolerance (eval::audit's arrival rule). No robot, and so no
// scenario, completes sooner, whatever the others do. The turn-rate cap, u <= U and the
// plans' end at rest after H steps are left out: dropping constraints can only make the
// solo minimum smaller, so the bound stays below what the planner can do.
#pragma once

#include <optional>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

// Fewest steps K after which a robot starting at speed start_speed (in [0, s_max]) can
// have covered at least distance - tolerance and be at speed <= tolerance (m, m/s).
//
// Exact: for a given K, every admissible speed sequence lies pointwise below
//   e(k) = min(start_speed + a_max dt k, s_max, tolerance - a_min dt (K - k))
// (forward from the start, the cap, backward from the end), and e is itself admissible
// (each of the three moves by a_max dt, 0 or a_min dt per step, and so does their
// minimum) when e(0) = start_speed, i.e. when K is long enough to brake. The most
// distance in K steps is therefore dt (e(0) / 2 + e(1) + ... + e(K-1) + e(K) / 2), which
// does not decrease with K; K is the first for which it reaches distance - tolerance.
long minimalSoloSteps(double distance, double start_speed, const scenario::Limits& limits,
                      double dt, double tolerance = 0.0);

struct CompletionBound {
  double time = 0.0;  // s, K dt of the slowest robot
  int robot = -1;     // its id
};

// The largest solo minimum over the robots on open paths (loop robots never complete);
// none when every robot is on a loop.
std::optional<CompletionBound> completionLowerBound(const scenario::Scenario& scenario,
                                                    double tolerance = 0.0);

}  // namespace mvpc::eval
