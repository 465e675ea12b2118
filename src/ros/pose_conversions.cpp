#include "pose_conversions.h"

#include <cmath>

namespace mvpc::ros_adapters {
namespace {

// Far beyond any arena: a finite position of 1e308 m made the follower's steering infinite
// and, with the robot held at v = 0, its turn rate NaN (0 * inf; fuzz_plan_message).
constexpr double kMaxMetres = 1e6;

}  // namespace

geometry_msgs::PoseStamped toPoseMsg(const PlanarPose& pose, const ros::Time& stamp,
                                     const std::string& frame) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  msg.pose.position.x = pose.x;
  msg.pose.position.y = pose.y;
  msg.pose.orientation.z = std::sin(0.5 * pose.yaw);
  msg.pose.orientation.w = std::cos(0.5 * pose.yaw);
  return msg;
}

bool fromPoseMsg(const geometry_msgs::PoseStamped& msg, PlanarPose* pose, std::string* error,
                 const std::string& frame) {
  const auto& p = msg.pose.position;
  const auto& q = msg.pose.orientation;
  if (msg.header.stamp.isZero()) {
    *error = "header.stamp is zero";
    return false;
  }
  if (msg.header.frame_id != frame) {
    *error = "frame '" + msg.header.frame_id + "', expected '" + frame + "'";
    return false;
  }
  for (double v : {p.x, p.y, p.z, q.x, q.y, q.z, q.w}) {
    if (!std::isfinite(v)) {
      *error = "non-finite value";
      return false;
    }
  }
  for (double v : {p.x, p.y, p.z}) {
    if (std::abs(v) > kMaxMetres) {
      *error = "position beyond 1e6 m";
      return false;
    }
  }
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (std::abs(norm2 - 1.0) > 2e-3) {
    *error = "quaternion not of unit length (|q|^2 = " + std::to_string(norm2) + ")";
    return false;
  }
  pose->x = p.x;
  pose->y = p.y;
  // Heading of the body x axis projected on the floor (yaw of a ZYX decomposition).
  pose->yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return true;
}

}  // namespace mvpc::ros_adapters
