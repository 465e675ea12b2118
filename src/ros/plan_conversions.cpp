#include "plan_conversions.h"

#include <algorithm>
#include <cmath>

namespace mvpc::ros_adapters {
namespace {

// Bounds far beyond any arena, far enough inside double's range that the follower's
// integration (u0 + s f + a f^2 / 2, a = ds / dt) stays finite: finite but absurd plans
// (speeds of 1e300 m/s, a dt of 1e-300 s) gave a NaN reference, undefined behaviour in the
// path projection (fuzz_plan_message), or full-speed commands towards no sane point.
constexpr double kMaxMetres = 1e6;             // |arc length|, |x|, |y|
constexpr double kMaxSpeed = 100.0;            // m/s
constexpr double kMinDt = 1e-3, kMaxDt = 1e3;  // s

bool finiteWithin(double v, double bound) { return std::isfinite(v) && std::abs(v) <= bound; }

}  // namespace

mvpc_testbed::RobotPlan toMsg(const plan::RobotPlan& plan, const ros::Time& stamp,
                              const ros::Time& expires) {
  mvpc_testbed::RobotPlan msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "arena";
  msg.robot_id = plan.robot_id;
  msg.step = plan.step;
  msg.expires = std::min(expires, stamp + ros::Duration(plan.horizon() * plan.dt));
  msg.dt = plan.dt;
  msg.start_u = plan.start_u;
  msg.start_s = plan.start_s;
  msg.speeds = plan.speeds;
  msg.arc_lengths = plan.arc_lengths;
  msg.points.resize(plan.points.size());
  for (size_t k = 0; k < plan.points.size(); ++k) {
    msg.points[k].x = plan.points[k].x();
    msg.points[k].y = plan.points[k].y();
  }
  msg.links.resize(plan.links.size());
  for (size_t k = 0; k < plan.links.size(); ++k) msg.links[k].robot_ids = plan.links[k];
  msg.fallback = plan.fallback;
  msg.solve_path = plan::toString(plan.solve_path);
  return msg;
}

bool fromMsg(const mvpc_testbed::RobotPlan& msg, plan::ScheduledPlan* scheduled,
             std::string* error) {
  const size_t h = msg.speeds.size();
  auto fail = [error](const std::string& why) {
    *error = why;
    return false;
  };
  if (msg.header.stamp.isZero()) return fail("header.stamp is zero");
  if (h == 0) return fail("empty plan (no speeds)");
  if (msg.arc_lengths.size() != h || msg.points.size() != h ||
      (!msg.links.empty() && msg.links.size() != h))
    return fail("mis-sized plan: " + std::to_string(h) + " speeds, " +
                std::to_string(msg.arc_lengths.size()) + " arc lengths, " +
                std::to_string(msg.points.size()) + " points, " + std::to_string(msg.links.size()) +
                " link sets");
  if (!(msg.dt >= kMinDt && msg.dt <= kMaxDt)) return fail("dt must be in [0.001, 1000] s");
  if (msg.expires <= msg.header.stamp) return fail("expires is not after header.stamp");
  if (!finiteWithin(msg.start_u, kMaxMetres) || !finiteWithin(msg.start_s, kMaxSpeed) ||
      msg.start_s < 0.0)
    return fail("start state not finite, out of range or negative speed");
  for (size_t k = 0; k < h; ++k) {
    if (!finiteWithin(msg.speeds[k], kMaxSpeed) || msg.speeds[k] < 0.0 ||
        !finiteWithin(msg.arc_lengths[k], kMaxMetres) ||
        !finiteWithin(msg.points[k].x, kMaxMetres) || !finiteWithin(msg.points[k].y, kMaxMetres))
      return fail("non-finite, out of range or negative value at step " + std::to_string(k + 1));
  }
  plan::RobotPlan* plan = &scheduled->plan;
  plan->robot_id = msg.robot_id;
  plan->step = msg.step;
  plan->dt = msg.dt;
  plan->start_u = msg.start_u;
  plan->start_s = msg.start_s;
  plan->speeds = msg.speeds;
  plan->arc_lengths = msg.arc_lengths;
  plan->points.resize(h);
  for (size_t k = 0; k < h; ++k) plan->points[k] = {msg.points[k].x, msg.points[k].y};
  plan->links.assign(h, {});
  for (size_t k = 0; k < msg.links.size(); ++k) plan->links[k] = msg.links[k].robot_ids;
  plan->fallback = msg.fallback;
  // An unknown solve_path (a newer planner's) is only telemetry: taken as a fallback.
  if (!plan::solvePathFromString(msg.solve_path, &plan->solve_path))
    plan->solve_path = plan::SolvePath::kFallback;
  // In doubles: ros::Time's difference throws beyond a 32-bit Duration (fuzz_plan_message).
  scheduled->effective = msg.header.stamp.toSec();
  scheduled->expires = msg.expires.toSec();
  return true;
}

}  // namespace mvpc::ros_adapters
