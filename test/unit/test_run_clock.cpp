// A sim_node's time settings: the whole fleet may run on sim time at any rate; part of
// the fleet (a mixed run) only on wall time, and wall time only at rate 1.
#include <gtest/gtest.h>

#include "mvpc_testbed/run/run_clock.h"

using namespace mvpc::run;

TEST(RunClock, TheWholeFleetRunsOnSimTimeAtAnyRate) {
  for (double rate : {0.5, 1.0, 4.0}) {
    const TimeSetting setting{true, rate, true};
    EXPECT_FALSE(checkTimeSetting(setting)) << rate;
    EXPECT_EQ(runClock(setting), RunClock::kSimTime);
  }
}

TEST(RunClock, WallTimeAtRateOneIsAccepted) {
  for (bool whole_fleet : {true, false}) {
    const TimeSetting setting{false, 1.0, whole_fleet};
    EXPECT_FALSE(checkTimeSetting(setting)) << whole_fleet;
    EXPECT_EQ(runClock(setting), RunClock::kWallTime);
  }
}

TEST(RunClock, PartOfTheFleetOnSimTimeIsRefused) {
  for (double rate : {0.5, 1.0}) {
    const auto problem = checkTimeSetting({true, rate, false});
    ASSERT_TRUE(problem) << rate;
    EXPECT_EQ(problem->parameter, "use_sim_time");
    EXPECT_NE(problem->what.find("wall time at rate 1"), std::string::npos) << problem->what;
  }
}

TEST(RunClock, WallTimeAtAnotherRateIsRefused) {
  for (bool whole_fleet : {true, false}) {
    const auto problem = checkTimeSetting({false, 0.5, whole_fleet});
    ASSERT_TRUE(problem) << whole_fleet;
    EXPECT_EQ(problem->parameter, "rate");
    EXPECT_NE(problem->what.find("= 0.5"), std::string::npos) << problem->what;
    EXPECT_NE(problem->what.find("cannot be sped up"), std::string::npos) << problem->what;
  }
  EXPECT_TRUE(checkTimeSetting({false, 2.0, false}));
}
