// RobotPlan message <-> core struct: the round trip keeps every field, and malformed
// messages are refused with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "plan_conversions.h"
#include "solve_stats_conversions.h"

using mvpc::plan::RobotPlan;
using mvpc::plan::ScheduledPlan;
using mvpc::plan::SolvePath;
using mvpc::ros_adapters::fromMsg;
using mvpc::ros_adapters::toMsg;

namespace {

RobotPlan threeStepPlan() {
  RobotPlan plan;
  plan.robot_id = 7;
  plan.step = 12;
  plan.dt = 0.5;
  plan.start_u = 1.0;
  plan.start_s = 0.1;
  plan.speeds = {0.2, 0.1, 0.0};
  plan.arc_lengths = {1.075, 1.15, 1.175};  // trapezoids of 0.5 s each
  plan.points = {{1, 2}, {1.1, 2}, {1.2, 2}};
  plan.links = {{3}, {3, 4}, {}};
  plan.fallback = false;
  plan.solve_path = SolvePath::kBranchAndBound;
  return plan;
}

// threeStepPlan()'s message, spoilt, is refused with a reason containing `phrase`.
void expectRefused(const char* name, void (*spoil)(mvpc_testbed::RobotPlan*), const char* phrase) {
  auto msg = toMsg(threeStepPlan(), ros::Time(106.0));
  spoil(&msg);
  ScheduledPlan out;
  std::string error;
  EXPECT_FALSE(fromMsg(msg, &out, &error)) << name;
  EXPECT_NE(error.find(phrase), std::string::npos) << name << ": " << error;
}

}  // namespace

TEST(PlanConversions, RoundTripKeepsEveryField) {
  const RobotPlan plan = threeStepPlan();
  const auto msg = toMsg(plan, ros::Time(106.0));
  EXPECT_EQ(msg.header.frame_id, "arena");
  EXPECT_EQ(msg.solve_path, "branch-and-bound");
  ScheduledPlan scheduled;
  std::string error;
  ASSERT_TRUE(fromMsg(msg, &scheduled, &error)) << error;
  const RobotPlan& back = scheduled.plan;
  EXPECT_EQ(back.robot_id, 7);
  EXPECT_EQ(back.step, 12);
  EXPECT_DOUBLE_EQ(back.dt, 0.5);
  EXPECT_DOUBLE_EQ(back.start_s, 0.1);
  EXPECT_EQ(back.speeds, plan.speeds);
  EXPECT_EQ(back.arc_lengths, plan.arc_lengths);
  EXPECT_EQ(back.links, plan.links);
  EXPECT_DOUBLE_EQ(back.points[2].x(), 1.2);
  EXPECT_EQ(back.solve_path, SolvePath::kBranchAndBound);
  // No expiry given: the plan expires at its horizon's end, 3 x 0.5 s after 106 s.
  EXPECT_EQ(msg.expires, ros::Time(107.5));
  EXPECT_DOUBLE_EQ(scheduled.effective, 106.0);
  EXPECT_DOUBLE_EQ(scheduled.expires, 107.5);
}

TEST(PlanConversions, ExpiryIsTheGivenOneOrTheHorizonIfSooner) {
  const RobotPlan plan = threeStepPlan();
  auto msg = toMsg(plan, ros::Time(106.0), ros::Time(107.25));
  EXPECT_EQ(msg.expires, ros::Time(107.25));
  ScheduledPlan back;
  std::string error;
  ASSERT_TRUE(fromMsg(msg, &back, &error)) << error;
  EXPECT_DOUBLE_EQ(back.expires, 107.25);
  // Later than the 1.5 s horizon's end: the end.
  EXPECT_EQ(toMsg(plan, ros::Time(106.0), ros::Time(166.0)).expires, ros::Time(107.5));
}

TEST(PlanConversions, SolveStatsFillTheTelemetryFields) {
  mvpc::planner::SolveStats stats;
  stats.wall_ms = 4.5;
  stats.nlp_solves = 6;
  stats.bb_nodes = 3;
  stats.ipopt_iterations = 71;
  auto msg = toMsg(threeStepPlan(), ros::Time(106.0));
  EXPECT_EQ(msg.bb_nodes, 0);  // the plan carries none
  mvpc::ros_adapters::setSolveStats(stats, &msg);
  EXPECT_DOUBLE_EQ(msg.solve_ms, 4.5);
  EXPECT_EQ(msg.nlp_solves, 6);
  EXPECT_EQ(msg.bb_nodes, 3);
  EXPECT_EQ(msg.ipopt_iterations, 71);
}

TEST(PlanConversions, AnUnknownSolvePathIsTakenAsAFallback) {
  auto msg = toMsg(threeStepPlan(), ros::Time(106.0));
  msg.solve_path = "quantum-annealing";
  ScheduledPlan back;
  std::string error;
  ASSERT_TRUE(fromMsg(msg, &back, &error)) << error;
  EXPECT_EQ(back.plan.solve_path, SolvePath::kFallback);
}

