#include "mvpc_testbed/health/level.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using mvpc::health::Level;
using mvpc::health::levelAbove;
using mvpc::health::levelBelow;
using mvpc::health::WindowPeak;
using mvpc::health::worst;

TEST(HealthLevels, ThresholdsAreExclusive) {
  EXPECT_EQ(levelAbove(0.0, 0.05, 0.15), Level::kOk);
  EXPECT_EQ(levelAbove(0.05, 0.05, 0.15), Level::kOk);
  EXPECT_EQ(levelAbove(0.0625, 0.05, 0.15), Level::kWarn);
  EXPECT_EQ(levelAbove(0.15, 0.05, 0.15), Level::kWarn);
  EXPECT_EQ(levelAbove(0.25, 0.05, 0.15), Level::kError);
  EXPECT_EQ(levelAbove(std::numeric_limits<double>::quiet_NaN(), 0.05, 0.15), Level::kError);
  // An infinite error threshold: never ERROR.
  EXPECT_EQ(levelAbove(1e9, 3.0, std::numeric_limits<double>::infinity()), Level::kWarn);
}

// A separation against d_safe 0.4 m and a trip distance of 0.32 m.
TEST(HealthLevels, MarginThresholdsAreExclusive) {
  EXPECT_EQ(levelBelow(1.0, 0.4, 0.32), Level::kOk);
  EXPECT_EQ(levelBelow(0.4, 0.4, 0.32), Level::kOk);
  EXPECT_EQ(levelBelow(0.35, 0.4, 0.32), Level::kWarn);
  EXPECT_EQ(levelBelow(0.32, 0.4, 0.32), Level::kWarn);
  EXPECT_EQ(levelBelow(0.25, 0.4, 0.32), Level::kError);
  EXPECT_EQ(levelBelow(std::numeric_limits<double>::quiet_NaN(), 0.4, 0.32), Level::kError);
}

TEST(HealthLevels, WorstOfTwo) {
  EXPECT_EQ(worst(Level::kOk, Level::kWarn), Level::kWarn);
  EXPECT_EQ(worst(Level::kError, Level::kWarn), Level::kError);
  EXPECT_EQ(worst(Level::kOk, Level::kOk), Level::kOk);
  EXPECT_EQ(static_cast<int>(Level::kWarn), 1);  // diagnostic_msgs/DiagnosticStatus::WARN
  EXPECT_EQ(static_cast<int>(Level::kError), 2);
}

TEST(HealthLevels, WindowPeakIsTheLargestMagnitudeSinceTheLastTake) {
  WindowPeak peak;
  EXPECT_FALSE(peak.take().has_value());
  peak.add(0.01);
  peak.add(-0.04);
  peak.add(0.02);
  EXPECT_EQ(peak.take(), 0.04);
  EXPECT_FALSE(peak.take().has_value());  // a new window
  peak.add(-0.5);
  EXPECT_EQ(peak.take(), 0.5);
}

TEST(HealthLevels, WindowPeakKeepsANan) {
  WindowPeak peak;
  peak.add(0.1);
  peak.add(std::numeric_limits<double>::quiet_NaN());
  peak.add(0.2);
  const auto taken = peak.take();
  ASSERT_TRUE(taken.has_value());
  EXPECT_TRUE(std::isnan(*taken));
}
