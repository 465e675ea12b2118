// libFuzzer: the input decoded into a geometry_msgs/PoseStamped (any stamp and frame,
// numbers that may be NaN or infinite, a quaternion given raw or from a yaw) as it could
// arrive from the localiser over the network, through the follower's path: fromPoseMsg,
// then, when accepted, a TrajectoryFollower of the five-robot scenario on a plan moving
// at 80 % of s_max, ticked at a few times around the pose's stamp. The property: never a
// robot command computed from bad input (message_support.h, checkCommand).
#include "message_support.h"
#include "pose_conversions.h"

namespace {

using mvpc::fuzz::number;

geometry_msgs::PoseStamped decodePose(FuzzedDataProvider& in) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp.sec = in.ConsumeIntegral<uint32_t>();
  msg.header.stamp.nsec = in.ConsumeIntegral<uint32_t>();  // unnormalised, as a sender may
  msg.header.frame_id = in.ConsumeBool() ? "arena" : in.ConsumeRandomLengthString(16);
  msg.pose.position.x = number(in, -1.0, 6.0);
  msg.pose.position.y = number(in, -1.0, 6.0);
  msg.pose.position.z = number(in, -1.0, 1.0);
  auto& q = msg.pose.orientation;
  if (in.ConsumeBool()) {
    const double yaw = number(in, -7.0, 7.0), tilt = number(in, -0.05, 0.05);
    q.x = std::sin(0.5 * tilt);
    q.z = std::cos(0.5 * tilt) * std::sin(0.5 * yaw);
    q.w = std::cos(0.5 * tilt) * std::cos(0.5 * yaw);
  } else {
    q.x = number(in, -1.0, 1.0);
    q.y = number(in, -1.0, 1.0);
    q.z = number(in, -1.0, 1.0);
    q.w = number(in, -1.0, 1.0);
  }
  return msg;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const mvpc::scenario::Scenario& sc = mvpc::fuzz::fiveRobots();
  FuzzedDataProvider in(data, size);
  const mvpc::scenario::Robot& robot = mvpc::fuzz::anyRobot(in);
  const geometry_msgs::PoseStamped msg = decodePose(in);

  mvpc::path::PlanarPose pose;
  std::string error;
  if (!mvpc::ros_adapters::fromPoseMsg(msg, &pose, &error)) return 0;

  mvpc::control::TrajectoryFollower follower(robot,
                                             mvpc::control::followerSettingsFor(robot.limits));
  mvpc::plan::RobotPlan plan;
  plan.robot_id = robot.id;
  plan.dt = sc.planner.dt;
  plan.start_u = in.ConsumeFloatingPointInRange(0.0, robot.path.length());
  plan.start_s = 0.8 * robot.limits.s_max;
  plan.speeds.assign(sc.planner.horizon, plan.start_s);
  mvpc::plan::integrate(robot.path, &plan);
  const double stamp = msg.header.stamp.toSec(), span = plan.horizon() * plan.dt;
  // The plan took effect up to a horizon before the pose (a pose before it now and then).
  const double effective = stamp - in.ConsumeFloatingPointInRange(-0.5, span);
  if (!follower.addPlan({plan, effective}, &error)) return 0;
  follower.setPose(pose, stamp);
  mvpc::fuzz::tickAndCheck(in, follower, stamp, -0.5, 0.5);
  return 0;
}
