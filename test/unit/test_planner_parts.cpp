// The parts of one robot's solve, each on its own: right of way (conflict zones, resting
// gaps, a goal that blocks for good), link choice (must links, the heuristic choice, free
// motion, the binaries, the links a plan declares and a still plan holds) and the
// problem builder (which rows each NLP gets). Robots on parallel straight lanes, so every
// expected value is worked out by hand; no Ipopt solve.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "mvpc_testbed/planner/link_choice.h"
#include "mvpc_testbed/planner/problem_builder.h"
#include "mvpc_testbed/planner/right_of_way.h"
#include "mvpc_testbed/scenario/safety_distance.h"
#include "planner_lanes.h"

using namespace mvpc;
using namespace mvpc::planner;
using mvpc::planner::test::kInf;
using mvpc::planner::test::lane;
using mvpc::planner::test::Lanes;

// ---- right of way -------------------------------------------------------------------------

// A on y = 1.5 from x = .5, B on x = 1.5 from y = .5, both 2 m: A at u and B at v are
// closer than .3 where (u - 1)^2 + (v - 1)^2 < .09. So A may not rest in u in (.7, 1.3)
// until B has passed v = 1 + sqrt(.09 - (u - 1)^2) — 1.3 at the crossing, less towards the
// ends. The zones cover that stretch, a few 1 cm cells wider at most (they are an outer
// approximation), each asking B to have passed at least that far at every u in it, and
// no farther than the outer disc's edge plus 5 cm (their spread) and a few cells.
TEST(RightOfWay, ConflictZonesOfTwoCrossingLanes) {
  const scenario::Robot a = lane(1, 0.5, 1.5, 2.5);
  scenario::Robot b = lane(2, 0.0, 0.0, 1.0);
  b.path = path::SplinePath({{1.5, 0.5}, {1.5, 2.5}}, false);
  const std::vector<ConflictZone> zones = conflictZones(a, b, 0.3);
  ASSERT_FALSE(zones.empty());
  constexpr double kCells = 0.03;
  EXPECT_GE(zones.front().from, 0.7 - kCells);
  EXPECT_LE(zones.front().from, 0.7);
  EXPECT_GE(zones.back().to, 1.3);
  EXPECT_LE(zones.back().to, 1.3 + kCells);
  for (std::size_t z = 0; z < zones.size(); ++z) {
    EXPECT_EQ(zones[z].other, 2);
    if (z > 0) {
      EXPECT_NEAR(zones[z].from, zones[z - 1].to, 1e-9);  // one stretch
    }
    for (double u = zones[z].from; u <= zones[z].to; u += 0.002) {
      const double r2 = 0.09 - (u - 1.0) * (u - 1.0);
      if (r2 <= 0.0) continue;
      EXPECT_GE(zones[z].other_until, 1.0 + std::sqrt(r2)) << u;
      // The outer approximation blocks cells up to .3 + kCells apart.
      const double outer = std::pow(0.3 + kCells, 2) - (u - 1.0) * (u - 1.0);
      EXPECT_LE(zones[z].other_until, 1.0 + std::sqrt(outer) + 0.05 + kCells) << u;
    }
  }
  // Parallel lanes 1 m apart never come within .3.
  EXPECT_TRUE(conflictZones(lane(1, 0.5, 1.0, 5.5), lane(2, 0.5, 2.0, 5.5), 0.3).empty());
}

// Robot 1 from u = .2, reach 2 (so u(H) <= 2.2). Zones [1, 1.5] of robot 2 (still before
// its 2.0: blocks) and [2, 2.4] of robot 3 (past its 1.0: does not). Gaps best first:
// (1.5, inf) then (-inf, 1); unrestricted last only when the previous plan does not rest
// in a gap.
TEST(RightOfWay, RestingGapsBetweenTheZonesStillToBePassed) {
  Lanes l({2, 3});
  l.rq.start = {0.2, 0.0};
  RobotPlan ahead = l.plans.at(3);
  ahead.start_u = 1.2;
  l.rq.others[1].plan = &ahead;
  l.plans.at(2).start_u = 0.5;
  const std::vector<ConflictZone> zones = {{2, 1.0, 1.5, 2.0}, {3, 2.0, 2.4, 1.0}};
  l.rq.zones = &zones;
  using Gaps = std::vector<std::pair<double, double>>;
  EXPECT_EQ(restingGaps(l.rq, 2.0), (Gaps{{1.5, kInf}, {-kInf, 1.0}, {-kInf, kInf}}));
  // A previous plan resting at .8 (in a gap): failing both gaps keeps it.
  RobotPlan previous = l.plans.at(1);
  previous.arc_lengths.assign(4, 0.8);
  l.rq.previous = &previous;
  EXPECT_EQ(restingGaps(l.rq, 2.0), (Gaps{{1.5, kInf}, {-kInf, 1.0}}));
  // ... resting at 1.2, inside the zone: unrestricted is the last resort again.
  previous.arc_lengths.assign(4, 1.2);
  EXPECT_EQ(restingGaps(l.rq, 2.0), (Gaps{{1.5, kInf}, {-kInf, 1.0}, {-kInf, kInf}}));
  // Reach .5 (u(H) <= .7): the gap past the zone is out of reach.
  EXPECT_EQ(restingGaps(l.rq, 0.5), (Gaps{{-kInf, 1.0}, {-kInf, kInf}}));
  // Without zones the plan rests anywhere.
  l.rq.zones = nullptr;
  EXPECT_EQ(restingGaps(l.rq, 2.0), (Gaps{{-kInf, kInf}}));
}

