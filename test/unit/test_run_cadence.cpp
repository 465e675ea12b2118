// sim_node's output schedule, in simulated milliseconds: a 200 ms period.
#include "mvpc_testbed/run/cadence.h"

#include <gtest/gtest.h>

using mvpc::run::Cadence;

namespace {

double ms(long milliseconds) { return static_cast<double>(milliseconds) / 1000.0; }

}  // namespace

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
