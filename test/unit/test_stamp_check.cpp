#include "mvpc_testbed/health/stamp_check.h"

#include <gtest/gtest.h>

#include <cmath>

using mvpc::health::Level;
using mvpc::health::StampCheck;
using mvpc::health::StampCheckSettings;
using mvpc::health::StampVerdict;

namespace {

StampCheckSettings settings() {
  StampCheckSettings s;
  s.future_tolerance = 0.1;
  s.latency_budget = 0.2;
  s.warn_hold = 5.0;
  return s;
}

}  // namespace

// Receive time minus stamp decides: beyond -0.1 s future, beyond 0.2 s late, the limits
// themselves ok (values exact in binary: 10.25 - 10.5 = -0.25, 10.5 - 10.25 = 0.25).
TEST(StampCheck, ClassifiesByAgeOnArrival) {
  StampCheck check(settings());
  EXPECT_EQ(check.check(10.0, 10.0), StampVerdict::kOk);
  EXPECT_EQ(check.check(10.05, 10.0), StampVerdict::kOk);      // 50 ms ahead: tolerated
  EXPECT_EQ(check.check(10.5, 10.25), StampVerdict::kFuture);  // 0.25 s ahead
  EXPECT_EQ(check.check(10.25, 10.5), StampVerdict::kLate);    // 0.25 s old
  EXPECT_EQ(check.check(10.0, 10.125), StampVerdict::kOk);     // 0.125 s old: in budget
  EXPECT_EQ(check.check(8.0, 10.0), StampVerdict::kLate);
}

TEST(StampCheck, LimitsThemselvesAreOk) {
  StampCheckSettings s = settings();
  s.future_tolerance = 0.25;
  s.latency_budget = 0.5;
  StampCheck check(s);
  EXPECT_EQ(check.check(10.25, 10.0), StampVerdict::kOk);  // exactly the tolerance ahead
  EXPECT_EQ(check.check(9.5, 10.0), StampVerdict::kOk);    // exactly the budget old
  EXPECT_EQ(check.check(10.5, 10.0), StampVerdict::kFuture);
  EXPECT_EQ(check.check(9.25, 10.0), StampVerdict::kLate);
}

TEST(StampCheck, CountsEveryKindSinceTheStart) {
  StampCheck check(settings());
  check.check(1.0, 1.0);
  check.check(2.0, 1.0);  // future
  check.check(3.0, 1.5);  // future
  check.check(0.5, 1.5);  // late
  check.check(1.5, 1.5);
  const auto r = check.report(1.5);
  EXPECT_EQ(r.checked, 5);
  EXPECT_EQ(r.future, 2);
  EXPECT_EQ(r.late, 1);
  EXPECT_DOUBLE_EQ(r.latest_age, 0.0);
}

TEST(StampCheck, ReportIsOkWithoutBadStamps) {
  StampCheck check(settings());
  EXPECT_EQ(check.report(0.0).level, Level::kOk);
  EXPECT_EQ(check.report(0.0).message, "no messages yet");
  EXPECT_TRUE(std::isnan(check.report(0.0).latest_age));
  check.check(99.875, 100.0);
  const auto r = check.report(100.0);
  EXPECT_EQ(r.level, Level::kOk);
  EXPECT_EQ(r.message, "stamps ok (latest 0.125 s old)");
}

// A future stamp holds the report at WARN for warn_hold (5 s) after it arrived, then OK.
TEST(StampCheck, FutureStampWarnsForTheHold) {
  StampCheck check(settings());
  EXPECT_EQ(check.check(12.0, 10.0), StampVerdict::kFuture);
  EXPECT_EQ(check.check(10.5, 10.5), StampVerdict::kOk);  // good ones do not clear it
  auto r = check.report(15.0);
  EXPECT_EQ(r.level, Level::kWarn);
  EXPECT_EQ(r.message, "stamp 2.000 s in the future (tolerance 0.100 s): clocks not synchronised?");
  r = check.report(15.5);
  EXPECT_EQ(r.level, Level::kOk);
  EXPECT_EQ(r.message, "stamps ok (latest 0.000 s old)");
}

TEST(StampCheck, LateStampWarnsWithItsAgeAndTheBudget) {
  StampCheck check(settings());
  EXPECT_EQ(check.check(9.0, 10.5), StampVerdict::kLate);
  const auto r = check.report(11.0);
  EXPECT_EQ(r.level, Level::kWarn);
  EXPECT_EQ(r.message, "stamp 1.500 s old on arrival (budget 0.200 s)");
  EXPECT_EQ(check.report(15.75).level, Level::kOk);
}

// Both kinds within the hold: one WARN naming both, the latest of each kind.
TEST(StampCheck, BothKindsAreNamed) {
  StampCheck check(settings());
  check.check(13.0, 10.0);   // 3 s ahead
  check.check(11.0, 10.0);   // 1 s ahead, the latest future one
  check.check(10.0, 10.75);  // 0.75 s old
  const auto r = check.report(11.0);
  EXPECT_EQ(r.level, Level::kWarn);
  EXPECT_EQ(r.message,
            "stamp 1.000 s in the future (tolerance 0.100 s): clocks not synchronised?; "
            "stamp 0.750 s old on arrival (budget 0.200 s)");
}