// FAILS on 3bbbf12 (planner bug, for the lead): a zone that reaches the path's end — the
// robot's goal in it (blocksAtGoal) — leaves no gap beyond it: u <= U = 5, and at u = 5
// robot 1 is in the zone. Robot 1 from u = 4.3 at rest (reach .75: u(H) <= 5.05), zone
// [4.5, 5.0] of robot 2, which has not passed (0 of 2.0); its previous plan rests at 4.3,
// in a gap. The one place to rest is (-inf, 4.5]. restingGaps also offers (5.0, inf),
// whose lower end is the goal itself, so the plan may come to rest at its goal in robot
// 2's way (goals_on_paths.yaml, cyclic_wait_three.yaml: the robot parks there for good).
TEST(RightOfWay, NoRestingGapBeyondAZoneThatReachesTheGoal) {
  Lanes l({2});
  l.rq.start = {4.3, 0.0};
  const std::vector<ConflictZone> zones = {{2, 4.5, 5.0, 2.0}};
  l.rq.zones = &zones;
  RobotPlan previous = l.plans.at(1);
  previous.arc_lengths.assign(4, 4.3);
  l.rq.previous = &previous;
  using Gaps = std::vector<std::pair<double, double>>;
  EXPECT_EQ(restingGaps(l.rq, 0.75), (Gaps{{-kInf, 4.5}}));
}

// ---- link choice ----------------------------------------------------------------------------

TEST(LinkChoice, MustLinksAreWhatEarlierPlansCountOn) {
  Lanes l({2, 3});
  l.rq.others[1].counts_on_me = {0, 1, 0, 1};
  l.rq.others[0].counts_on_me = {0, 0, 0, 1};
  EXPECT_EQ(mustLinks(l.rq), (Links{{}, {3}, {}, {2, 3}}));
}

// From rest, flat out and at rest at the end (s_max .3, a = +-.1, H = 4): speeds .1 .2 .1
// 0 (braking from s(4) = 0 caps s(3) at .1), u = .05 .2 .35 .4; without the rest at the
// end .1 .2 .3 .3. Near the goal (u = 4.9 of 5) the points stop at the goal.
TEST(LinkChoice, FreeMotionIsFlatOutAndEndsAtRest) {
  Lanes l({2});
  const RobotPlan free = freeMotion(l.rq, true);
  const std::vector<double> speeds = {0.1, 0.2, 0.1, 0.0}, u = {0.05, 0.2, 0.35, 0.4};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(free.speeds[k], speeds[k], 1e-12) << k;
    EXPECT_NEAR(free.arc_lengths[k], u[k], 1e-12) << k;
  }
  const std::vector<double> open = {0.1, 0.2, 0.3, 0.3};
  const RobotPlan flat_out = freeMotion(l.rq, false);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(flat_out.speeds[k], open[k], 1e-12) << k;
  l.rq.start = {4.9, 0.0};
  const RobotPlan at_goal = freeMotion(l.rq, true);
  EXPECT_NEAR(at_goal.arc_lengths[1], 5.1, 1e-12);  // unclipped progress ...
  EXPECT_NEAR((at_goal.points[1] - Eigen::Vector2d(5.5, 1.0)).norm(), 0.0, 1e-6);  // ... the goal
}

// Robot 3 (2 m away) is out of range until the robot can have moved .5 m towards it:
// step 4 only (reach .75). Step 2 is covered by the must link to 3. The nearest to the
// free motion otherwise: robot 2.
TEST(LinkChoice, ChoosesTheNearestReachableRobotBesideTheMustLinks) {
  Lanes l({2, 3});
  const RequestGeometry geo(l.rq, 1);
  const RobotPlan guess = freeMotion(l.rq, true);
  const Links must = {{}, {3}, {}, {}};
  EXPECT_EQ(chooseLinks(l.rq, geo, must, nullptr, guess), (Links{{2}, {3}, {2}, {2}}));
  // n_conn 2: only step 4 can have both (1.08 and 2.04 m from the guess's (.9, 1)).
  l.settings.n_conn = 2;
  EXPECT_EQ(chooseLinks(l.rq, geo, must, nullptr, guess), (Links{{2}, {3, 2}, {2}, {2, 3}}));
}

