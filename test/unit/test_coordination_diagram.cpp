// Path-coordination diagrams: diagrams worked out by hand (straight paths, whose distance
// is a closed-form function of the two arc lengths), the refusals they imply, the forced
// precedence of obstacles, hand-made grids for the dynamic programming, seeded random
// straight pairs against the closed-form verdict, soundness of the blocked cells on curved
// random paths, every shipped scenario accepted, and the loader's enforced distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/safety_distance.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;
using Eigen::Vector2d;

namespace {

// d_safe 0.3 m, s_max 0.2 m/s, a +-0.1 m/s^2, omega_max 1 rad/s for both, dt 1 s, two
// checked instants per step (tau = 0.5 s): the bow e = 2 sqrt(0.2^2 + 0.1^2) 0.5^2 / 8 =
// sqrt(0.05) / 16 and D = sqrt((0.3 + e)^2 + ((0.2 + 0.2) 0.5 / 2)^2) = 0.329516 m
// (safety_distance.h), plus the planning margin.
const double kD = std::hypot(0.3 + std::sqrt(0.05) / 16, 0.1) + kPlanningMargin;

// A two-robot scenario on straight paths a -> b and c -> d in a 4 m x 4 m arena.
std::string twoRobots(Vector2d a, Vector2d b, Vector2d c, Vector2d d) {
  std::ostringstream y;
  y << "name: pair\narena: {width: 4.0, height: 4.0}\n"
       "limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}\n"
       "planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 3.0, n_conn: 0, "
       "safety_subsamples: 2}\n"
       "robots:\n"
    << "  - {id: 1, tag: {id: 0}, waypoints: [[" << a.x() << ", " << a.y() << "], [" << b.x()
    << ", " << b.y() << "]]}\n"
    << "  - {id: 2, tag: {id: 1}, waypoints: [[" << c.x() << ", " << c.y() << "], [" << d.x()
    << ", " << d.y() << "]]}\n";
  return y.str();
}

PairDiagram onlyPair(const Scenario& s) {
  const std::vector<PairDiagram> pairs = coordinationDiagrams(s);
  EXPECT_EQ(pairs.size(), 1u);
  return pairs.at(0);
}

DiagramGrid gridOf(const Scenario& s) {
  return diagramGrid(pathCells(s.robots[0].path), pathCells(s.robots[1].path), kD);
}

std::string refusal(const Scenario& s) {
  try {
    requireCoordination(s);
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "robots[id=1], robots[id=2]");
    return e.what();
  }
  ADD_FAILURE() << "accepted, but it must be refused";
  return "";
}

bool says(const std::string& text, const std::string& phrase) {
  return text.find(phrase) != std::string::npos;
}

}  // namespace

