#include "mvpc_testbed/control/trajectory_follower.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "mvpc_testbed/check/check.h"

namespace mvpc::control {
namespace {

// The reference counts as at rest at the path end within the planner's arrival
// tolerance (PlannerOptions::arrival_tolerance, m and m/s).
constexpr double kReferenceAtRest = 1e-3;

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

// What update() itself relies on (the rest of checkFollowerSettings is tuning sense).
[[maybe_unused]] bool usable(const FollowerSettings& s) {
  return s.pose_timeout > 0.0 && s.v_max >= 0.0 && s.w_max >= 0.0 && s.goal_tolerance >= 0.0 &&
         s.projection_window > 0.0 && s.max_path_offset > 0.0;
}

// The integral behind a term gain x integral when the gain changes from `before` to
// `after`: the same term while the gain stays on, else a fresh start.
double carriedIntegral(double integral, double before, double after) {
  return before > 0.0 && after > 0.0 ? integral * before / after : 0.0;
}

}  // namespace

const char* toString(FollowerStatus status) {
  switch (status) {
    case FollowerStatus::kTracking:
      return "tracking";
    case FollowerStatus::kNoPlan:
      return "no plan";
    case FollowerStatus::kPlanStale:
      return "plan stale (past its horizon)";
    case FollowerStatus::kPlanExpired:
      return "plan expired (not replaced in time)";
    case FollowerStatus::kNoPose:
      return "no pose";
    case FollowerStatus::kPoseStale:
      return "pose stale";
    case FollowerStatus::kPoseInvalid:
      return "pose invalid (not finite)";
    case FollowerStatus::kOffPath:
      return "off its path (farther than max_path_offset)";
    case FollowerStatus::kAtGoal:
      return "at goal";
    case FollowerStatus::kEstop:
      return "emergency stop";
  }
  return "?";
}

FollowerSettings followerSettingsFor(const scenario::Limits& limits, double margin) {
  FollowerSettings settings;
  settings.v_max = margin * limits.s_max;
  settings.w_max = margin * limits.omega_max;
  return settings;
}

std::vector<scenario::SettingField<FollowerSettings>> followerSettingFields(
    const scenario::Limits& limits) {
  using scenario::settingField;
  using S = FollowerSettings;
  return {
      settingField<S>(
          "rate", 1.0, 1000.0, [](auto& s) -> auto& { return s.rate; }),
      settingField<S>(
          "pose_timeout", 0.01, 10.0, [](auto& s) -> auto& { return s.pose_timeout; }),
      settingField<S>(
          "along/kp", 0.0, 100.0, [](auto& s) -> auto& { return s.gains.along_kp; }),
      settingField<S>(
          "along/ki", 0.0, 100.0, [](auto& s) -> auto& { return s.gains.along_ki; }),
      settingField<S>(
          "along/kd", 0.0, 10.0, [](auto& s) -> auto& { return s.gains.along_kd; }),
      settingField<S>(
          "along/integral_max", 0.0, 10.0,
          [](auto& s) -> auto& { return s.gains.along_integral_max; }),
      settingField<S>(
          "cross/kp", 0.0, 1e4, [](auto& s) -> auto& { return s.gains.cross_kp; }),
      settingField<S>(
          "cross/ki", 0.0, 1e6, [](auto& s) -> auto& { return s.gains.cross_ki; }),
      settingField<S>(
          "cross/integral_max", 0.0, 100.0,
          [](auto& s) -> auto& { return s.gains.cross_integral_max; }),
      settingField<S>(
          "heading/kp", 0.0, 1e3, [](auto& s) -> auto& { return s.gains.heading_kp; }),
      settingField<S>(
          "v_max", limits.s_max, 10.0, [](auto& s) -> auto& { return s.v_max; }),
      settingField<S>(
          "w_max", limits.omega_max, 50.0, [](auto& s) -> auto& { return s.w_max; }),
      settingField<S>(
          "goal_tolerance", 0.0, 1.0, [](auto& s) -> auto& { return s.goal_tolerance; }),
      settingField<S>(
          "projection_window", 0.01, 10.0, [](auto& s) -> auto& { return s.projection_window; }),
      settingField<S>(
          "max_path_offset", 0.01, 10.0, [](auto& s) -> auto& { return s.max_path_offset; }),
  };
}

std::optional<scenario::SettingProblem> checkFollowerSettings(const FollowerSettings& settings,
                                                              const scenario::Limits& limits) {
  if (auto problem = scenario::checkBounds(followerSettingFields(limits), settings)) return problem;
  // Steering is third order in distance travelled (update()): stable only for ki < kh kc.
  const FollowerGains& g = settings.gains;
  if (g.cross_ki > 0.0 && g.cross_ki >= g.heading_kp * g.cross_kp)
    return scenario::SettingProblem{"cross/ki", g.cross_ki,
                                    "must be below heading/kp x cross/kp = " +
                                        scenario::formatNumber(g.heading_kp * g.cross_kp) +
                                        " (otherwise the cross-track loop is unstable)"};
  return std::nullopt;
}

TrajectoryFollower::TrajectoryFollower(const scenario::Robot& robot,
                                       const FollowerSettings& settings)
    : robot_(robot), settings_(settings) {
  MVPC_CHECK(usable(settings));
}

void TrajectoryFollower::setSettings(const FollowerSettings& settings) {
  MVPC_CHECK(usable(settings));
  const FollowerGains& before = settings_.gains;
  const FollowerGains& after = settings.gains;
  along_integral_ = carriedIntegral(along_integral_, before.along_ki, after.along_ki);
  cross_integral_ = carriedIntegral(cross_integral_, before.cross_ki, after.cross_ki);
  settings_ = settings;  // the integrals' new bounds apply at the next tick
}

bool TrajectoryFollower::addPlan(const plan::ScheduledPlan& scheduled, std::string* error) {
  const plan::RobotPlan& plan = scheduled.plan;
  auto fail = [error](const std::string& why) {
    *error = why;
    return false;
  };
  if (plan.robot_id != robot_.id)
    return fail("plan for robot " + std::to_string(plan.robot_id) + ", this is robot " +
                std::to_string(robot_.id));
  if (plan.horizon() == 0 || plan.arc_lengths.size() != plan.speeds.size())
    return fail("malformed plan: " + std::to_string(plan.speeds.size()) + " speeds, " +
                std::to_string(plan.arc_lengths.size()) + " arc lengths");
  if (!(plan.dt > 0.0) || !std::isfinite(scheduled.effective) || std::isnan(scheduled.expires))
    return fail("dt must be > 0, the effective time finite and the expiry a number");
  if (scheduled.effective < in_force_since_)
    return fail("takes effect before the plan in force (out of order)");
  plans_.add(scheduled);  // same instant: the newer one wins
  return true;
}

void TrajectoryFollower::setPose(const path::PlanarPose& pose, double stamp) {
  has_pose_ = true;
  pose_valid_ = std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw) &&
                std::isfinite(stamp);
  if (pose_valid_) {
    pose_ = pose;
    pose_stamp_ = stamp;
  }
}