// Robot 4 (.9 m) is always nearer than robot 2 (1 m), but a previous choice of robot 2 is
// kept where it is within eta_d of the guess; a previous choice of robot 3 (2 m) is not.
TEST(LinkChoice, KeepsAPreviousChoiceWithinRange) {
  Lanes l({2, 3, 4});
  const RequestGeometry geo(l.rq, 1);
  const RobotPlan guess = freeMotion(l.rq, true);
  const Links none(4);
  EXPECT_EQ(chooseLinks(l.rq, geo, none, nullptr, guess), (Links{{4}, {4}, {4}, {4}}));
  const Links previous = {{2}, {3}, {2}, {}};
  EXPECT_EQ(chooseLinks(l.rq, geo, none, &previous, guess), (Links{{2}, {4}, {2}, {4}}));
}

// Binaries only where the must links fall short, for robots that can really be in range:
// robot 3 is within reach of step 4 (2 <= 1.5 + .75) but never within 1.5 m of robot 1's
// reachable stretch (its lane is 2 m away), so it gets none.
TEST(LinkChoice, RelaxedBinariesWhereTheMustLinksFallShort) {
  Lanes l({2, 3});
  const RequestGeometry geo(l.rq, 1);
  std::vector<Binary> binaries;
  std::vector<LinkCountRow> rows;
  EXPECT_EQ(relaxedBinaries(l.rq, geo, {{}, {3}, {}, {}}, &binaries, &rows), "");
  ASSERT_EQ(binaries.size(), 3u);
  const int steps[] = {1, 3, 4};
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(binaries[b].k, steps[b]);
    EXPECT_EQ(binaries[b].id, 2);
    EXPECT_EQ(binaries[b].n, 0u);
  }
  ASSERT_EQ(rows.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(rows[b].binaries, std::vector<int>{b});
    EXPECT_EQ(rows[b].rhs, 1.0);
  }
  // Two needed, only robot 2 can be had at step 1: no choice keeps the robot connected.
  l.settings.n_conn = 2;
  binaries.clear();
  rows.clear();
  EXPECT_EQ(relaxedBinaries(l.rq, geo, Links(4), &binaries, &rows),
            "at step 1 only 1 robots can be in range, n_conn is 2");
}

// ---- links a plan declares, links a still plan holds ------------------------------------

namespace {

// A copy of `plan` as a moving robot's (not holding still), with the same points.
RobotPlan moving(RobotPlan plan) {
  plan.solve_path = SolvePath::kFixedLinks;
  plan.fallback = false;
  return plan;
}

}  // namespace

TEST(LinkChoice, HoldsStillAtGoalFrozenOrWaitingOnly) {
  EXPECT_TRUE(holdsStill(plan::restingPlan(lane(1, 0.5, 1.0, 5.5).path, 1, 0, 1.0, 4, 0.0, 0.0,
                                           -0.1)));  // labelled kAtGoal
  RobotPlan p;
  for (SolvePath path : {SolvePath::kAtGoal, SolvePath::kFrozen, SolvePath::kWaiting}) {
    p.solve_path = path;
    EXPECT_TRUE(holdsStill(p)) << plan::toString(path);
  }
  for (SolvePath path : {SolvePath::kFixedLinks, SolvePath::kNearestLinks,
                         SolvePath::kBranchAndBound, SolvePath::kFallback}) {
    p.solve_path = path;
    EXPECT_FALSE(holdsStill(p)) << plan::toString(path);
  }
}

// Robot 1 at rest at (.5, 1); in range (eta_d 1.5): 5 (.5 m), 4 (.9), 2 (1.0); robot 3
// (2 m) is not. Nothing kept by the solve: every robot in range is a candidate. One link
// a step (n_conn 1): a robot that holds still first, then one that does not count on
// robot 1, then the nearest.
TEST(LinkChoice, DeclaredLinksPreferStillRobotsThenThoseNotCountingOnItThenTheNearest) {
  Lanes l({2, 3, 4, 5});
  const RobotPlan& mine = l.plans.at(1);
  const Links none(4);
  // All hold still: the nearest, 5.
  EXPECT_EQ(declaredLinks(l.rq, none, mine, Company()), (Links{{5}, {5}, {5}, {5}}));
  // 5 moves: 4 holds still, so 4 although 5 is nearer.
  const RobotPlan moving5 = moving(l.plans.at(5)), moving4 = moving(l.plans.at(4)),
                  moving2 = moving(l.plans.at(2));
  l.rq.others[3].plan = &moving5;
  EXPECT_EQ(declaredLinks(l.rq, none, mine, Company()), (Links{{4}, {4}, {4}, {4}}));
  // All move: the nearest, 5, except where it counts on robot 1 (steps 2, 3): then 4,
  // except where 4 counts on robot 1 too (step 3): then 2.
  l.rq.others[0].plan = &moving2;
  l.rq.others[2].plan = &moving4;
  l.rq.others[3].counts_on_me = {0, 1, 1, 0};
  l.rq.others[2].counts_on_me = {0, 0, 1, 0};
  EXPECT_EQ(declaredLinks(l.rq, none, mine, Company()), (Links{{5}, {4}, {2}, {5}}));
  // n_conn 2: exactly two a step, the best two (sorted by id).
  l.settings.n_conn = 2;
  EXPECT_EQ(declaredLinks(l.rq, none, mine, Company()), (Links{{4, 5}, {2, 4}, {2, 5}, {4, 5}}));
}