// Robot 1 along y = 2 from x = 0.5 (u_1 = x - 0.5), robot 2 along x = 2 from y = 0.5
// (u_2 = y - 0.5): |p_1 - p_2|^2 = (u_1 - 1.5)^2 + (u_2 - 1.5)^2, so the blocked set is the
// open disc of radius D around (1.5, 1.5), and both paths are 3 m (300 cells of 1 cm).
TEST(CoordinationDiagram, PerpendicularCrossingIsADisc) {
  const Scenario s = parseScenario(twoRobots({0.5, 2}, {3.5, 2}, {2, 0.5}, {2, 3.5}), "cross");
  const DiagramGrid g = gridOf(s);
  ASSERT_EQ(g.cells_i, 300);
  ASSERT_EQ(g.cells_j, 300);
  const double h = 0.01;
  const auto disc = [](double u1, double u2) { return std::hypot(u1 - 1.5, u2 - 1.5); };
  int blocked = 0;
  for (int a = 0; a < g.cells_i; ++a) {
    for (int b = 0; b < g.cells_j; ++b) {
      const double lo1 = a * h, lo2 = b * h;
      const double centre = disc(lo1 + h / 2, lo2 + h / 2);
      if (g.isBlocked(a, b)) {
        ++blocked;
        // Sound: the whole cell (its farthest point is a corner) is inside the disc.
        for (const double c1 : {lo1, lo1 + h})
          for (const double c2 : {lo2, lo2 + h}) EXPECT_LT(disc(c1, c2), kD) << a << " " << b;
      } else {
        // Not needlessly coarse: a cell well inside the disc is blocked.
        EXPECT_GT(centre, kD - 2 * h) << a << " " << b;
      }
    }
  }
  // About the disc's area in cells, pi D^2 / h^2 = 1300, less a rim of up to two cells.
  EXPECT_GT(blocked, M_PI * std::pow(kD - 2 * h, 2) / (h * h));
  EXPECT_LT(blocked, M_PI * kD * kD / (h * h));
  EXPECT_TRUE(g.blockedAt(1.5, 1.5));
  EXPECT_TRUE(g.blockedAt(1.5 + 0.25, 1.5));
  EXPECT_TRUE(g.blockedAt(1.5 - 0.2, 1.5 + 0.2));  // 0.283 m from the crossing
  EXPECT_FALSE(g.blockedAt(1.5 + 0.45, 1.5));
  EXPECT_FALSE(g.blockedAt(1.5 + 0.27, 1.5 + 0.27));  // 0.382 m > D = 0.330 m
  EXPECT_FALSE(g.blockedAt(0.0, 0.0));

  const PairDiagram d = onlyPair(s);
  EXPECT_TRUE(d.passable);
  EXPECT_TRUE(d.reason.empty());
  EXPECT_NEAR(d.safe_distance, kD, 1e-12);
  ASSERT_EQ(d.obstacles.size(), 1u);
  const Obstacle& o = d.obstacles.front();
  EXPECT_EQ(o.forced, Precedence::either);  // far from every edge
  // An inner approximation of [1.5 - D, 1.5 + D] on both paths, by at most two cells.
  for (const auto& [from, to] : {std::pair{o.i_from, o.i_to}, std::pair{o.j_from, o.j_to}}) {
    EXPECT_GE(from, 1.5 - kD);
    EXPECT_LE(from, 1.5 - kD + 2 * h);
    EXPECT_LE(to, 1.5 + kD);
    EXPECT_GE(to, 1.5 + kD - 2 * h);
  }
  EXPECT_NO_THROW(requireCoordination(s));
}

// Robot 1 (1, 1) -> (3, 1), robot 2 (3, 1) -> (1, 1): |p_1 - p_2| = |2 - u_1 - u_2|, a band
// from the top-left to the bottom-right of the diagram that no monotone path crosses.
TEST(CoordinationDiagram, HeadOnSwapIsRefusedNamingThePair) {
  const Scenario s = parseScenario(twoRobots({1, 1}, {3, 1}, {3, 1}, {1, 1}), "swap");
  const DiagramGrid g = gridOf(s);
  EXPECT_TRUE(g.blockedAt(1.0, 1.0));
  EXPECT_TRUE(g.blockedAt(0.0, 2.0));  // robot 1 still at its start, robot 2 at its goal
  EXPECT_TRUE(g.blockedAt(2.0, 0.0));
  EXPECT_FALSE(g.blockedAt(0.5, 0.5));  // 1 m apart
  EXPECT_FALSE(g.blockedAt(1.5, 1.5));

  const PairDiagram d = onlyPair(s);
  EXPECT_FALSE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 1u);
  EXPECT_EQ(d.obstacles.front().forced, Precedence::neither);
  const std::string why = refusal(s);
  EXPECT_TRUE(says(why, "robot 1 and robot 2 cannot pass each other")) << why;
  EXPECT_TRUE(says(why, "0.330 m")) << why;
  // Robot 1's start blocks robot 2 where robot 2 is within D of (1, 1): u_2 in (2 - D, 2] =
  // (1.639, 2], of which the grid keeps all but up to a few cm at the low end.
  EXPECT_TRUE(says(why, "robot 1's start blocks robot 2's path at u in [1.6")) << why;
  EXPECT_TRUE(says(why, "robot 2's start blocks robot 1's path at u in [1.6")) << why;
  EXPECT_TRUE(says(why, ", 2.00] m")) << why;
}

