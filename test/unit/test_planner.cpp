// Planner unit tests (the full suite is being written; this is its first case).
#include <gtest/gtest.h>

#include "mvpc_testbed/planner/robot_plan.h"

using namespace mvpc;

// dt = 1, start at rest, speeds 0.1, 0.2, 0.2, 0: trapezoids 0.05, 0.15, 0.2, 0.1.
TEST(RobotPlan, IntegratesTrapezoidally) {
  const path::SplinePath line({{0.0, 0.0}, {5.0, 0.0}}, false);
  planner::RobotPlan plan;
  plan.dt = 1.0;
  plan.speeds = {0.1, 0.2, 0.2, 0.0};
  planner::integrate(line, &plan);
  ASSERT_EQ(plan.arc_lengths.size(), 4u);
  EXPECT_NEAR(plan.arc_lengths[0], 0.05, 1e-12);
  EXPECT_NEAR(plan.arc_lengths[1], 0.20, 1e-12);
  EXPECT_NEAR(plan.arc_lengths[2], 0.40, 1e-12);
  EXPECT_NEAR(plan.arc_lengths[3], 0.50, 1e-12);
  EXPECT_NEAR(plan.points[3].x(), 0.50, 1e-9);
}