// Company where robot 1's path would leave the goals' cover (eta_d 1.5): at (5.5, -1.2) only
// robot 4's lane (y .1, 1.3 m away at x 5.5) passes within range — 2's (y 2) and 5's (y 1)
// stay 3.2 and 2.2 m off; at robot 1's start (.5, 1) the lanes of 2 (1 m), 4 (.9) and 5
// (.5) do, 3's (2 m) not. Robots that give it and do not count on robot 1 first, then
// those that hold still, then the other moving ones, then moving ones counting on it.
TEST(LinkChoice, DeclaredLinksOfARobotThatNeedsCompanyPreferThoseThatGiveIt) {
  Lanes l({2, 3, 4, 5});
  const RobotPlan& mine = l.plans.at(1);
  const Links none(4);
  const Company far_ahead(Eigen::Vector2d(5.5, -1.2), 1.5),
      at_start(Eigen::Vector2d(0.5, 1.0), 1.5);
  // All hold still: the nearest, 5, as without company.
  EXPECT_EQ(declaredLinks(l.rq, none, mine, far_ahead), (Links{{5}, {5}, {5}, {5}}));
  // 4 moves: 4, although 5 is nearer.
  const RobotPlan moving4 = moving(l.plans.at(4)), moving2 = moving(l.plans.at(2));
  l.rq.others[2].plan = &moving4;
  EXPECT_EQ(declaredLinks(l.rq, none, mine, far_ahead), (Links{{4}, {4}, {4}, {4}}));
  // 2 moves too and 4 counts on robot 1 at steps 2 and 3, 2 at step 3. 2 gives no company
  // far ahead: the still 5 at steps 2 and 3. At the start it does: there 2 at step 2; at
  // step 3, where both count on robot 1, the still 5.
  l.rq.others[0].plan = &moving2;
  l.rq.others[2].counts_on_me = {0, 1, 1, 0};
  l.rq.others[0].counts_on_me = {0, 0, 1, 0};
  EXPECT_EQ(declaredLinks(l.rq, none, mine, far_ahead), (Links{{4}, {5}, {5}, {4}}));
  EXPECT_EQ(declaredLinks(l.rq, none, mine, at_start), (Links{{4}, {2}, {5}, {4}}));
}

// Company is given by a moving robot whose path ahead, from where its plan starts, passes
// within eta_d of the uncovered point: never by one that holds still, nor once past it.
TEST(LinkChoice, CompanyIsGivenByMovingRobotsWhosePathAheadPassesThePoint) {
  Lanes l({4});
  const Company far_ahead(Eigen::Vector2d(5.5, -1.2), 1.5),
      at_start(Eigen::Vector2d(0.5, 1.0), 1.5);
  EXPECT_FALSE(Company().needed());
  EXPECT_TRUE(far_ahead.needed());
  EXPECT_FALSE(far_ahead.givenBy(l.rq.others[0]));  // 4 at its start holds still
  RobotPlan moving4 = moving(l.plans.at(4));
  l.rq.others[0].plan = &moving4;
  EXPECT_TRUE(far_ahead.givenBy(l.rq.others[0]));
  EXPECT_TRUE(at_start.givenBy(l.rq.others[0]));
  EXPECT_FALSE(Company().givenBy(l.rq.others[0]));
  // 4 at x 2.5 (u 2): (.5, 1) lies 2.06 m behind it. (A Company remembers its answers:
  // new ones for the moved plan.)
  moving4.start_u = 2.0;
  EXPECT_TRUE(Company(Eigen::Vector2d(5.5, -1.2), 1.5).givenBy(l.rq.others[0]));
  EXPECT_FALSE(Company(Eigen::Vector2d(0.5, 1.0), 1.5).givenBy(l.rq.others[0]));
  // 1.4 m below its goal (5.5, .1): just within range, then 1.6 m: out of it.
  EXPECT_TRUE(Company(Eigen::Vector2d(5.5, -1.3), 1.5).givenBy(l.rq.others[0]));
  EXPECT_FALSE(Company(Eigen::Vector2d(5.5, -1.5), 1.5).givenBy(l.rq.others[0]));
}

