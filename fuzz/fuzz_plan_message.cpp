// libFuzzer: the input decoded into a mvpc_testbed/RobotPlan message (bounded arrays, any
// header stamp and expiry, numbers that may be NaN or infinite) as it could arrive from
// the network, through the follower's path: fromMsg, then, when accepted, a
// TrajectoryFollower of the five-robot scenario with a pose (through fromPoseMsg), ticked
// at a few times. The property: never a robot command computed from bad input
// (message_support.h, checkCommand).
#include "message_support.h"
#include "plan_conversions.h"
#include "pose_conversions.h"

namespace {

using mvpc::fuzz::number;

constexpr int kMaxHorizon = 40;
constexpr int kMaxLinks = 4;

mvpc_testbed::RobotPlan decodePlan(FuzzedDataProvider& in, const mvpc::scenario::Robot& robot) {
  mvpc_testbed::RobotPlan msg;
  msg.header.stamp.sec = in.ConsumeIntegral<uint32_t>();
  msg.header.stamp.nsec = in.ConsumeIntegral<uint32_t>();  // unnormalised, as a sender may
  msg.header.frame_id = in.ConsumeBool() ? "arena" : in.ConsumeRandomLengthString(16);
  msg.robot_id = in.ConsumeBool() ? robot.id : in.ConsumeIntegral<int32_t>();
  msg.step = in.ConsumeIntegral<int64_t>();
  msg.dt = number(in, 0.0, 2.0);
  if (in.ConsumeBool()) {  // a lifetime after the stamp, or any instant
    msg.expires = msg.header.stamp;
    msg.expires.sec += in.ConsumeIntegralInRange<uint32_t>(0, 60);
    msg.expires.nsec += in.ConsumeIntegralInRange<uint32_t>(0, 999999999);
  } else {
    msg.expires.sec = in.ConsumeIntegral<uint32_t>();
    msg.expires.nsec = in.ConsumeIntegral<uint32_t>();
  }
  msg.start_u = number(in, -1.0, robot.path.length() + 1.0);
  msg.start_s = number(in, 0.0, 1.0);
  const int h = in.ConsumeIntegralInRange(0, kMaxHorizon);
  const bool consistent = in.ConsumeBool();  // sizes agree (else each its own)
  const auto size = [&] { return consistent ? h : in.ConsumeIntegralInRange(0, kMaxHorizon); };
  msg.speeds.resize(h);
  for (double& s : msg.speeds) s = number(in, 0.0, 1.0);
  if (in.ConsumeBool() && std::isfinite(msg.dt) && msg.dt > 0.0) {
    // Arc lengths and points as the planner integrates them, so that the follower's
    // tracking code is reached with a coherent plan.
    mvpc::plan::RobotPlan plan;
    plan.dt = msg.dt;
    plan.start_u = msg.start_u;
    plan.start_s = msg.start_s;
    plan.speeds = msg.speeds;
    mvpc::plan::integrate(robot.path, &plan);
    msg.arc_lengths = plan.arc_lengths;
    msg.points.resize(plan.points.size());
    for (size_t k = 0; k < plan.points.size(); ++k) {
      msg.points[k].x = plan.points[k].x();
      msg.points[k].y = plan.points[k].y();
    }
  } else {
    msg.arc_lengths.resize(size());
    for (double& u : msg.arc_lengths) u = number(in, -1.0, robot.path.length() + 1.0);
    msg.points.resize(size());
    for (auto& p : msg.points) {
      p.x = number(in, -1.0, 6.0);
      p.y = number(in, -1.0, 6.0);
      p.z = number(in, -1.0, 1.0);
    }
  }
  msg.links.resize(in.ConsumeBool() ? size() : 0);
  for (auto& link : msg.links) {
    link.robot_ids.resize(in.ConsumeIntegralInRange(0, kMaxLinks));
    for (int32_t& id : link.robot_ids) id = in.ConsumeIntegral<int32_t>();
  }
  msg.fallback = in.ConsumeBool();
  msg.solve_path = in.ConsumeRandomLengthString(20);
  msg.solve_ms = number(in, 0.0, 1000.0);
  msg.nlp_solves = in.ConsumeIntegral<int32_t>();
  msg.bb_nodes = in.ConsumeIntegral<int32_t>();
  msg.ipopt_iterations = in.ConsumeIntegral<int32_t>();
  return msg;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const mvpc::scenario::Robot& robot = mvpc::fuzz::anyRobot(in);
  const mvpc_testbed::RobotPlan msg = decodePlan(in, robot);

  mvpc::plan::ScheduledPlan scheduled;
  std::string error;
  if (!mvpc::ros_adapters::fromMsg(msg, &scheduled, &error)) return 0;
  mvpc::control::TrajectoryFollower follower(robot,
                                             mvpc::control::followerSettingsFor(robot.limits));
  if (!follower.addPlan(scheduled, &error)) return 0;
  const mvpc::plan::RobotPlan& plan = scheduled.plan;
  const double effective = scheduled.effective;

  // The robot near its reference (or anywhere), its pose taken about when the plan holds.
  const double span = plan.horizon() * plan.dt;
  double u = 0.0, s = 0.0;
  plan.stateAt(std::clamp(in.ConsumeFloatingPointInRange(0.0, 1.0) * span, 0.0, span), &u, &s);
  const Eigen::Vector2d at = robot.path.position(u);
  // Through the pose message's validator, as the follower node takes it.
  const mvpc::path::PlanarPose measured{at.x() + number(in, -0.2, 0.2),
                                        at.y() + number(in, -0.2, 0.2),
                                        robot.path.heading(u) + number(in, -0.5, 0.5)};
  ros::Time pose_stamp;
  mvpc::path::PlanarPose pose;
  if (mvpc::fuzz::rosTime(mvpc::fuzz::clockTime(in, effective, -0.5, span + 0.5), &pose_stamp) &&
      mvpc::ros_adapters::fromPoseMsg(mvpc::ros_adapters::toPoseMsg(measured, pose_stamp), &pose,
                                      &error))
    follower.setPose(pose, pose_stamp.toSec());
  mvpc::fuzz::tickAndCheck(in, follower, effective, -0.5, span + 0.5);
  return 0;
}
