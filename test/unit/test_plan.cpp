// The plan module: the one in-force lookup (PlanTimeline) and the plan type's invariants.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "mvpc_testbed/plan/plan_timeline.h"
#include "mvpc_testbed/plan/robot_plan.h"

namespace {

using mvpc::plan::PlanTimeline;
using mvpc::plan::RobotPlan;
using mvpc::plan::ScheduledPlan;

const mvpc::path::SplinePath kStraight({{0.0, 0.0}, {5.0, 0.0}}, false);

RobotPlan planOfStep(long step) {
  RobotPlan plan;
  plan.robot_id = 1;
  plan.step = step;
  plan.dt = 1.0;
  plan.speeds = {0.1, 0.1, 0.0};
  mvpc::plan::integrate(kStraight, &plan);
  return plan;
}

TEST(PlanTimeline, TheLatestPlanWhoseInstantHasPassedIsInForce) {
  PlanTimeline timeline;
  EXPECT_EQ(timeline.inForce(100.0), nullptr);
  timeline.add({planOfStep(2), 12.0});
  timeline.add({planOfStep(1), 11.0});  // out of order: kept by instant
  timeline.add({planOfStep(3), 13.0});
  EXPECT_EQ(timeline.inForce(10.999), nullptr);     // before the first
  EXPECT_EQ(timeline.inForce(11.0)->plan.step, 1);  // from its instant on
  EXPECT_EQ(timeline.inForce(11.999)->plan.step, 1);
  EXPECT_EQ(timeline.inForce(12.0)->plan.step, 2);
  EXPECT_EQ(timeline.inForce(50.0)->plan.step, 3);  // the last stays in force
  EXPECT_EQ(timeline.size(), 3u);                   // a lookup forgets nothing
}

TEST(PlanTimeline, APlanForTheSameInstantReplacesTheOlder) {
  PlanTimeline timeline;
  RobotPlan first = planOfStep(4), second = planOfStep(4);
  second.fallback = true;
  timeline.add({first, 14.0, 20.0});
  timeline.add({second, 14.0, 16.5});
  ASSERT_EQ(timeline.size(), 1u);
  EXPECT_TRUE(timeline.inForce(14.0)->plan.fallback);
  EXPECT_EQ(timeline.inForce(14.0)->expires, 16.5);
}

TEST(PlanTimeline, AdvancingForgetsSupersededPlansOnly) {
  PlanTimeline timeline;
  for (long step = 0; step < 4; ++step) timeline.add({planOfStep(step), 10.0 + step});
  const ScheduledPlan* now = timeline.advanceTo(12.5);
  ASSERT_NE(now, nullptr);
  EXPECT_EQ(now->plan.step, 2);
  EXPECT_EQ(now->effective, 12.0);
  EXPECT_EQ(timeline.size(), 2u);              // steps 2 and 3 remain
  EXPECT_EQ(timeline.inForce(11.0), nullptr);  // step 1 is gone for good
  EXPECT_EQ(timeline.advanceTo(13.0)->plan.step, 3);
  EXPECT_EQ(timeline.size(), 1u);
}

TEST(ScheduledPlan, NeverExpiresUnlessTold) {
  const ScheduledPlan scheduled{planOfStep(0), 3.0};
  EXPECT_EQ(scheduled.expires, std::numeric_limits<double>::infinity());
}

// A broken invariant stops with the check's message in every build (Release included):
// a plan with one arc length fewer than speeds, shifted as the planner's fallback does.
TEST(PlanChecksDeathTest, MismatchedSizesStopShifted) {
  RobotPlan broken = planOfStep(0);
  broken.arc_lengths.pop_back();
  EXPECT_DEATH(mvpc::plan::shifted(kStraight, broken),
               "robot_plan.cpp:[0-9]+: check failed: .*arc_lengths.size\\(\\) == "
               "plan.speeds.size\\(\\).*: robot 1: 3 speeds, 2 arc lengths, 0 link sets");
}

}  // namespace