// Robot 1 on y = 1, x .5 -> 5.5; the others' goals at x = 5.5: 5's at (5.5, 1), 4's at
// (5.5, .1), 2's at (5.5, 2), 3's at (5.5, 3). Within eta_d 1.5 of robot 1 at x: 5's from
// x = 4 (u 3.5), 4's from 5.5 - sqrt(1.5^2 - .9^2) = 4.3 (u 3.8), 2's from
// 5.5 - sqrt(1.5^2 - 1) = 4.382 (u 3.882), 3's never. So the path from u onwards stays
// covered n_conn-fold from u 3.5 (n_conn 1), 3.8 (2), 3.882 (3), never for 4; where it is
// not, it is uncovered right where it starts.
TEST(LinkChoice, UncoveredPointWhereFewerThanNConnGoalsAreInRange) {
  Lanes l({2, 3, 4, 5});
  const scenario::Robot& one = l.robots.at(1);
  const auto uncovered = [&](double from_u, int n_conn) {
    return uncoveredPoint(one, from_u, l.rq.others, n_conn, 1.5);
  };
  ASSERT_TRUE(uncovered(3.45, 1).has_value());
  EXPECT_NEAR(uncovered(3.45, 1)->x(), 3.95, 1e-9);
  EXPECT_NEAR(uncovered(3.45, 1)->y(), 1.0, 1e-9);
  EXPECT_FALSE(uncovered(3.55, 1).has_value());
  EXPECT_TRUE(uncovered(3.75, 2).has_value());
  EXPECT_FALSE(uncovered(3.85, 2).has_value());
  EXPECT_TRUE(uncovered(3.85, 3).has_value());
  EXPECT_FALSE(uncovered(3.9, 3).has_value());
  EXPECT_TRUE(uncovered(4.9, 4).has_value());
  // No links needed, or no goal (a loop): never.
  EXPECT_FALSE(uncovered(0.0, 0).has_value());
  l.robots.at(1).loop = true;
  EXPECT_FALSE(uncovered(0.0, 1).has_value());
  // From the request: robot 1 at its start (u 0), n_conn 1.
  l.robots.at(1).loop = false;
  EXPECT_TRUE(Company(l.rq).needed());
  l.rq.start.u = 3.6;
  EXPECT_FALSE(Company(l.rq).needed());
}

// Robot 9 drives robot 1's line the other way, x 5.5 -> .5: 5's goal (5.5, 1) covers it up to
// x 4 (u 1.5), 4's goal (5.5, .1) up to x 4.3 (u 1.2), so it leaves the cover later on:
// within a sample (5 cm) past those points when it starts before them, right where it
// starts after them.
TEST(LinkChoice, UncoveredPointOfARobotDrivingOutOfTheCover) {
  Lanes l({2, 3, 4, 5});
  const scenario::Robot back = lane(9, 5.5, 1.0, 0.5);
  for (double from_u : {0.0, 1.0}) {
    const auto one = uncoveredPoint(back, from_u, l.rq.others, 1, 1.5);
    ASSERT_TRUE(one.has_value());
    EXPECT_NEAR(one->x(), 3.975, 0.026);
  }
  const auto two = uncoveredPoint(back, 0.0, l.rq.others, 2, 1.5);
  ASSERT_TRUE(two.has_value());
  EXPECT_NEAR(two->x(), 4.275, 0.026);
  const auto late = uncoveredPoint(back, 1.6, l.rq.others, 1, 1.5);
  ASSERT_TRUE(late.has_value());
  EXPECT_NEAR(late->x(), 3.9, 1e-9);
  // The request, from its start, and the same from the robot and its start.
  l.rq.robot = &back;
  EXPECT_TRUE(Company(l.rq).needed());
  EXPECT_TRUE(Company(back, 0.0, l.rq.others, 1, 1.5).needed());
  EXPECT_FALSE(Company(back, 0.0, l.rq.others, 0, 1.5).needed());
}

// Candidates are the robots in range of the solved plan (within eta_d, 1e-6 m of solver
// tolerance allowed), whatever the solve was held to; a kept link is declared even where
// the plan ends up a hair beyond the range. Robot 3 rests at (.5, 3); robot 1's plan has
// it 2.0 (step 1), 1.5 + 5e-6 (step 2), 1.5 + 5e-7 (step 3) and 1.4 m (step 4) away.
TEST(LinkChoice, DeclaredLinksAreAmongTheRobotsInRangeOfTheSolvedPlan) {
  Lanes l({3});
  RobotPlan mine = l.plans.at(1);
  mine.points[1] = {0.5, 1.5 - 5e-6};
  mine.points[2] = {0.5, 1.5 - 5e-7};
  mine.points[3] = {0.5, 1.6};
  EXPECT_EQ(declaredLinks(l.rq, Links(4), mine, Company()), (Links{{}, {}, {3}, {3}}));
  EXPECT_EQ(declaredLinks(l.rq, {{}, {3}, {}, {}}, mine, Company()), (Links{{}, {3}, {3}, {3}}));
}

