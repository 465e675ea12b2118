// Constraint audit of an executed run: recomputes distances and connectivity from the
// motion itself (arc length and speed at every step instant, speed linear within a step,
// position on the robot's path), at the instants and at sub-samples within each step.
// It never looks at the planner's own constraint values.
#pragma once

#include <map>
#include <vector>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

// A robot's executed motion at the step instants t = k dt, k = 0..K.
struct ExecutedTrajectory {
  int robot_id = -1;
  std::vector<double> u;  // m, arc length (unwrapped on a loop)
  std::vector<double> s;  // m/s
};

struct AuditSettings {
  int subsamples = 10;              // checked instants within each step (DESIGN: >= 10)
  double tolerance = 1e-6;          // m, slack on d_safe and eta_d
  double arrival_tolerance = 1e-3;  // m from the goal (and m/s) counts as arrived
};

struct AuditResult {
  double min_pair_distance = 0.0;  // m, over every sub-sample
  int closest_a = -1, closest_b = -1;
  double closest_time = 0.0;           // s
  int safety_violations = 0;           // (pair, step) with any sub-sample closer than d_safe
  int connectivity_violations = 0;     // (robot, instant) with fewer than n_conn within eta_d
  // Each robot's own limits, checked at the sub-samples of every step (robot, step) counts.
  // (Being filled in by the audit work of issue 15; zero until then.)
  int speed_violations = 0;         // s < 0 or s > s_max
  int acceleration_violations = 0;  // (s(k+1) - s(k)) / dt outside [a_min, a_max]
  int turn_rate_violations = 0;     // |s kappa(u)| > omega_max
  int goal_overrun_violations = 0;  // u > U on an open path
  std::map<int, double> arrival_time;  // s; robots that arrived
  double completion_time = -1.0;       // s, last arrival; -1 if some robot never arrived
};

// trajectories: one per robot of the scenario, all of the same length.
AuditResult audit(const scenario::Scenario& scenario,
                  const std::vector<ExecutedTrajectory>& trajectories,
                  const AuditSettings& settings = AuditSettings());

// Position at time tau into step k (0 <= tau <= dt), speed linear within the step.
double arcLengthWithinStep(double u0, double s0, double s1, double dt, double tau);

}  // namespace mvpc::eval
