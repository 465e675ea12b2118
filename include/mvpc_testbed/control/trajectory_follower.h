// Per-robot trajectory follower (seed 4.3): turns the plan in force into a unicycle
// command (v, w). The desired state comes from the RobotPlan in force at the current time,
// integrated exactly as the planner assumed (RobotPlan::stateAt); feed-forward v = s,
// w = s kappa(u); PID feedback on the along-track error (to v) and on the cross-track and
// heading errors (to w); saturation to the robot's limits with anti-windup.
//
// Pure logic: the caller passes every time (seconds, any fixed epoch, e.g. ros::Time) —
// no clock is read here. Anything but normal tracking commands exactly zero (a
// differential-drive robot told (0, 0) stops) and resets the integrators.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/plan/plan_timeline.h"
#include "mvpc_testbed/scenario/scenario.h"
#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::control {

// Gains in the units stated; the cross-track and heading terms act per metre travelled
// (they are multiplied by the commanded speed, see TrajectoryFollower::update).
struct FollowerGains {
  double along_kp = 2.0;             // 1/s: m of along-track error -> m/s
  double along_ki = 1.0;             // 1/s^2 (with kp 2: critically damped, 1 rad/s)
  double along_kd = 0.0;             // dimensionless (off: the speed loop is first order)
  double along_integral_max = 0.05;  // m/s, largest speed the integral term may add
  double cross_kp = 100.0;           // 1/m^2: m of cross-track error -> rad per m travelled
  double cross_ki = 0.0;             // 1/m^3 (per m of error and m travelled)
  double cross_integral_max = 0.5;   // 1/m, largest curvature the integral term may add
  double heading_kp = 20.0;          // 1/m: rad of heading error -> rad per m travelled
};

struct FollowerSettings {
  double rate = 50.0;          // Hz, timer ticks between poses (the node's, not used here)
  double pose_timeout = 0.25;  // s, an older pose is stale: stop
  FollowerGains gains;
  // Command limits; followerSettingsFor() derives them from the robot's scenario limits
  // times kLimitMargin, so feedback has headroom above what the plan itself uses.
  double v_max = 0.24;             // m/s (>= 0; commands are never negative: plans never
                                   // reverse, and a robot ahead of its reference waits)
  double w_max = 1.2;              // rad/s
  double goal_tolerance = 0.02;    // m, robot within this of its goal (reference there): stop
  double projection_window = 0.3;  // m, the measured pose is projected within this (plus
                                   // v_max times the time since the last projection) of
                                   // the last projection: a path crossing does not jump
  double max_path_offset = 0.5;    // m, a robot farther than this from its projection onto
                                   // the path stops: feedback that far out would sweep it
                                   // through the arena; a person puts it back
};

// Feedback headroom above the scenario's s_max and omega_max.
constexpr double kLimitMargin = 1.2;

// Defaults with v_max, w_max = margin x the robot's s_max, omega_max.
FollowerSettings followerSettingsFor(const scenario::Limits& limits, double margin = kLimitMargin);

// Every numeric setting, named as in config/follower.yaml, with its bounds (v_max and w_max
// from the robot's s_max and omega_max up: limits below the scenario's would make the plans
// unreachable). cfg/Follower.cfg offers the ones safe to tune live under the same names
// with '/' as '_' and the same bounds (test_live_settings holds them equal).
std::vector<scenario::SettingField<FollowerSettings>> followerSettingFields(
    const scenario::Limits& limits);

// The one check of a follower's settings, for the node's loader and live tuning alike: every
// field in bounds, and the cross-track loop stable. The first problem, or none.
std::optional<scenario::SettingProblem> checkFollowerSettings(const FollowerSettings& settings,
                                                              const scenario::Limits& limits);

enum class FollowerStatus {
  kTracking,     // following the plan in force
  kNoPlan,       // no plan has taken effect yet
  kPlanStale,    // the plan in force is past its horizon and was not replaced
  kPlanExpired,  // the plan in force is past its expiry (ScheduledPlan::expires)
  kNoPose,       // no pose received yet
  kPoseStale,    // the latest pose is older than pose_timeout
  kPoseInvalid,  // the latest pose was not finite (rejected)
  kOffPath,      // the robot is farther than max_path_offset from its path
  kAtGoal,       // reference at rest at the path end and the robot within goal_tolerance
  kEstop,        // the emergency stop is engaged: held at zero until it is released
};
const char* toString(FollowerStatus status);