void TrajectoryFollower::desiredAt(double t, double* u, double* s) const {
  MVPC_CHECK(in_force_ != nullptr);
  const plan::RobotPlan& plan = in_force_->plan;
  const double tau = t - in_force_since_;
  if (tau >= 0.0) {
    plan.stateAt(tau, u, s);
    return;
  }
  // A pose taken just before this plan took effect: the plan's start state, carried back.
  *u = plan.start_u + plan.start_s * tau;
  *s = plan.start_s;
}

TrajectoryFollower::Errors TrajectoryFollower::measureErrors(double u_desired) {
  const path::SplinePath& path = robot_.path;
  const Eigen::Vector2d p(pose_.x, pose_.y);
  // Near the last projection; the window widens by how far the robot can have gone since.
  const double hint = has_projection_ ? last_projection_ : u_desired;
  const double window =
      settings_.projection_window +
      (has_projection_ ? settings_.v_max * std::max(0.0, pose_stamp_ - last_projection_stamp_)
                       : 0.0);
  const double u_measured = path.project(p, hint, window);
  has_projection_ = true;
  last_projection_ = u_measured;
  last_projection_stamp_ = pose_stamp_;

  const path::PathSample at = path.sample(u_measured);
  const Eigen::Vector2d tangent = at.first.normalized();
  const Eigen::Vector2d left(-tangent.y(), tangent.x());
  Errors e;
  e.cross = left.dot(p - at.position);
  e.offset = (p - at.position).norm();
  e.heading = wrapAngle(pose_.yaw - std::atan2(tangent.y(), tangent.x()));
  e.along = u_desired - u_measured;
  // A loop's plan is unwrapped, the projection is not: the error is the short way round.
  if (path.closed()) e.along = std::remainder(e.along, path.length());
  return e;
}

