// Post-processing of a recorded run (the rmse_report tool): for every actual pose of a
// robot, the desired pose at that very instant from the plan in force then (the latest
// whose effective time has passed, read with RobotPlan::stateAt exactly as the follower
// reads it — never nearest-timestamp matching); tracking errors and their RMS; arrival;
// the constraint audit from the actual positions; localisation error against the
// simulator's truth. ROS-free: the tool reads the bag into a RunRecording.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mvpc_testbed/eval/measured_run.h"
#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

struct TimedPose {
  double t = 0.0;  // s on the run's clock (the message's stamp)
  path::PlanarPose pose;
};

struct TimedPlan {
  double effective = 0.0;  // s on the run's clock: the plan's header.stamp
  // s on the run's clock when it was recorded (NaN: unknown). A plan received after its
  // stamp was not in force for the follower from its stamp on (a planner running late).
  double received = std::numeric_limits<double>::quiet_NaN();
  plan::RobotPlan plan;
};

// One robot's recorded messages, in any order (they are sorted; repeated stamps dropped).
struct RobotRecording {
  std::vector<TimedPlan> plans;
  std::vector<TimedPose> pose;          // robot_<id>/pose: localiser or simulated truth
  std::vector<TimedPose> ground_truth;  // robot_<id>/ground_truth: simulation only
};

struct RunRecording {
  double epoch = 0.0;                    // s on the run's clock: t0 (/run_epoch)
  std::map<int, RobotRecording> robots;  // by robot id
};

enum class ActualSource { kPose, kGroundTruth };

struct ReportSettings {
  ActualSource actual = ActualSource::kPose;  // what the robot really did
  // s after the epoch: samples outside [from, to] are left out of every figure.
  double from = 0.0;
  double to = std::numeric_limits<double>::infinity();
  double goal_tolerance = 0.05;         // m from the goal ...
  double rest_speed = 0.01;             // ... at an actual speed below this (m/s) is arrival
  double speed_window = 0.5;            // s: actual speed = displacement over this window, centred
  double projection_window = 0.3;       // m: the smallest path window searched (as the planner)
  double audit_period = 0.02;           // s between the audit's samples of pairwise distances
  double connectivity_tolerance = 0.0;  // m beyond eta_d still counted as a link
};

// At one actual pose: the desired state then and the errors. Errors are actual minus
// desired except along-track, which is desired progress minus actual progress (> 0:
// the robot lags its plan).
struct TrackingSample {
  double t = 0.0;            // s after the epoch
  long step = 0;             // RH step of the plan in force
  path::PlanarPose desired;  // ps(u_d), heading of the path's tangent there
  path::PlanarPose actual;
  double desired_u = 0.0;      // m along the path (unwrapped on a loop)
  double actual_u = 0.0;       // m: projection of the actual position onto the path
                               // (within [0, U] on an open path; unwrapped on a loop)
  double planned_speed = 0.0;  // m/s, the plan's speed at t
  double actual_speed = 0.0;   // m/s, over speed_window around t
  double error = 0.0;          // m, |actual - desired| in the plane
  double along = 0.0;          // m, desired_u - actual_u
  double cross = 0.0;          // m, signed distance from the path (> 0: left of it)
  double heading = 0.0;        // rad, actual yaw - desired heading, wrapped to (-pi, pi]
};

// RMS and maximum of one error; rms and max are -1 with no samples.
struct ErrorSummary {
  long samples = 0;
  double rms = -1.0;
  double max = -1.0;  // of the absolute value
};

struct RobotReport {
  int robot_id = -1;
  std::vector<TrackingSample> samples;            // one per actual pose in the window under a plan
  ErrorSummary position, along, cross, heading;   // heading in rad
  std::map<long, ErrorSummary> position_by_step;  // split by the RH step in force
  double arrival = -1.0;      // s after the epoch; -1: not seen at rest at its goal (or a loop)
  int plans = 0;              // plans recorded (all, not only those in the window)
  int fallbacks = 0;          // of them, the previous plan shifted (4.18)
  int late_plans = 0;         // of them, received after their stamp
  double max_lateness = 0.0;  // s, the latest of those
  // Pose against interpolated ground truth, at the pose times in the window; samples = 0
  // when either is missing.
  ErrorSummary localisation_position, localisation_heading;
};

struct PairDistances {
  std::vector<std::pair<int, int>> pairs;     // robot ids, a < b
  std::vector<double> t;                      // s after the epoch, every audit_period
  std::vector<std::vector<double>> distance;  // [sample][pair], m
};

struct RunAudit {
  bool audited = false;         // false: fewer than two robots with overlapping actual tracks
  double from = 0.0, to = 0.0;  // s after the epoch: where every audited track has samples
  std::vector<int> robot_ids;   // robots audited
  MeasuredAudit measured;       // min pairwise distance (times after the epoch), and the
                                // (robot, step instant) pairs short of n_conn within eta_d
  double time_short = 0.0;      // s during which some robot had fewer than n_conn within eta_d
  std::map<int, double> time_short_by_robot;  // s
  // Largest excess over eta_d of a robot's n_conn-th nearest neighbour (< 0: never short).
  double worst_link_gap = 0.0;
  int plans = 0, fallbacks = 0, late_plans = 0;  // over every robot
  double max_lateness = 0.0;                     // s
  PairDistances pair_distances;
};

struct RunReport {
  std::vector<RobotReport> robots;  // the scenario's robots, in its order
  RunAudit audit;
  std::vector<std::string> warnings;  // what is missing or was left out
};

RunReport makeRunReport(const scenario::Scenario& scenario, const RunRecording& recording,
                        const ReportSettings& settings = ReportSettings());

// a - b wrapped to (-pi, pi].
double angleDifference(double a, double b);

}  // namespace mvpc::eval
