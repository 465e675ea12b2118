// Audits from measured positions: interpolation, minimum distance, connectivity at the
// step instants and RMS tracking error, against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mvpc_testbed/eval/measured_run.h"

using Eigen::Vector2d;
using mvpc::eval::auditTracks;
using mvpc::eval::PositionTrack;
using mvpc::eval::rmsError;
using mvpc::eval::TimedPoint;

namespace {

mvpc::scenario::Scenario threeRobots(double eta_d, int n_conn) {
  mvpc::scenario::Scenario sc;
  for (int id : {1, 2, 3}) {
    mvpc::scenario::Robot r;
    r.id = id;
    sc.robots.push_back(r);
  }
  sc.planner.dt = 1.0;
  sc.planner.eta_d = eta_d;
  sc.planner.n_conn = n_conn;
  return sc;
}

PositionTrack line(Vector2d from, Vector2d velocity, double t_end) {
  PositionTrack track;
  for (double t = 0.0; t <= t_end + 1e-9; t += 0.5) track.add(t, from + t * velocity);
  return track;
}

}  // namespace

TEST(PositionTrack, InterpolatesAndRefusesBadSamples) {
  PositionTrack track;
  EXPECT_TRUE(track.add(1.0, {0, 0}));
  EXPECT_TRUE(track.add(3.0, {2, 4}));
  EXPECT_FALSE(track.add(3.0, {9, 9}));  // not later
  EXPECT_FALSE(track.add(4.0, {std::numeric_limits<double>::quiet_NaN(), 0}));
  EXPECT_TRUE(track.at(2.5).isApprox(Vector2d(1.5, 3.0)));  // 3/4 of the way
  EXPECT_TRUE(track.at(0.0).isApprox(Vector2d(0, 0)));      // clamped
  EXPECT_TRUE(track.at(9.0).isApprox(Vector2d(2, 4)));
}

TEST(AuditTracks, MinimumDistanceAndConnectivity) {
  const auto sc = threeRobots(1.5, 1);
  std::map<int, PositionTrack> tracks;
  // Robots 1 and 2 on parallel lines 0.4 m apart, 2 passing 1 at t = 2 s (x: 0 vs
  // -2 + t): closest 0.4 m at t = 2. Robot 3 drives away from x = 1 at 1 m/s along y = 0,
  // and is 1.5 m from robot 1 (at x = 0) at t = 0.5 only.
  tracks[1] = line({0, 0}, {0, 0}, 6);
  tracks[2] = line({-2, 0.4}, {1, 0}, 6);
  tracks[3] = line({1, 0}, {0, -1}, 6);
  const auto audit = auditTracks(sc, tracks, 0.0, 0.0, 6.0, 0.01, 1e-9);
  EXPECT_NEAR(audit.min_pair_distance, 0.4, 1e-9);
  EXPECT_NEAR(audit.closest_time, 2.0, 1e-9);
  EXPECT_EQ(audit.closest_a, 1);
  EXPECT_EQ(audit.closest_b, 2);
  // Step instants t = 0..6 (7 of them). Distances (1-2, 1-3, 2-3):
  //  t: 1-2 = |(t-2, .4)|, 1-3 = sqrt(1 + t^2), 2-3 = |(t-3, t+.4)|
  //  robot 1 has 2 within 1.5 for t in [0.53, 3.47] -> t = 1, 2, 3 ok; t = 0 ok via 3 (1.0);
  //  t = 4, 5, 6: 1-2 >= 2.04, 1-3 >= 4.1 -> violation (3 instants).
  //  robot 2: t = 0: 1-2 = 2.04, 2-3 = 3.03 -> violation; t = 1..3 ok via 1; t >= 4:
  //  2-3 = |(t-3, t+.4)| >= 4.5 -> violation (3). robot 3: t = 0 ok (1.0 from 1); t = 1:
  //  1-3 = 1.41 ok; t = 2: 1-3 = 2.24, 2-3 = 2.6 -> violation; t >= 2 all violate (5).
  EXPECT_EQ(audit.step_instants, 7);
  EXPECT_EQ(audit.connectivity_violations, 3 + 4 + 5);
}

TEST(AuditTracks, ARobotThatLeftIsNoOnesNeighbourAndNeedsNone) {
  const auto sc = threeRobots(0.8, 1);
  // A chain at rest, 0.7 m apart (eta_d 0.8): 1 - 2 - 3; step instants t = 0..4.
  std::map<int, PositionTrack> tracks;
  tracks[1] = line({0, 0}, {0, 0}, 4);
  tracks[2] = line({0.7, 0}, {0, 0}, 4);
  tracks[3] = line({1.4, 0}, {0, 0}, 4);
  EXPECT_EQ(auditTracks(sc, tracks, 0.0, 0.0, 4.0, 0.01, 1e-9).connectivity_violations, 0);
  // The middle leaves at t = 2.5: at t = 3 and 4 robots 1 and 3 (1.4 m apart) have no
  // neighbour: 2 x 2. Robot 2 itself needs none from then on.
  const auto middle = auditTracks(sc, tracks, 0.0, 0.0, 4.0, 0.01, 1e-9, {{2, 2.5}});
  EXPECT_EQ(middle.connectivity_violations, 4);
  EXPECT_EQ(middle.step_instants, 5);
  EXPECT_NEAR(middle.min_pair_distance, 0.7, 1e-9);  // it is still there
  // Robot 3 drives away at 1 m/s from t = 0: 1.7 m from robot 2 at t = 1, so 4
  // shortfalls (t = 1..4) while it is in the fleet, none once it left at t = 1.
  tracks[3] = line({1.4, 0}, {1, 0}, 4);
  EXPECT_EQ(auditTracks(sc, tracks, 0.0, 0.0, 4.0, 0.01, 1e-9).connectivity_violations, 4);
  EXPECT_EQ(auditTracks(sc, tracks, 0.0, 0.0, 4.0, 0.01, 1e-9, {{3, 1.0}}).connectivity_violations,
            0);
}

TEST(RmsError, ConstantOffsetGivesItsLength) {
  const PositionTrack actual = line({0, 0}, {0.1, 0}, 10);
  std::vector<TimedPoint> reference;
  for (double t = 0.0; t <= 10.0; t += 0.02) reference.push_back({t, {0.1 * t + 0.03, 0.04}});
  reference.push_back({11.0, {100, 100}});               // outside the actual track: ignored
  EXPECT_NEAR(rmsError(reference, actual), 0.05, 1e-9);  // |(0.03, 0.04)|
  EXPECT_EQ(rmsError({}, actual), -1.0);
}

// ---------------------------------------------------------------------------
#include "mvpc_testbed/eval/safety.h"

TEST(ClosestPair, FindsThePairAndHandlesTooFewRobots) {
  // Three robots: 1-2 are 5 m apart, 1-3 are 3 m (3-4-5 triangle), 2-3 are 4 m.
  const auto p = mvpc::eval::closestPair({{1, {0, 0}}, {2, {4, 3}}, {3, {0, 3}}});
  EXPECT_EQ(p.a, 1);
  EXPECT_EQ(p.b, 3);
  EXPECT_DOUBLE_EQ(p.distance, 3.0);
  const auto none = mvpc::eval::closestPair({{7, {1, 1}}});
  EXPECT_EQ(none.a, -1);
  EXPECT_TRUE(std::isinf(none.distance));
}
