// Constraint audit of an executed run: recomputes distances, connectivity and each robot's
// own limits from the motion itself (arc length and speed at every step instant, speed
// linear within a step, position on the robot's path), at the instants and at sub-samples
// within each step. It never looks at the planner's own constraint values.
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
  // Slack on each robot's own limits: well above the planner's feasibility tolerance
  // (1e-7 on its constraint rows), well below anything a robot would notice.
  double speed_tolerance = 1e-6;         // m/s, on 0 <= s <= s_max
  double acceleration_tolerance = 1e-6;  // m/s^2, on a_min <= a <= a_max
  double turn_rate_tolerance = 1e-6;     // rad/s, on |s kappa| <= omega_max
  double overrun_tolerance = 1e-6;       // m, on u <= U
};

// The worst sample of one kind of limit: the value against the limit it is held to
// (ratio() > 1: beyond it), whose and when. robot -1: nothing sampled.
struct LimitPeak {
  double value = 0.0;  // s (m/s), |a| (m/s^2), |s kappa| (rad/s) or u (m)
  double limit = 0.0;  // s_max, a_max or -a_min (the side a is on), omega_max or U
  int robot = -1;
  double time = 0.0;  // s; for an acceleration, the start of its step
  double ratio() const { return limit > 0.0 ? value / limit : 0.0; }
};

struct AuditResult {
  double min_pair_distance = 0.0;  // m, over every sub-sample; inf with fewer than 2 robots
  int closest_a = -1, closest_b = -1;
  double closest_time = 0.0;        // s
  int safety_violations = 0;        // (pair, step) with any sub-sample closer than d_safe
  int connectivity_violations = 0;  // (robot, instant) with fewer than n_conn within eta_d
  // Each robot's own limits (robot.limits), checked at the sub-samples of every step
  // (both ends included): (robot, step) counts.
  int speed_violations = 0;         // s < 0 or s > s_max
  int acceleration_violations = 0;  // (s(k+1) - s(k)) / dt outside [a_min, a_max]
  int turn_rate_violations = 0;     // |s kappa(u)| > omega_max
  int goal_overrun_violations = 0;  // u > U on an open path
  LimitPeak peak_speed;             // largest s / s_max
  double min_speed = 0.0;           // m/s, lowest of any robot (< 0 is a speed violation)
  LimitPeak peak_acceleration;      // largest a / a_max or a / a_min
  LimitPeak peak_turn_rate;         // largest |s kappa| / omega_max
  LimitPeak peak_progress;          // largest u / U over the open paths
  // Robots on open paths that arrived: the first instant at the goal at rest. Loop
  // robots have no goal and no arrival.
  std::map<int, double> arrival_time;  // s
  bool all_arrived = false;            // every open-path robot (true when all are loops)
  // Last arrival; -1 unless all_arrived and some robot is on an open path.
  double completion_time = -1.0;  // s
};

// trajectories: one per robot of the scenario, all of the same length.
AuditResult audit(const scenario::Scenario& scenario,
                  const std::vector<ExecutedTrajectory>& trajectories,
                  const AuditSettings& settings = AuditSettings());

// Position at time tau into step k (0 <= tau <= dt), speed linear within the step.
double arcLengthWithinStep(double u0, double s0, double s1, double dt, double tau);

}  // namespace mvpc::eval