struct FollowerOutput {
  FollowerStatus status = FollowerStatus::kNoPlan;
  double v = 0.0, w = 0.0;     // command, m/s and rad/s (exactly 0 unless kTracking)
  bool has_reference = false;  // a plan is in force (also when stale: held at its end)
  path::PlanarPose reference;  // desired pose at the tick time: ps(u_d), tangent heading
  double reference_u = 0.0;    // m, desired arc length (unwrapped, as in the plan)
  double reference_s = 0.0;    // m/s, desired speed
  // Errors at the latest pose's instant (valid when status is kTracking or kAtGoal):
  double along_error = 0.0;    // m, desired minus projected arc length
  double cross_error = 0.0;    // m, signed distance from the path, left positive
  double heading_error = 0.0;  // rad, heading minus path tangent at the projection
};

class TrajectoryFollower {
 public:
  // The robot's path and limits are copied; settings must be valid (the node validates).
  TrajectoryFollower(const scenario::Robot& robot, const FollowerSettings& settings);

  // A plan that takes effect at scheduled.effective (its stamp: run epoch + step * dt)
  // and is not acted on after scheduled.expires. Plans not yet in force are kept; the
  // latest one in force is used. False (and *error says why) for another robot's plan, a
  // malformed one, or one older than the plan in force.
  bool addPlan(const plan::ScheduledPlan& scheduled, std::string* error);

  // The latest measured pose and its time. A non-finite pose is stored as invalid: the
  // follower stops until a finite one arrives.
  void setPose(const path::PlanarPose& pose, double stamp);

  // The emergency stop: while engaged every tick commands exactly zero, before anything
  // else is looked at; released, tracking resumes with the feedback reset.
  void setEstop(bool engaged) { estop_ = engaged; }
  bool estop() const { return estop_; }

  // One control tick at time `now`.
  FollowerOutput update(double now);

  // The instant after which the last tick's inputs are too old to track on: the plan in
  // force's expiry or horizon end, or the latest pose's stamp + pose_timeout, whichever
  // comes first (+inf with neither). A tick just after it stops the robot, so the node
  // schedules one there instead of waiting for the next periodic tick.
  double watchdogDeadline() const;

  const FollowerSettings& settings() const { return settings_; }
  // New (valid) settings from the next tick on, keeping the feedback state: an integral
  // whose gain stays on is rescaled so that its term (gain x integral) is unchanged, a
  // bumpless switch; one whose gain goes off, or comes on, restarts from zero (what it
  // summed while off never acted).
  void setSettings(const FollowerSettings& settings);

 private:
  struct Errors {
    double along = 0.0, cross = 0.0, heading = 0.0;
    double offset = 0.0;  // m, from the pose to its projection onto the path
  };
  // Desired arc length and speed of the plan in force at time t (its start state carried
  // back linearly for a t just before it took effect).
  void desiredAt(double t, double* u, double* s) const;
  Errors measureErrors(double u_desired);
  void resetFeedback();
  FollowerOutput stop(FollowerStatus status, FollowerOutput out);

  scenario::Robot robot_;
  FollowerSettings settings_;
  plan::PlanTimeline plans_;
  // The plan in force at the last tick (in plans_), or null; and since when it is.
  const plan::ScheduledPlan* in_force_ = nullptr;
  double in_force_since_ = -std::numeric_limits<double>::infinity();

  bool estop_ = false;
  bool has_pose_ = false, pose_valid_ = false;
  path::PlanarPose pose_;
  double pose_stamp_ = 0.0;

  // Feedback state (reset whenever the robot is stopped).
  bool has_projection_ = false;
  double last_projection_ = 0.0;        // m, wrapped on a loop
  double last_projection_stamp_ = 0.0;  // s, the pose it came from
  bool has_previous_tick_ = false;
  double previous_tick_ = 0.0;   // s
  double along_integral_ = 0.0;  // m s
  double cross_integral_ = 0.0;  // m^2 (cross-track error integrated over distance)
  bool has_previous_along_ = false;
  double previous_along_ = 0.0, previous_along_stamp_ = 0.0;
  double along_rate_ = 0.0;  // m/s, d(along error)/dt between distinct poses
};

}  // namespace mvpc::control
