// sim_node's clocks in simulated milliseconds: the command watchdog (a 500 ms timeout) and
// the outputs' cadence (a 200 ms period).
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "mvpc_testbed/run/cadence.h"
#include "mvpc_testbed/run/command_timeouts.h"

using mvpc::run::Cadence;
using mvpc::run::CommandTimeouts;

namespace {

double ms(long milliseconds) { return static_cast<double>(milliseconds) / 1000.0; }

}  // namespace

TEST(RunCommandTimeouts, NothingIsWatchedBeforeAMovingCommand) {
  CommandTimeouts timeouts(0.5);
  EXPECT_TRUE(std::isinf(timeouts.nextTimeout()));
  EXPECT_TRUE(timeouts.expire(ms(100000)).empty());
  EXPECT_FALSE(timeouts.moving(1));
  EXPECT_EQ(timeouts.timeouts(1), 0);
  EXPECT_DOUBLE_EQ(timeouts.lastCommand(1), 0.0);
}

TEST(RunCommandTimeouts, AMovingCommandTimesOutAfterTheTimeoutExactly) {
  CommandTimeouts timeouts(0.5);
  timeouts.command(1, true, ms(1000));
  EXPECT_TRUE(timeouts.moving(1));
  EXPECT_DOUBLE_EQ(timeouts.nextTimeout(), ms(1500));
  EXPECT_TRUE(timeouts.expire(ms(1499)).empty());
  EXPECT_EQ(timeouts.expire(ms(1500)), std::vector<int>{1});
  EXPECT_FALSE(timeouts.moving(1));
  EXPECT_EQ(timeouts.timeouts(1), 1);
  EXPECT_TRUE(std::isinf(timeouts.nextTimeout()));
  EXPECT_TRUE(timeouts.expire(ms(3000)).empty());  // counted once
  EXPECT_EQ(timeouts.timeouts(1), 1);
  EXPECT_DOUBLE_EQ(timeouts.lastCommand(1), ms(1000));
}

TEST(RunCommandTimeouts, AFreshCommandRenewsTheClockAndAStopEndsIt) {
  CommandTimeouts timeouts(0.5);
  timeouts.command(1, true, ms(1000));
  timeouts.command(1, true, ms(1300));
  EXPECT_DOUBLE_EQ(timeouts.nextTimeout(), ms(1800));
  EXPECT_TRUE(timeouts.expire(ms(1600)).empty());
  timeouts.command(1, false, ms(1700));  // a stop: nothing to time out
  EXPECT_TRUE(std::isinf(timeouts.nextTimeout()));
  EXPECT_TRUE(timeouts.expire(ms(5000)).empty());
  EXPECT_EQ(timeouts.timeouts(1), 0);
  EXPECT_DOUBLE_EQ(timeouts.lastCommand(1), ms(1700));
}

TEST(RunCommandTimeouts, ARejectedCommandStopsTheWatchButIsNoCommand) {
  CommandTimeouts timeouts(0.5);
  timeouts.command(2, true, ms(1000));
  timeouts.cancel(2);
  EXPECT_FALSE(timeouts.moving(2));
  EXPECT_TRUE(std::isinf(timeouts.nextTimeout()));
  EXPECT_TRUE(timeouts.expire(ms(2000)).empty());
  EXPECT_EQ(timeouts.timeouts(2), 0);
  EXPECT_DOUBLE_EQ(timeouts.lastCommand(2), ms(1000));
}

TEST(RunCommandTimeouts, EachRobotHasItsOwnClock) {
  CommandTimeouts timeouts(0.5);
  timeouts.command(3, true, ms(1000));
  timeouts.command(1, true, ms(1100));
  timeouts.command(2, true, ms(1400));
  EXPECT_DOUBLE_EQ(timeouts.nextTimeout(), ms(1500));              // robot 3's
  EXPECT_EQ(timeouts.expire(ms(1700)), (std::vector<int>{1, 3}));  // in id order
  EXPECT_DOUBLE_EQ(timeouts.nextTimeout(), ms(1900));              // robot 2's
  EXPECT_TRUE(timeouts.moving(2));
  EXPECT_EQ(timeouts.timeouts(2), 0);
}

// The simulator's loop: integrate towards a target in pieces that end at every timeout
// on the way, so each robot stops at the instant its command expires.
TEST(RunCommandTimeouts, BoundingTheIntegrationStepStopsEachRobotOnTime) {
  CommandTimeouts timeouts(0.5);
  timeouts.command(1, true, ms(200));
  timeouts.command(2, true, ms(900));
  double elapsed = 0.0;
  std::vector<double> pieces;
  std::vector<std::pair<int, double>> stops;
  const double target = ms(3000);
  while (elapsed < target) {
    const double until = std::min(std::max(timeouts.nextTimeout(), elapsed), target);
    pieces.push_back(until - elapsed);
    elapsed = until;
    for (int id : timeouts.expire(elapsed)) stops.emplace_back(id, elapsed);
  }
  // Robot 1 stops at 0.7 s, robot 2 at 1.4 s; then one piece to 3 s.
  ASSERT_EQ(stops.size(), 2u);
  EXPECT_EQ(stops[0].first, 1);
  EXPECT_DOUBLE_EQ(stops[0].second, ms(700));
  EXPECT_EQ(stops[1].first, 2);
  EXPECT_DOUBLE_EQ(stops[1].second, ms(1400));
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_DOUBLE_EQ(pieces[0], ms(700));
  EXPECT_DOUBLE_EQ(pieces[1], ms(700));
  EXPECT_DOUBLE_EQ(pieces[2], ms(1600));
}

TEST(RunCadence, DueAtTheStartThenEveryPeriodInPhase) {
  Cadence cadence(0.2);
  EXPECT_TRUE(cadence.due(0.0));
  cadence.served(ms(3));  // served 3 ms late: the next stays in phase
  EXPECT_DOUBLE_EQ(cadence.next(), ms(200));
  EXPECT_FALSE(cadence.due(ms(199)));
  EXPECT_TRUE(cadence.due(ms(200)));
  cadence.served(ms(250));  // 50 ms late: still in phase
  EXPECT_DOUBLE_EQ(cadence.next(), ms(400));
}

TEST(RunCadence, AServiceLaterThanAPeriodIsNotCaughtUpInABurst) {
  Cadence cadence(0.2);
  cadence.served(0.0);
  // Due at 200 ms, served at 650 ms: 400 and 600 ms have passed too; the next is one
  // period after the service, not at 400 ms.
  cadence.served(ms(650));
  EXPECT_DOUBLE_EQ(cadence.next(), ms(850));
  EXPECT_FALSE(cadence.due(ms(700)));
}
