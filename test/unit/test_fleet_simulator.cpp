// Simulated differential-drive robots: responses checked against values worked out by
// hand from the drive model (wheel speeds (v -/+ w b/2)/r, first-order lag, acceleration
// bound, exact arcs), step-count independence of how advance() is chopped, and noise
// statistics over many seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvpc_testbed/sim/fleet_simulator.h"

using mvpc::path::PlanarPose;
using mvpc::sim::DriveSettings;
using mvpc::sim::FleetSimulator;
using mvpc::sim::NoiseSettings;

namespace {

constexpr double kRate = 500.0;  // Hz, step 2 ms

// An acceleration bound that never binds (a step changes a wheel by at most 2000 rad/s).
DriveSettings lagOnly() {
  DriveSettings drive;
  drive.max_wheel_acceleration = 1e6;
  return drive;
}

double distance(const PlanarPose& a, const PlanarPose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double sampleStd(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= values.size();
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / (values.size() - 1));
}

}  // namespace

TEST(FleetSimulator, StraightLineFollowsTheFirstOrderLag) {
  // v = 0.2 m/s from rest, tau = 0.05 s: speed v (1 - e^{-t/tau}), distance
  // v (t - tau (1 - e^{-t/tau})).
  //   t = tau:  speed 0.2 (1 - e^-1) = 0.126424 m/s, distance 0.2 * 0.05 * e^-1 = 0.0036788 m
  //   t = 2 s:  speed 0.2, distance 0.2 (2 - 0.05) = 0.39 m (the lag loses v tau = 1 cm)
  // The trapezoidal mean over a 2 ms step errs by ~ v h^2 / (12 tau) ~ 1.3e-6 m.
  FleetSimulator sim(kRate, lagOnly(), NoiseSettings{}, 1);
  const PlanarPose start{1.0, 2.0, 0.3};
  sim.addRobot(4, start);
  sim.setCommand(4, 0.2, 0.0);

  sim.advance(0.05);
  EXPECT_NEAR(sim.speed(4), 0.2 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(distance(sim.pose(4), start), 0.0036788, 1e-5);
  EXPECT_DOUBLE_EQ(sim.turnRate(4), 0.0);

  sim.advance(1.95);
  EXPECT_DOUBLE_EQ(sim.time(), 2.0);
  EXPECT_NEAR(sim.speed(4), 0.2, 1e-12);
  const PlanarPose end = sim.pose(4);
  EXPECT_NEAR(end.x, 1.0 + 0.39 * std::cos(0.3), 1e-5);
  EXPECT_NEAR(end.y, 2.0 + 0.39 * std::sin(0.3), 1e-5);
  EXPECT_NEAR(end.yaw, 0.3, 1e-12);
}

TEST(FleetSimulator, SettledCircleClosesAfterOnePeriod) {
  // v = 0.15 m/s, w = pi/2 rad/s: radius v / w = 0.0954930 m, period 2 pi / w = 4 s
  // (2000 steps). Wheels (0.15 -/+ 0.1257) / 0.033 = 0.74 and 8.35 rad/s, below the
  // 10 rad/s limit. After 2 s the ramp (0.56 s) and the lag (e^-29) are done.
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(1, PlanarPose{2.0, 2.0, -1.0});
  sim.setCommand(1, 0.15, M_PI / 2.0);
  sim.advance(2.0);
  EXPECT_NEAR(sim.speed(1), 0.15, 1e-12);
  EXPECT_NEAR(sim.turnRate(1), M_PI / 2.0, 1e-12);
  const PlanarPose settled = sim.pose(1);

  // Half a period: diametrically opposite, left of the heading (w > 0), heading reversed.
  const double radius = 0.15 / (M_PI / 2.0);
  sim.advance(2.0);
  const PlanarPose half = sim.pose(1);
  EXPECT_NEAR(half.x, settled.x - 2.0 * radius * std::sin(settled.yaw), 1e-9);
  EXPECT_NEAR(half.y, settled.y + 2.0 * radius * std::cos(settled.yaw), 1e-9);
  EXPECT_NEAR(std::abs(std::remainder(half.yaw - settled.yaw, 2.0 * M_PI)), M_PI, 1e-9);

  sim.advance(2.0);
  const PlanarPose full = sim.pose(1);
  EXPECT_NEAR(full.x, settled.x, 1e-9);
  EXPECT_NEAR(full.y, settled.y, 1e-9);
  EXPECT_NEAR(std::remainder(full.yaw - settled.yaw, 2.0 * M_PI), 0.0, 1e-9);
}

TEST(FleetSimulator, WheelSaturationKeepsTheCurvature) {
  // v = 0.5, w = 2: wheels (0.5 -/+ 0.16) / 0.033 = 10.30 and 20.0 rad/s; the faster one
  // is capped at 10, so both scale by 1/2: v = 0.25 m/s, w = 1 rad/s, curvature 4 /m kept.
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(2, PlanarPose{});
  sim.setCommand(2, 0.5, 2.0);
  sim.advance(3.0);
  EXPECT_NEAR(sim.speed(2), 0.25, 1e-12);
  EXPECT_NEAR(sim.turnRate(2), 1.0, 1e-12);
}

TEST(FleetSimulator, AccelerationLimitBoundsTheRamp) {
  // v = 0.2: target 6.06 rad/s per wheel. The lag alone would start at 121 rad/s^2, so
  // the 15 rad/s^2 bound binds: a linear ramp until the lag's pull drops below it, at
  // 6.06 - 0.03 / (1 - e^-0.04) = 5.30 rad/s (0.35 s). At t = 0.2 s: 3 rad/s per wheel,
  // speed 0.033 * 3 = 0.099 m/s, distance 0.5 * (0.033 * 15) * 0.2^2 = 0.0099 m.
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(3, PlanarPose{});
  sim.setCommand(3, 0.2, 0.0);
  sim.advance(0.2);
  EXPECT_NEAR(sim.speed(3), 0.099, 1e-12);
  EXPECT_NEAR(sim.pose(3).x, 0.0099, 1e-12);

  // Never faster than r * 15 rad/s^2 = 0.495 m/s^2, never past the target.
  double previous = sim.speed(3);
  for (int i = 0; i < 100; ++i) {
    sim.advance(0.01);
    EXPECT_LE(sim.speed(3) - previous, 0.033 * 15.0 * 0.01 + 1e-12);
    EXPECT_LE(sim.speed(3), 0.2 + 1e-12);
    previous = sim.speed(3);
  }
  // The lag's tail from 5.30 rad/s: 0.765 e^{-(1.2 - 0.353) / 0.05} = 3e-8 rad/s to go.
  EXPECT_NEAR(sim.speed(3), 0.2, 1e-8);

  // Braking is bounded the same way: from 6.06 rad/s, 0.1 s later 1.5 rad/s less.
  sim.setCommand(3, 0.0, 0.0);
  sim.advance(0.1);
  EXPECT_NEAR(sim.speed(3), 0.2 - 0.033 * 1.5, 1e-8);
}

TEST(FleetSimulator, SpeedBiasScalesTheDistance) {
  // Everything after the lag is linear in the bias: 5% faster, 5% farther, same heading.
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(1, PlanarPose{0.0, 0.0, 0.0});
  sim.addRobot(2, PlanarPose{0.0, 1.0, 0.0}, 1.05);
  sim.setCommand(1, 0.2, 0.0);
  sim.setCommand(2, 0.2, 0.0);
  sim.advance(3.0);
  EXPECT_NEAR(sim.speed(2), 0.21, 1e-12);
  EXPECT_NEAR(sim.pose(2).x / sim.pose(1).x, 1.05, 1e-12);
  EXPECT_NEAR(sim.pose(2).y, 1.0, 1e-12);
}

TEST(FleetSimulator, BlockedRobotDoesNotMoveEvenWithNoise) {
  NoiseSettings noise;
  noise.position_noise = 0.01;
  noise.heading_noise = 0.01;
  FleetSimulator sim(kRate, DriveSettings{}, noise, 1);
  const PlanarPose start{1.0, 1.0, 0.5};
  sim.addRobot(1, start);
  sim.addRobot(2, PlanarPose{3.0, 3.0, 0.0});  // never commanded: at rest, no drift
  sim.setBlocked(1, true);
  sim.setCommand(1, 0.2, 0.5);
  sim.advance(2.0);
  EXPECT_EQ(sim.pose(1).x, start.x);
  EXPECT_EQ(sim.pose(1).y, start.y);
  EXPECT_EQ(sim.pose(1).yaw, start.yaw);
  EXPECT_EQ(sim.speed(1), 0.0);
  EXPECT_EQ(sim.turnRate(1), 0.0);
  EXPECT_EQ(sim.pose(2).x, 3.0);
  EXPECT_EQ(sim.pose(2).y, 3.0);
  EXPECT_EQ(sim.pose(2).yaw, 0.0);

  // Released, it drives on (its wheels kept spinning while slipping).
  sim.setBlocked(1, false);
  sim.advance(1.0);
  EXPECT_GT(distance(sim.pose(1), start), 0.15);
}

TEST(FleetSimulator, StepsDoNotDependOnHowAdvanceIsChopped) {
  // The same internal steps run whatever the call pattern, so the poses agree exactly
  // (noise too: the draws come in the same order).
  NoiseSettings noise;
  noise.position_noise = 0.002;
  noise.heading_noise = 0.005;
  const auto run = [&](int calls) {
    FleetSimulator sim(kRate, DriveSettings{}, noise, 7);
    sim.addRobot(1, PlanarPose{0.5, 0.5, 0.2});
    sim.addRobot(5, PlanarPose{2.5, 0.5, 1.2});
    sim.setCommand(1, 0.15, 0.4);
    sim.setCommand(5, 0.1, -0.3);
    for (int i = 0; i < calls; ++i) sim.advance(1.0 / calls);
    EXPECT_DOUBLE_EQ(sim.time(), 1.0) << calls << " calls";
    return std::vector<PlanarPose>{sim.pose(1), sim.pose(5)};
  };
  const std::vector<PlanarPose> once = run(1);
  for (int calls : {7, 100, 1000, 1333}) {
    const std::vector<PlanarPose> chopped = run(calls);
    for (std::size_t i = 0; i < once.size(); ++i) {
      EXPECT_EQ(chopped[i].x, once[i].x) << calls << " calls";
      EXPECT_EQ(chopped[i].y, once[i].y) << calls << " calls";
      EXPECT_EQ(chopped[i].yaw, once[i].yaw) << calls << " calls";
    }
  }
}

TEST(FleetSimulator, RemainderCarriesToTheNextCall) {
  // 2 ms steps: 3 ms runs one step (1 ms carried), 1 more ms completes the second.
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  EXPECT_DOUBLE_EQ(sim.integrationStep(), 0.002);
  sim.advance(0.003);
  EXPECT_DOUBLE_EQ(sim.time(), 0.002);
  sim.advance(0.0005);
  EXPECT_DOUBLE_EQ(sim.time(), 0.002);
  sim.advance(0.0005);
  EXPECT_DOUBLE_EQ(sim.time(), 0.004);
}

TEST(FleetSimulator, NoiseHasItsDensityOverManySeeds) {
  // Straight along x at 0.2 m/s for T = 1 s; the wheels turn from the first step, so all
  // 500 steps add noise: x and y each off the noise-free pose with std
  // 0.01 m/sqrt(s) * sqrt(1 s) = 0.01 m; the heading, 0.02 rad/sqrt(s) * 1 = 0.02 rad.
  // 600 seeds: the sample std's own std is ~ std / sqrt(1200) = 2.9%; allow 15%.
  FleetSimulator exact(kRate, DriveSettings{}, NoiseSettings{}, 0);
  exact.addRobot(1, PlanarPose{});
  exact.setCommand(1, 0.2, 0.0);
  exact.advance(1.0);
  const PlanarPose truth = exact.pose(1);

  NoiseSettings position_only, heading_only;
  position_only.position_noise = 0.01;
  heading_only.heading_noise = 0.02;
  std::vector<double> dx, dy, dyaw;
  for (unsigned seed = 1; seed <= 600; ++seed) {
    FleetSimulator a(kRate, DriveSettings{}, position_only, seed);
    FleetSimulator b(kRate, DriveSettings{}, heading_only, seed);
    for (FleetSimulator* sim : {&a, &b}) {
      sim->addRobot(1, PlanarPose{});
      sim->setCommand(1, 0.2, 0.0);
      sim->advance(1.0);
    }
    dx.push_back(a.pose(1).x - truth.x);
    dy.push_back(a.pose(1).y - truth.y);
    dyaw.push_back(b.pose(1).yaw - truth.yaw);
  }
  EXPECT_NEAR(sampleStd(dx), 0.01, 0.0015);
  EXPECT_NEAR(sampleStd(dy), 0.01, 0.0015);
  EXPECT_NEAR(sampleStd(dyaw), 0.02, 0.003);

  // Seeded: the same seed repeats its run, another seed does not.
  const auto y_after = [&](unsigned seed) {
    FleetSimulator sim(kRate, DriveSettings{}, position_only, seed);
    sim.addRobot(1, PlanarPose{});
    sim.setCommand(1, 0.2, 0.0);
    sim.advance(1.0);
    return sim.pose(1).y;
  };
  EXPECT_EQ(y_after(3), dy[2] + truth.y);
  EXPECT_NE(y_after(3), y_after(4));
}

TEST(FleetSimulator, UnknownIdThrowsNamingIt) {
  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(1, PlanarPose{});
  const auto expectNamed = [](const auto& call) {
    try {
      call();
      ADD_FAILURE() << "no exception";
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("robot 7"), std::string::npos) << e.what();
    }
  };
  expectNamed([&] { sim.pose(7); });
  expectNamed([&] { sim.speed(7); });
  expectNamed([&] { sim.turnRate(7); });
  expectNamed([&] { sim.setCommand(7, 0.1, 0.0); });
  expectNamed([&] { sim.setBlocked(7, true); });
  EXPECT_TRUE(sim.hasRobot(1));
  EXPECT_FALSE(sim.hasRobot(7));
}

TEST(FleetSimulator, RefusesBadSettings) {
  EXPECT_THROW(FleetSimulator(199.0, DriveSettings{}, NoiseSettings{}, 1), std::invalid_argument);
  DriveSettings no_base;
  no_base.wheel_base = 0.0;
  EXPECT_THROW(FleetSimulator(kRate, no_base, NoiseSettings{}, 1), std::invalid_argument);
  NoiseSettings negative;
  negative.heading_noise = -0.1;
  EXPECT_THROW(FleetSimulator(kRate, DriveSettings{}, negative, 1), std::invalid_argument);

  FleetSimulator sim(kRate, DriveSettings{}, NoiseSettings{}, 1);
  sim.addRobot(1, PlanarPose{});
  EXPECT_THROW(sim.addRobot(1, PlanarPose{}), std::invalid_argument);
  EXPECT_THROW(sim.addRobot(2, PlanarPose{}, 0.0), std::invalid_argument);
  EXPECT_THROW(sim.setCommand(1, std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(sim.advance(-1.0), std::invalid_argument);
}