// A still plan at robot 1's start: robots within eta_d only (3, 2 m away, never), n_conn a
// step, those that hold still first, then those its previous plan counted on, then the
// nearest.
TEST(LinkChoice, HoldingLinksPreferStillRobotsThenTheBoundOnesThenTheNearest) {
  Lanes l({2, 3, 4, 5});
  const RobotPlan& hold = l.plans.at(1);
  EXPECT_EQ(holdingLinks(l.rq.others, hold, nullptr, 1, 1.5, Company()),
            (Links{{5}, {5}, {5}, {5}}));
  EXPECT_EQ(holdingLinks(l.rq.others, hold, nullptr, 4, 1.5, Company()),
            (Links{{2, 4, 5}, {2, 4, 5}, {2, 4, 5}, {2, 4, 5}}));
  // 5 and 4 move, 2 holds still: 2.
  const RobotPlan moving5 = moving(l.plans.at(5)), moving4 = moving(l.plans.at(4)),
                  moving2 = moving(l.plans.at(2));
  l.rq.others[2].plan = &moving4;
  l.rq.others[3].plan = &moving5;
  EXPECT_EQ(holdingLinks(l.rq.others, hold, nullptr, 1, 1.5, Company()),
            (Links{{2}, {2}, {2}, {2}}));
  // All move: those the previous plan counted on (4 at steps 1 and 3; 3, out of range, at
  // step 2), else the nearest (5).
  l.rq.others[0].plan = &moving2;
  RobotPlan previous = hold;
  previous.links = {{4}, {3}, {4}, {}};
  EXPECT_EQ(holdingLinks(l.rq.others, hold, &previous, 1, 1.5, Company()),
            (Links{{4}, {5}, {4}, {5}}));
}

// A robot that needs company holds on to those that give it (the points of
// DeclaredLinksOfARobotThatNeedsCompanyPreferThoseThatGiveIt): those its previous plan
// counted on first, then the nearest, then robots that hold still; moving ones that give
// none last.
TEST(LinkChoice, HoldingLinksOfARobotThatNeedsCompanyPreferThoseThatGiveIt) {
  Lanes l({2, 3, 4, 5});
  const RobotPlan& hold = l.plans.at(1);
  const Company far_ahead(Eigen::Vector2d(5.5, -1.2), 1.5),
      at_start(Eigen::Vector2d(0.5, 1.0), 1.5);
  // All hold still: the nearest, 5.
  EXPECT_EQ(holdingLinks(l.rq.others, hold, nullptr, 1, 1.5, far_ahead),
            (Links{{5}, {5}, {5}, {5}}));
  // 4 and 2 move, the previous plan counted on 2 at step 2. Far ahead only 4 gives company:
  // 4 throughout; at the start both do: 2 at step 2. The still 5 is not taken although
  // nearest; without company it is.
  const RobotPlan moving4 = moving(l.plans.at(4)), moving2 = moving(l.plans.at(2));
  l.rq.others[0].plan = &moving2;
  l.rq.others[2].plan = &moving4;
  RobotPlan previous = hold;
  previous.links = {{5}, {2}, {}, {}};
  EXPECT_EQ(holdingLinks(l.rq.others, hold, &previous, 1, 1.5, far_ahead),
            (Links{{4}, {4}, {4}, {4}}));
  EXPECT_EQ(holdingLinks(l.rq.others, hold, &previous, 1, 1.5, at_start),
            (Links{{4}, {2}, {4}, {4}}));
  EXPECT_EQ(holdingLinks(l.rq.others, hold, &previous, 1, 1.5, Company()),
            (Links{{5}, {5}, {5}, {5}}));
}

// The range's edge: robot 3's plan 1.5 + 5e-7 m away at step 1 (within the 1e-6 allowed
// for solver tolerance), 1.5 + 5e-6 at step 2, 2 m after.
TEST(LinkChoice, HoldingLinksOnlyWithinTheRange) {
  Lanes l({3});
  RobotPlan three = l.plans.at(3);
  three.points[0] = {0.5, 2.5 + 5e-7};
  three.points[1] = {0.5, 2.5 + 5e-6};
  l.rq.others[0].plan = &three;
  EXPECT_EQ(holdingLinks(l.rq.others, l.plans.at(1), nullptr, 1, 1.5, Company()),
            (Links{{3}, {}, {}, {}}));
}

