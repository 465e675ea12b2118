// planner_node's record of its rounds: fallbacks in a row and in all, and the round times
// until every robot is at its goal.
#include "mvpc_testbed/run/round_log.h"

#include <gtest/gtest.h>

#include <vector>

using mvpc::run::RoundLog;

TEST(RunRoundLog, NothingYet) {
  const RoundLog log;
  EXPECT_EQ(log.last().step, -1);
  EXPECT_EQ(log.fallbacks(), 0);
  EXPECT_EQ(log.longestFallbackStreak().rounds, 0);
  EXPECT_FALSE(log.done());
}

TEST(RunRoundLog, FallbacksInARowEndWithAFreshPlan) {
  RoundLog log;
  for (int round = 0; round < 3; ++round) {
    log.planPublished(1, round == 2);  // robot 1: fresh, fresh, fallback
    log.planPublished(2, true);        // robot 2: three fallbacks
  }
  EXPECT_EQ(log.fallbacks(), 4);
  EXPECT_EQ(log.longestFallbackStreak().robot_id, 2);
  EXPECT_EQ(log.longestFallbackStreak().rounds, 3);
  log.planPublished(2, false);  // robot 2 solved again: its streak ends
  EXPECT_EQ(log.longestFallbackStreak().robot_id, 1);
  EXPECT_EQ(log.longestFallbackStreak().rounds, 1);
  EXPECT_EQ(log.fallbacks(), 4);  // the total stays
  log.planPublished(3, true);     // a tie of one round each: the lower id
  EXPECT_EQ(log.longestFallbackStreak().robot_id, 1);
}

TEST(RunRoundLog, TheRunIsDoneAtTheFirstRoundWithEveryRobotAtItsGoal) {
  RoundLog log;
  EXPECT_FALSE(log.roundDone({0, 10.0, 0}, false));
  EXPECT_FALSE(log.roundDone({1, 20.0, 1}, false));
  EXPECT_TRUE(log.roundDone({2, 30.0, 0}, true));
  EXPECT_TRUE(log.done());
  EXPECT_EQ(log.roundTimes(), (std::vector<double>{10.0, 20.0, 30.0}));
  // Rounds after it are the latest round, but neither done again nor in the times.
  EXPECT_FALSE(log.roundDone({3, 5.0, 0}, true));
  EXPECT_EQ(log.last().step, 3);
  EXPECT_DOUBLE_EQ(log.last().wall_ms, 5.0);
  EXPECT_EQ(log.roundTimes().size(), 3u);
}