void TrajectoryFollower::resetFeedback() {
  has_previous_tick_ = false;
  along_integral_ = 0.0;
  cross_integral_ = 0.0;
  has_previous_along_ = false;
  along_rate_ = 0.0;
}

FollowerOutput TrajectoryFollower::stop(FollowerStatus status, FollowerOutput out) {
  resetFeedback();
  out.status = status;
  out.v = 0.0;
  out.w = 0.0;
  return out;
}

double TrajectoryFollower::watchdogDeadline() const {
  double deadline = std::numeric_limits<double>::infinity();
  if (in_force_ != nullptr) {
    const plan::RobotPlan& plan = in_force_->plan;
    deadline = std::min(in_force_->expires, in_force_since_ + plan.horizon() * plan.dt);
  }
  if (has_pose_) deadline = std::min(deadline, pose_stamp_ + settings_.pose_timeout);
  return deadline;
}

FollowerOutput TrajectoryFollower::update(double now) {
  FollowerOutput out;
  in_force_ = plans_.advanceTo(now);  // time only moves on: older plans are dropped
  if (in_force_ != nullptr) in_force_since_ = in_force_->effective;
  const plan::RobotPlan* plan = in_force_ != nullptr ? &in_force_->plan : nullptr;
  double u_d = 0.0, s_d = 0.0;
  if (plan != nullptr) {
    desiredAt(now, &u_d, &s_d);
    const Eigen::Vector2d p = robot_.path.position(u_d);
    out.has_reference = true;
    out.reference = {p.x(), p.y(), robot_.path.heading(u_d)};
    out.reference_u = u_d;
    out.reference_s = s_d;
  }
  if (estop_) return stop(FollowerStatus::kEstop, out);
  if (has_pose_ && !pose_valid_) return stop(FollowerStatus::kPoseInvalid, out);
  if (plan == nullptr) return stop(FollowerStatus::kNoPlan, out);
  const double horizon_end = in_force_since_ + plan->horizon() * plan->dt;
  if (now > horizon_end) return stop(FollowerStatus::kPlanStale, out);
  if (now > in_force_->expires) return stop(FollowerStatus::kPlanExpired, out);
  if (!has_pose_) return stop(FollowerStatus::kNoPose, out);
  if (now - pose_stamp_ > settings_.pose_timeout) return stop(FollowerStatus::kPoseStale, out);

  // Errors at the instant the pose was taken: between poses (timer ticks) the feedback
  // holds while the feed-forward follows the clock, so a pose's age is not mistaken for
  // an along-track error.
  double u_pose = 0.0, s_pose = 0.0;
  desiredAt(pose_stamp_, &u_pose, &s_pose);
  const Errors e = measureErrors(u_pose);
  out.along_error = e.along;
  out.cross_error = e.cross;
  out.heading_error = e.heading;
  if (e.offset > settings_.max_path_offset) return stop(FollowerStatus::kOffPath, out);

  const path::SplinePath& path = robot_.path;
  if (!robot_.loop && s_d <= kReferenceAtRest && u_d >= path.length() - kReferenceAtRest &&
      std::hypot(pose_.x - robot_.goal().x(), pose_.y - robot_.goal().y()) <=
          settings_.goal_tolerance)
    return stop(FollowerStatus::kAtGoal, out);

  const FollowerGains& g = settings_.gains;
  // Integrate over the time since the last tick (none on the first tick after a stop);
  // a gap longer than the pose timeout cannot occur while tracking.
  const double dt =
      has_previous_tick_ ? std::clamp(now - previous_tick_, 0.0, settings_.pose_timeout) : 0.0;
  has_previous_tick_ = true;
  previous_tick_ = now;
  // d(along error)/dt between distinct poses only: timer ticks repeat the last pose.
  if (has_previous_along_ && pose_stamp_ > previous_along_stamp_)
    along_rate_ = (e.along - previous_along_) / (pose_stamp_ - previous_along_stamp_);
  if (!has_previous_along_ || pose_stamp_ > previous_along_stamp_) {
    has_previous_along_ = true;
    previous_along_ = e.along;
    previous_along_stamp_ = pose_stamp_;
  }

  // Speed: feed-forward plus PID on the along-track error. Anti-windup by conditional
  // integration: while the command sits at a limit, errors pushing further past it are not
  // integrated; the integral's own contribution is bounded too.
  auto speed = [&](double integral) {
    return s_d + g.along_kp * e.along + g.along_ki * integral + g.along_kd * along_rate_;
  };
  const double v_before = speed(along_integral_);
  if (!((v_before >= settings_.v_max && e.along > 0.0) || (v_before <= 0.0 && e.along < 0.0)))
    along_integral_ += e.along * dt;
  if (g.along_ki > 0.0) {
    const double bound = g.along_integral_max / g.along_ki;
    along_integral_ = std::clamp(along_integral_, -bound, bound);
  }
  const double v = std::clamp(speed(along_integral_), 0.0, settings_.v_max);

  // Turn rate: feed-forward s kappa (4.3) minus a steering curvature times the commanded
  // speed. In distance sigma travelled, with w = v kappa - v (kc e_c + ki I + kh e_h) (the
  // feed-forward s kappa(u_d) is v kappa at the robot once it tracks), I = integral of e_c
  // dsigma, and the linearised unicycle de_c/dsigma = e_h, de_h/dsigma = w / v - kappa:
  //   e_c''' + kh e_c'' + kc e_c' + ki e_c = 0,
  // stable for kh, kc > 0 and 0 <= ki < kh kc (Routh); ki = 0, kh = 2 sqrt(kc) is
  // critically damped with a decay length 1 / sqrt(kc) (10 cm at the defaults). Steering
  // in distance, not time, makes the path convergence independent of speed and keeps a
  // robot at rest from spinning on pose noise (its command is v = 0).
  auto steering = [&](double integral) {
    return g.cross_kp * e.cross + g.cross_ki * integral + g.heading_kp * e.heading;
  };
  const double w_ff = s_d * path.curvature(u_d);
  const double w_before = w_ff - v * steering(cross_integral_);
  // Integrating e_c adds -v ki e_c ds to w: skip it while that pushes w further past a limit.
  const double w_push = -e.cross;
  if (!((w_before >= settings_.w_max && w_push > 0.0) ||
        (w_before <= -settings_.w_max && w_push < 0.0)))
    cross_integral_ += e.cross * v * dt;
  if (g.cross_ki > 0.0) {
    const double bound = g.cross_integral_max / g.cross_ki;
    cross_integral_ = std::clamp(cross_integral_, -bound, bound);
  }
  const double w =
      std::clamp(w_ff - v * steering(cross_integral_), -settings_.w_max, settings_.w_max);

  out.status = FollowerStatus::kTracking;
  out.v = v;
  out.w = w;
  return out;
}

}  // namespace mvpc::control