// ---- right of way: a goal that would block another for good -------------------------------

// Robot 1's goal is (5.5, 1). Robot 2 crossing at x = 5.4 (.1 m before it) comes within .3
// of robot 1's last .4 m, goal included: robot 1 at its goal would block it for good.
// Crossing at x = 3 it only meets robot 1's path around u = 2.5. Robot 2 ends at y = 2
// on its vertical lane, 1 m from robot 1's path: its goal blocks nobody.
TEST(RightOfWay, AGoalInTheZonesBlocksTheOtherForGood) {
  const scenario::Robot one = lane(1, 0.5, 1.0, 5.5);
  scenario::Robot near_goal = lane(2, 0.0, 0.0, 1.0), mid_path = lane(2, 0.0, 0.0, 1.0);
  near_goal.path = path::SplinePath({{5.4, 0.0}, {5.4, 2.0}}, false);
  mid_path.path = path::SplinePath({{3.0, 0.0}, {3.0, 2.0}}, false);
  EXPECT_TRUE(blocksAtGoal(conflictZones(one, near_goal, 0.3), one));
  EXPECT_FALSE(blocksAtGoal(conflictZones(one, mid_path, 0.3), one));
  EXPECT_FALSE(blocksAtGoal(conflictZones(near_goal, one, 0.3), near_goal));
  // By hand: a zone reaching the path's end (5 m) blocks; one that ends before does not;
  // no zones, or a closed path, never.
  EXPECT_TRUE(blocksAtGoal({{2, 4.6, 5.0, 1.0}}, one));
  EXPECT_FALSE(blocksAtGoal({{2, 2.2, 2.8, 1.0}}, one));
  EXPECT_FALSE(blocksAtGoal({}, one));
  scenario::Robot loop = one;
  loop.loop = true;
  EXPECT_FALSE(blocksAtGoal({{2, 4.6, 5.0, 1.0}}, loop));
}

// ---- problem builder ------------------------------------------------------------------------

// The squared safety distance of the lanes below, with the bow e = 2 sqrt((omega_max
// s_max)^2 + a^2) / 8 = sqrt(.1) / 4 (omega_max 1, s_max .3, a .1): d_eff = sqrt((.3 +
// e)^2 + (.3 dt)^2) = sqrt(.2336842) = .4834, plus the planning margin.
const double kDEff2 = std::pow(
    std::sqrt(std::pow(0.3 + std::sqrt(0.1) / 4, 2) + 0.09) + scenario::kPlanningMargin, 2);

// Robot 5 rests .5 m ahead on the same line, d_eff = .4834 (above). Within reach from step
// 1 on (.5 <= .4834 + .05): four safety rows, d^2 >= kDEff2. Robot 2 (1 m) only at step 4
// (1 <= .4834 + .75, not 1 <= .4834 + .45): one more. Speeds .1 .2 .1 0 (u = .05 .2 .35
// .4) come within .45, .3, .15, .1 of robot 5 at steps 1..4: the worst row is short by
// kDEff2 - .01.
TEST(ProblemBuilder, SafetyRowsFromTheStepsANeighbourCanBeReached) {
  Lanes l({5, 2});
  const PlannerOptions options;
  const ProblemBuilder builder(l.rq, options);
  EXPECT_EQ(builder.safetyRows().rows(), 4 + 1);
  SpeedProblem p = builder.withLinks(Links(4));
  ASSERT_NE(p.resting_gap, nullptr);
  // acceleration 4, goal u(1..3) 3, resting u(4) 1, no cap on a straight lane, safety 5.
  EXPECT_EQ(p.evaluator->rows(), 4 + 3 + 1 + 5);
  EXPECT_NEAR(p.evaluator->maxViolation({0.1, 0.2, 0.1, 0.0}), kDEff2 - 0.01, 1e-9);
  EXPECT_NEAR(p.evaluator->maxViolation({0.0, 0.0, 0.0, 0.0}), 0.0, 1e-12);
}

// A link to robot 5 at step 3 is the upper bound of that instant's safety row (one
// two-sided row); robot 2 at step 1 has no safety row (out of reach then), so its link is
// a row of its own. Either way the bound is eta_d^2 = 2.25.
TEST(ProblemBuilder, FixedLinksRideOnSafetyRowsOrGetTheirOwn) {
  Lanes l({5, 2});
  const ProblemBuilder builder(l.rq, PlannerOptions());
  SpeedProblem p = builder.withLinks({{2}, {}, {5}, {}});
  ProblemEvaluator& e = *p.evaluator;
  ASSERT_EQ(e.rows(), 13 + 1);
  std::vector<double> xl(4), xu(4), gl(14), gu(14);
  e.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  // Rows 8..12: safety of robot 5 at steps 1..4 and of robot 2 at step 4; row 13: the
  // link to robot 2.
  for (int r = 8; r <= 12; ++r) EXPECT_NEAR(gl[r], kDEff2, 1e-12) << r;
  EXPECT_EQ(gu[8], kInf);
  EXPECT_EQ(gu[9], kInf);
  EXPECT_NEAR(gu[10], 2.25, 1e-12);
  EXPECT_EQ(gu[11], kInf);
  EXPECT_EQ(gu[12], kInf);
  EXPECT_EQ(gl[13], -kInf);
  EXPECT_NEAR(gu[13], 2.25, 1e-12);
  // Variable bounds: 0 <= s <= .3, s(4) = 0.
  EXPECT_EQ(xu, (std::vector<double>{0.3, 0.3, 0.3, 0.0}));
}