// Robot 2 waits 0.3 m beside robot 1's lane at x = 2 and parks on it: its start keeps
// robot 1 from passing x = 2 (robot 2 must move first), its goal keeps robot 1 from passing
// after it arrives (robot 1 must pass first). |p_1 - p_2|^2 = (u_1 - 1)^2 + (0.3 - u_2)^2
// < D^2 holds for |u_1 - 1| < 0.2 at every u_2 in [0, 0.3]: a cut from bottom to top.
TEST(CoordinationDiagram, GoalParkedOnTheLaneNextToItsStartIsRefused) {
  const Scenario s = parseScenario(twoRobots({1, 1}, {3, 1}, {2, 1.3}, {2, 1}), "parked");
  const PairDiagram d = onlyPair(s);
  EXPECT_FALSE(d.passable);
  const std::string why = refusal(s);
  EXPECT_TRUE(says(why, "robot 2's goal blocks robot 1's path")) << why;
  EXPECT_TRUE(says(why, "robot 2's start blocks robot 1's path")) << why;
}

// Robot 2 drives from (2, 2) down onto the middle of robot 1's lane at (2, 1): legal, if
// robot 1 passes first. |p_1 - p_2|^2 = (u_1 - 1)^2 + (1 - u_2)^2: the obstacle is half a
// disc around (1, 1), touching only u_2 = U_2 = 1 (robot 2's goal blocks robot 1).
TEST(CoordinationDiagram, GoalOnTheOthersPathIsPassableWithTheGoalRobotSecond) {
  const Scenario s = parseScenario(twoRobots({1, 1}, {3, 1}, {2, 2}, {2, 1}), "goal_on_path");
  const PairDiagram d = onlyPair(s);
  EXPECT_TRUE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 1u);
  const Obstacle& o = d.obstacles.front();
  EXPECT_EQ(o.forced, Precedence::i_first);
  EXPECT_NEAR(o.i_from, 1 - kD, 0.04);
  EXPECT_NEAR(o.i_to, 1 + kD, 0.04);
  EXPECT_NEAR(o.j_from, 1 - kD, 0.04);
  EXPECT_NEAR(o.j_to, 1.0, 1e-9);
  EXPECT_NO_THROW(requireCoordination(s));
}

// The same with the roles swapped: robot 1 parks on robot 2's lane, robot 2 must go first.
TEST(CoordinationDiagram, GoalOnTheOthersPathForcesTheOtherFirst) {
  const Scenario s = parseScenario(twoRobots({2, 2}, {2, 1}, {1, 1}, {3, 1}), "goal_on_path");
  const PairDiagram d = onlyPair(s);
  EXPECT_TRUE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 1u);
  EXPECT_EQ(d.obstacles.front().forced, Precedence::j_first);
  EXPECT_NEAR(d.obstacles.front().i_to, 1.0, 1e-9);
}

// Two robots that never come near each other: no obstacle.
TEST(CoordinationDiagram, DistantPathsHaveNoObstacle) {
  const PairDiagram d =
      onlyPair(parseScenario(twoRobots({0.5, 0.5}, {0.5, 3.5}, {3.5, 0.5}, {3.5, 3.5}), "far"));
  EXPECT_TRUE(d.passable);
  EXPECT_TRUE(d.obstacles.empty());
}

// A hand-made 10 x 10 grid of 0.1 m cells: column 3 blocked for rows 0..5 (robot 2's start
// blocks robot 1 there) and column 6 for rows 4..9 (robot 2's goal). A monotone path must
// cross column 3 above row 5, then column 6 below row 4: impossible, though neither region
// alone cuts the diagram.
TEST(CoordinationDiagram, TrappedBetweenTwoObstaclesIsRefused) {
  DiagramGrid g;
  g.cells_i = g.cells_j = 10;
  g.cell_i = g.cell_j = 0.1;
  g.rows.resize(10);
  g.rows[3] = {{0, 5}};
  g.rows[6] = {{4, 9}};
  const PairDiagram d = analyseDiagram(g, 1, 2, 0.4);
  EXPECT_FALSE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 2u);
  EXPECT_EQ(d.obstacles[0].forced, Precedence::j_first);
  EXPECT_EQ(d.obstacles[1].forced, Precedence::i_first);
  EXPECT_DOUBLE_EQ(d.obstacles[0].i_from, 0.3);
  EXPECT_DOUBLE_EQ(d.obstacles[0].i_to, 0.4);
  EXPECT_DOUBLE_EQ(d.obstacles[0].j_to, 0.6);
  EXPECT_TRUE(says(d.reason, "robot 2's start blocks robot 1's path at u in [0.30, 0.40] m"))
      << d.reason;
  EXPECT_TRUE(says(d.reason, "robot 2's goal blocks robot 1's path at u in [0.60, 0.70] m"))
      << d.reason;

  // Column 3 blocked only up to row 2: cross it at row 3, then column 6 at row 3.
  g.rows[3] = {{0, 2}};
  EXPECT_TRUE(analyseDiagram(g, 1, 2, 0.4).passable);
}