TEST(PlanConversions, RefusesMalformedPlans) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* name;
    void (*spoil)(mvpc_testbed::RobotPlan*);
    const char* phrase;
  };
  const Case cases[] = {
      {"zero stamp", [](mvpc_testbed::RobotPlan* m) { m->header.stamp = ros::Time(); }, "stamp"},
      {"empty",
       [](mvpc_testbed::RobotPlan* m) {
         m->speeds.clear();
         m->arc_lengths.clear();
         m->points.clear();
         m->links.clear();
       },
       "empty"},
      {"short arc lengths", [](mvpc_testbed::RobotPlan* m) { m->arc_lengths.pop_back(); },
       "mis-sized"},
      {"short links", [](mvpc_testbed::RobotPlan* m) { m->links.pop_back(); }, "mis-sized"},
      {"zero dt", [](mvpc_testbed::RobotPlan* m) { m->dt = 0.0; }, "dt"},
      {"no expiry", [](mvpc_testbed::RobotPlan* m) { m->expires = ros::Time(); }, "expires"},
      {"expires at its stamp", [](mvpc_testbed::RobotPlan* m) { m->expires = m->header.stamp; },
       "expires"},
      {"negative speed", [](mvpc_testbed::RobotPlan* m) { m->speeds[1] = -0.1; }, "step 2"},
      {"infinite point",
       [](mvpc_testbed::RobotPlan* m) { m->points[0].y = std::numeric_limits<double>::infinity(); },
       "step 1"},
  };
  for (const Case& c : cases) {
    expectRefused(c.name, c.spoil, c.phrase);
  }
  auto msg = toMsg(threeStepPlan(), ros::Time(106.0));
  msg.start_u = nan;
  ScheduledPlan out;
  std::string error;
  EXPECT_FALSE(fromMsg(msg, &out, &error));
  EXPECT_NE(error.find("start state"), std::string::npos) << error;
}

// Found by fuzz/fuzz_plan_message: an expiry more than 2^31 s after the stamp made the
// lifetime's ros::Duration throw out of fromMsg (and so out of the follower's callback).
TEST(PlanConversions, FarExpiryDoesNotThrow) {
  auto msg = toMsg(threeStepPlan(), ros::Time(1.0));
  msg.expires = ros::Time(4000000000u, 0);
  ScheduledPlan out;
  std::string error;
  ASSERT_TRUE(fromMsg(msg, &out, &error)) << error;
  EXPECT_DOUBLE_EQ(out.expires - out.effective, 3999999999.0);
}

// Found by fuzz/fuzz_plan_message: finite but absurd magnitudes, which made the follower's
// reference NaN (or drove it at full speed), are refused like non-finite ones.
TEST(PlanConversions, RefusesAbsurdMagnitudes) {
  const struct {
    const char* name;
    void (*spoil)(mvpc_testbed::RobotPlan*);
    const char* phrase;
  } cases[] = {
      {"huge speed", [](mvpc_testbed::RobotPlan* m) { m->speeds[1] = 1e308; }, "step 2"},
      {"tiny dt", [](mvpc_testbed::RobotPlan* m) { m->dt = 1e-300; }, "dt"},
      {"huge dt", [](mvpc_testbed::RobotPlan* m) { m->dt = 1e300; }, "dt"},
      {"huge start", [](mvpc_testbed::RobotPlan* m) { m->start_u = -1e300; }, "start state"},
      {"huge arc length", [](mvpc_testbed::RobotPlan* m) { m->arc_lengths[2] = 1e300; }, "step 3"},
      {"huge point", [](mvpc_testbed::RobotPlan* m) { m->points[0].x = 1e300; }, "step 1"},
  };
  for (const auto& c : cases) {
    expectRefused(c.name, c.spoil, c.phrase);
  }
}

// ---------------------------------------------------------------------------
// Planar poses.
#include "pose_conversions.h"

using mvpc::ros_adapters::fromPoseMsg;
using mvpc::ros_adapters::PlanarPose;
using mvpc::ros_adapters::toPoseMsg;

TEST(PoseConversions, YawSurvivesTheQuaternion) {
  for (double yaw : {0.0, 0.3, 1.5707963, -2.9, 3.1}) {
    const auto msg = toPoseMsg({1.0, -2.0, yaw}, ros::Time(5.0));
    // Quaternion of a rotation about z by yaw: (0, 0, sin(yaw/2), cos(yaw/2)).
    EXPECT_NEAR(msg.pose.orientation.z, std::sin(yaw / 2), 1e-12);
    PlanarPose back;
    std::string error;
    ASSERT_TRUE(fromPoseMsg(msg, &back, &error)) << error;
    EXPECT_NEAR(back.yaw, yaw, 1e-9);
    EXPECT_DOUBLE_EQ(back.x, 1.0);
    EXPECT_DOUBLE_EQ(back.y, -2.0);
  }
}

TEST(PoseConversions, RefusesBadPoses) {
  PlanarPose out;
  std::string error;
  auto msg = toPoseMsg({1.0, 2.0, 0.5}, ros::Time(5.0));
  msg.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos);

  msg = toPoseMsg({1.0, 2.0, 0.5}, ros::Time(5.0), "map");
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  EXPECT_NE(error.find("'map'"), std::string::npos);

  msg = toPoseMsg({1.0, 2.0, 0.5}, ros::Time(5.0));
  msg.pose.orientation.w = 0.0;
  msg.pose.orientation.z = 0.0;  // the all-zero quaternion of a default message
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  EXPECT_NE(error.find("unit length"), std::string::npos);

  msg = toPoseMsg({1.0, 2.0, 0.5}, ros::Time());
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  EXPECT_NE(error.find("stamp"), std::string::npos);
}

// Found by fuzz/fuzz_plan_message: a finite position of 1e308 m gave the follower an
// infinite steering term and a NaN turn rate; positions beyond 1e6 m are refused.
TEST(PoseConversions, RefusesAbsurdPositions) {
  PlanarPose out;
  std::string error;
  auto msg = toPoseMsg({1e308, 2.0, 0.5}, ros::Time(5.0));
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  EXPECT_NE(error.find("beyond"), std::string::npos) << error;
  msg = toPoseMsg({1.0, 2.0, 0.5}, ros::Time(5.0));
  msg.pose.position.z = -2e6;
  EXPECT_FALSE(fromPoseMsg(msg, &out, &error));
  msg = toPoseMsg({1e6, -1e6, 0.5}, ros::Time(5.0));
  EXPECT_TRUE(fromPoseMsg(msg, &out, &error)) << error;
}
