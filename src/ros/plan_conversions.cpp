#include "plan_conversions.h"

#include <algorithm>
#include <cmath>

namespace mvpc::ros_adapters {

mvpc_testbed::RobotPlan toMsg(const planner::RobotPlan& plan, const ros::Time& stamp) {
  mvpc_testbed::RobotPlan msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "arena";
  msg.robot_id = plan.robot_id;
  msg.step = plan.step;
  msg.expires = stamp + ros::Duration(std::min(plan.lifetime, plan.horizon() * plan.dt));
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
  msg.solve_path = planner::toString(plan.stats.path);
  msg.solve_ms = plan.stats.wall_ms;
  msg.nlp_solves = plan.stats.nlp_solves;
  msg.bb_nodes = plan.stats.bb_nodes;
  msg.ipopt_iterations = plan.stats.ipopt_iterations;
  return msg;
}

bool fromMsg(const mvpc_testbed::RobotPlan& msg, planner::RobotPlan* plan, std::string* error) {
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
                std::to_string(msg.points.size()) + " points, " +
                std::to_string(msg.links.size()) + " link sets");
  if (!std::isfinite(msg.dt) || msg.dt <= 0.0) return fail("dt must be finite and > 0");
  if (msg.expires <= msg.header.stamp) return fail("expires is not after header.stamp");
  if (!std::isfinite(msg.start_u) || !std::isfinite(msg.start_s) || msg.start_s < 0.0)
    return fail("start state not finite or negative speed");
  for (size_t k = 0; k < h; ++k) {
    if (!std::isfinite(msg.speeds[k]) || msg.speeds[k] < 0.0 ||
        !std::isfinite(msg.arc_lengths[k]) || !std::isfinite(msg.points[k].x) ||
        !std::isfinite(msg.points[k].y))
      return fail("non-finite or negative value at step " + std::to_string(k + 1));
  }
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
  // In doubles: ros::Time's difference throws beyond a 32-bit Duration (fuzz_plan_message).
  plan->lifetime = msg.expires.toSec() - msg.header.stamp.toSec();
  plan->stats = {};
  for (planner::SolvePath path :
       {planner::SolvePath::kAtGoal, planner::SolvePath::kFixedLinks,
        planner::SolvePath::kNearestLinks, planner::SolvePath::kBranchAndBound,
        planner::SolvePath::kFallback, planner::SolvePath::kFrozen})
    if (msg.solve_path == planner::toString(path)) plan->stats.path = path;
  plan->stats.wall_ms = msg.solve_ms;
  plan->stats.nlp_solves = msg.nlp_solves;
  plan->stats.bb_nodes = msg.bb_nodes;
  plan->stats.ipopt_iterations = msg.ipopt_iterations;
  return true;
}

}  // namespace mvpc::ros_adapters