// Two blocked cells meeting at a corner stop a path between them: one obstacle, a cut.
TEST(CoordinationDiagram, DiagonalNeighboursFormOneObstacle) {
  DiagramGrid g;
  g.cells_i = g.cells_j = 2;
  g.cell_i = g.cell_j = 1.0;
  g.rows = {{{1, 1}}, {{0, 0}}};  // cells (0, 1) and (1, 0)
  const PairDiagram d = analyseDiagram(g, 4, 7, 0.4);
  EXPECT_FALSE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 1u);
  EXPECT_EQ(d.obstacles.front().forced, Precedence::neither);
}

// Curved seeded random paths: every point of a blocked cell (its corners, its centre and
// random points in it) is truly closer than D, by direct evaluation of the two paths.
TEST(CoordinationDiagram, BlockedCellsAreBlockedEverywhereOnCurvedPaths) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> coord(0.5, 3.5), unit(0.0, 1.0);
  const double d = 0.45;
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector2d> wi, wj;
    for (int k = 0; k < 4; ++k) {
      wi.emplace_back(coord(rng), coord(rng));
      wj.emplace_back(coord(rng), coord(rng));
    }
    mvpc::path::SplinePath pi, pj;
    try {
      pi = mvpc::path::SplinePath(wi, false);
      pj = mvpc::path::SplinePath(wj, false);
    } catch (const std::invalid_argument&) {
      continue;  // a near-cusp the path refuses
    }
    const DiagramGrid g = diagramGrid(pathCells(pi), pathCells(pj), d);
    for (int a = 0; a < g.cells_i; ++a) {
      for (int b = 0; b < g.cells_j; ++b) {
        if (!g.isBlocked(a, b)) continue;
        for (int k = 0; k < 6; ++k) {
          const double fa = k < 4 ? k % 2 : (k == 4 ? 0.5 : unit(rng));
          const double fb = k < 4 ? k / 2 : (k == 4 ? 0.5 : unit(rng));
          const double ui = (a + fa) * g.cell_i, uj = (b + fb) * g.cell_j;
          EXPECT_LT((pi.position(ui) - pj.position(uj)).norm(), d);
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);  // the random paths do cross
}

// Seeded random pairs of straight paths. |p_i(u_i) - p_j(u_j)|^2 is then a convex quadratic
// in (u_i, u_j), so the blocked set is convex, and a convex set cuts every monotone path
// exactly when it meets {u_i = 0 or u_j = U_j} and {u_i = U_i or u_j = 0} (otherwise the
// path along the two untouched edges is free). Meeting an edge is a point-to-segment
// distance: u_i = 0 is robot i's start against robot j's segment, and so on. The grid
// must never refuse a passable pair, and must refuse every pair whose deciding distances
// are below D by a margin of a few cells.
TEST(CoordinationDiagram, StraightPairsAgreeWithTheClosedForm) {
  const auto toSegment = [](Vector2d p, Vector2d a, Vector2d b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return (p - (a + t * (b - a))).norm();
  };
  std::mt19937 rng(15001);
  std::uniform_real_distribution<double> coord(0.5, 2.5);
  const double d = 0.4, margin = 0.03;
  int refused = 0, passable = 0, surely_refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vector2d si(coord(rng), coord(rng)), gi(coord(rng), coord(rng));
    const Vector2d sj(coord(rng), coord(rng)), gj(coord(rng), coord(rng));
    if ((gi - si).norm() < 0.3 || (gj - sj).norm() < 0.3) continue;
    const double left = toSegment(si, sj, gj), top = toSegment(gj, si, gi);
    const double bottom = toSegment(sj, si, gi), right = toSegment(gi, sj, gj);
    const bool cut = std::min(left, top) < d && std::min(bottom, right) < d;
    const bool surely_cut =
        std::min(left, top) < d - margin && std::min(bottom, right) < d - margin;
    const PairDiagram diagram =
        analyseDiagram(diagramGrid(pathCells(mvpc::path::SplinePath({si, gi}, false)),
                                   pathCells(mvpc::path::SplinePath({sj, gj}, false)), d),
                       1, 2, d);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ": left " << left << " top " << top
                                      << " bottom " << bottom << " right " << right);
    if (!diagram.passable) {
      ++refused;
      EXPECT_TRUE(cut);  // sound
      EXPECT_FALSE(diagram.reason.empty());
    } else {
      ++passable;
    }
    if (surely_cut) {
      ++surely_refused;
      EXPECT_FALSE(diagram.passable);
    }
  }
  EXPECT_GT(refused, 40);  // both verdicts are well represented
  EXPECT_GT(passable, 40);
  EXPECT_GT(surely_refused, 40);
}