// A relaxation: binaries bounded by the node, big-M rows with M = |q - here| + reach (1 +
// .05 at step 1 for robot 2), count rows; its start sets the free binaries the heuristic
// picks to 1.
TEST(ProblemBuilder, RelaxationAndItsStart) {
  Lanes l({2});
  const ProblemBuilder builder(l.rq, PlannerOptions());
  const std::vector<Binary> binaries = {{1, 0, 2}, {3, 0, 2}};
  const std::vector<LinkCountRow> rows = {{{0}, 1.0}, {{1}, 1.0}};
  SpeedProblem p = builder.relaxation(Links(4), binaries, rows, {-1, 1});
  ProblemEvaluator& e = *p.evaluator;
  ASSERT_EQ(e.variables(), 6);
  // 8 rows of motion, robot 2's safety row at step 4, 2 big-M rows (9, 10), 2 count rows.
  ASSERT_EQ(e.rows(), 8 + 1 + 2 + 2);
  std::vector<double> xl(6), xu(6), gl(13), gu(13);
  e.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  EXPECT_EQ(xl[4], 0.0);
  EXPECT_EQ(xu[4], 1.0);
  EXPECT_EQ(xl[5], 1.0);
  EXPECT_EQ(xu[5], 1.0);
  // At rest with C = 0: |p - q|^2 - (M + eta)^2 = 1 - 2.55^2 at step 1.
  const std::vector<double> x = {0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  std::vector<double> g(13);
  e.setPoint(x.data());
  e.constraints(g.data());
  EXPECT_NEAR(g[9], 1.0 - 2.55 * 2.55, 1e-9);
  EXPECT_NEAR(g[10], 1.0 - 1.5 * 1.5, 1e-9);  // C = 1: within eta_d
  EXPECT_EQ(g[11], 0.0);                      // sum of C at step 1 ...
  EXPECT_EQ(g[12], 1.0);                      // ... and at step 3
  EXPECT_EQ(builder.relaxationStart({0.1, 0.2, 0.1, 0.0}, binaries, {-1, -1}, {{2}, {}, {}, {}}),
            (std::vector<double>{0.1, 0.2, 0.1, 0.0, 1.0, 0.0}));
  EXPECT_EQ(builder.relaxationStart({0.1, 0.2, 0.1, 0.0}, binaries, {0, 1}, {{2}, {}, {}, {}}),
            (std::vector<double>{0.1, 0.2, 0.1, 0.0, 0.0, 1.0}));
}

// The warm start is the previous plan's speeds within 0..s_max; none: at rest.
TEST(ProblemBuilder, WarmStartFromThePreviousPlan) {
  Lanes l({2});
  EXPECT_EQ(ProblemBuilder(l.rq, PlannerOptions()).warmStart(), std::vector<double>(4, 0.0));
  RobotPlan previous = l.plans.at(1);
  previous.speeds = {0.1, 0.35, 0.2, -0.1};
  l.rq.previous = &previous;
  EXPECT_EQ(ProblemBuilder(l.rq, PlannerOptions()).warmStart(),
            (std::vector<double>{0.1, 0.3, 0.2, 0.0}));
}

// ---- broken invariants stop with the check's message ------------------------------------------

TEST(PlannerPartsDeathTest, ALinkToARobotThatIsNotANeighbourStops) {
  Lanes l({2, 3});
  const ProblemBuilder builder(l.rq, PlannerOptions());
  EXPECT_DEATH(builder.withLinks({{2}, {9}, {}, {}}),
               "check failed: n < request.others.size\\(\\): link to robot 9, which is not a "
               "neighbour");
}

TEST(PlannerPartsDeathTest, ANodeOfTheWrongSizeStops) {
  Lanes l({2});
  const ProblemBuilder builder(l.rq, PlannerOptions());
  EXPECT_DEATH(builder.relaxation(Links(4), {{1, 0, 2}}, {{{0}, 1.0}}, {-1, -1}),
               "check failed: node.size\\(\\) == binaries.size\\(\\)");
}