// Every shipped scenario (config/scenarios, the suite under it included, and the good
// test file) passes; late_braking's robot 2 drives past robot 1's start.
TEST(CoordinationDiagram, EveryShippedScenarioIsAccepted) {
  const std::filesystem::path source = MVPC_SOURCE_DIR;
  std::vector<std::filesystem::path> files = {source / "test/data/good_three_robots.yaml"};
  for (const auto& e : std::filesystem::recursive_directory_iterator(source / "config/scenarios"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const Scenario s = loadScenario(f.string());
    EXPECT_NO_THROW(requireCoordination(s));
  }
  // late_braking: robot 2 passes 0.32 m from robot 1's start, inside its D = 0.388 m (one
  // checked instant per step): an obstacle at robot 1's start, so robot 1 must move off first.
  const Scenario late = loadScenario((source / "config/scenarios/late_braking.yaml").string());
  const PairDiagram d = onlyPair(late);
  EXPECT_TRUE(d.passable);
  ASSERT_EQ(d.obstacles.size(), 1u);
  EXPECT_EQ(d.obstacles.front().forced, Precedence::i_first);
  EXPECT_DOUBLE_EQ(d.obstacles.front().i_from, 0.0);
}

// Loop robots have no goal: they are in no pair.
TEST(CoordinationDiagram, LoopRobotsAreLeftOut) {
  std::string text = twoRobots({1, 1}, {3, 1}, {3, 1}, {1, 1});  // a refused swap ...
  text.replace(text.find("[[3, 1], [1, 1]]"), 16, "[[3, 1], [3, 2], [2, 2], [3, 1]], loop: true");
  const Scenario s = parseScenario(text, "loop");
  EXPECT_TRUE(coordinationDiagrams(s).empty());  // ... with robot 2 on a loop
  EXPECT_NO_THROW(requireCoordination(s));
}

// Starts (and goals) farther apart than d_safe but closer than the enforced distance are
// refused by the loader, naming that distance: D = 0.329516 m (plus the planning margin).
TEST(CoordinationDiagram, StartsAndGoalsAreCheckedAgainstTheEnforcedDistance) {
  for (const bool goals : {false, true}) {
    const std::string text = goals ? twoRobots({1, 1}, {1, 3}, {3, 1}, {1.32, 3})
                                   : twoRobots({1, 1}, {1, 3}, {1.32, 1}, {3, 3});
    try {
      parseScenario(text, "close");
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.field(), goals ? "robots[id=2].waypoints[1]" : "robots[id=2].waypoints[0]");
      EXPECT_TRUE(says(what, "0.32 m from robot 1's")) << what;
      EXPECT_TRUE(says(what, "enforced safety distance 0.329616 m")) << what;
    }
  }
  // 0.34 m apart: accepted.
  EXPECT_NO_THROW(parseScenario(twoRobots({1, 1}, {1, 3}, {1.34, 1}, {3, 3}), "apart"));
}
