// The planner's round (issue 15): a robot with nowhere farther to rest waits without a
// solve; every link a plan in force declares binds its partner, whichever planned last;
// a robot whose goal would block another for good lets it pass first; robots that make no
// progress are counted stuck once and resolved when they move on. Straight lanes and
// crossings whose expected values are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/planner/link_choice.h"
#include "mvpc_testbed/planner/links.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/planner/right_of_way.h"
#include "mvpc_testbed/scenario/safety_distance.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "planner_lanes.h"

using namespace mvpc;
using namespace mvpc::planner;
using mvpc::planner::test::Lanes;

namespace {

PlannerOptions deterministic() {
  PlannerOptions options;
  options.deterministic = true;
  return options;
}

}  // namespace

// ---- waiting: nowhere farther to rest ------------------------------------------------------

// Robot 1 at rest at u = 0, its plan in force at rest there. A zone [0, 1] of robot 2,
// which has not passed (it is at 0 of the 2.0 it must pass): the gaps are (-inf, 0] only
// (past 1 is out of reach: .75 m in 4 steps from rest), so it waits: no NLP, its plan in force kept
// as kWaiting, links chosen afresh among the robots in range (its previous plan counted on
// none at steps 3 and 4). The others' goals are 5 m away, so robot 1's path leaves their
// cover (link_choice.h): it needs company, and takes robot 4 (.9 m, moving) before robot 2
// (1 m, holds still).
TEST(Waiting, ARobotWithNowhereFartherToRestWaitsWithoutASolve) {
  Lanes l({2, 4});
  RobotPlan moving4 = l.plans.at(4);
  moving4.solve_path = SolvePath::kFixedLinks;
  l.rq.others[1].plan = &moving4;
  const std::vector<ConflictZone> zones = {{2, 0.0, 1.0, 2.0}};
  l.rq.zones = &zones;
  RobotPlan in_force = l.plans.at(1);
  in_force.links = {{4}, {4}, {}, {}};
  l.rq.previous = &in_force;
  RobotSolver solver(deterministic());
  const PlanOutcome wait = solver.solve(l.rq);
  EXPECT_EQ(wait.plan.solve_path, SolvePath::kWaiting);
  EXPECT_FALSE(wait.plan.fallback);
  EXPECT_EQ(wait.stats.nlp_solves, 0);
  EXPECT_EQ(wait.plan.speeds, std::vector<double>(4, 0.0));
  EXPECT_EQ(wait.plan.arc_lengths, std::vector<double>(4, 0.0));
  EXPECT_EQ(wait.plan.links, (Links{{4}, {4}, {4}, {4}}));

  // The zone starting .2 ahead leaves (-inf, .2] to rest in: a solve, ending at most there.
  const std::vector<ConflictZone> ahead = {{2, 0.2, 1.2, 2.0}};
  l.rq.zones = &ahead;
  const PlanOutcome move = solver.solve(l.rq);
  EXPECT_NE(move.plan.solve_path, SolvePath::kWaiting);
  EXPECT_GE(move.stats.nlp_solves, 1);
  EXPECT_FALSE(move.plan.fallback);
  EXPECT_GT(move.plan.arc_lengths.back(), 0.1);
  EXPECT_LE(move.plan.arc_lengths.back(), 0.2 + 1e-5);

  // Robot 2 past 2.0: the zone no longer binds, nothing to wait for; flat out from rest
  // and at rest again at step 4 (speeds .1 .2 .1 0) it gets to u = .4.
  l.rq.zones = &zones;
  l.plans.at(2).start_u = 2.0;
  const PlanOutcome free = solver.solve(l.rq);
  EXPECT_NE(free.plan.solve_path, SolvePath::kWaiting);
  EXPECT_GE(free.stats.nlp_solves, 1);
  EXPECT_NEAR(free.plan.arc_lengths.back(), 0.4, 1e-3);
}

// ---- two-sided links -------------------------------------------------------------------------

namespace {

// Robot 1 on y = 2, robot 2 on y = 3, robot 3 on y = 1, each from x = .5 to 5.5, all
// 0.3 m/s, a = +-.1; eta_d 1.5 (planned to 1.4999), n_conn 1, H 10, order 1, 2, 3.
const char* const kThreeLanes = R"(
name: three_lanes
arena: {width: 6.0, height: 4.0}
limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 1.5, n_conn: 1, order: [1, 2, 3]}
robots:
  - {id: 1, tag: {id: 0}, waypoints: [[0.5, 2.0], [5.5, 2.0]]}
  - {id: 2, tag: {id: 1}, waypoints: [[0.5, 3.0], [5.5, 3.0]]}
  - {id: 3, tag: {id: 2}, waypoints: [[0.5, 1.0], [5.5, 1.0]]}
)";

// Robot 1's plan at step 0, first in the order, with robot 3 already driving off flat out
// (its plan of step -1: speeds .1 .2 .3 .3 .3 .3 .3 .2 .1 0, counting on nobody) and
// robots 1 and 2 at rest at their starts without a plan.
// `freeze_two`: robot 2's pose is stale (setFrozen), not merely without a plan.
RobotPlan firstRobotsPlan(const PlannerOptions& options, std::map<int, RobotPlan>* in_force,
                          bool freeze_two = false) {
  const scenario::Scenario sc = scenario::parseScenario(kThreeLanes, "three_lanes");
  SequentialPlanner planner(sc, options);
  planner.setFrozen(2, freeze_two);
  RobotPlan three;
  three.robot_id = 3;
  three.step = -1;
  three.speeds = {0.1, 0.2, 0.3, 0.3, 0.3, 0.3, 0.3, 0.2, 0.1, 0.0};
  three.links.assign(10, {});
  three.fallback = false;
  three.solve_path = SolvePath::kFixedLinks;
  plan::integrate(sc.robot(3).path, &three);
  planner.recordPlan(three);
  const std::map<int, RobotState> start = {{1, {}}, {2, {}}, {3, {0.05, 0.1}}};
  *in_force = planner.shiftedPlans(0, start);
  return planner.planRobot(1, 0, start.at(1), {}, *in_force).plan;
}

double largestDistanceTo(const RobotPlan& plan, const Eigen::Vector2d& q) {
  double d = 0.0;
  for (const Eigen::Vector2d& p : plan.points) d = std::max(d, (p - q).norm());
  return d;
}

}  // namespace

// Robot 2, at rest without a plan, gets its links before the round: robot 1 (1 m, at rest)
// is the only robot in its range at every step (robot 3 is >= 2 m away), so its plan in
// force counts on robot 1. Robot 1 solves first: no new plan before it counts on it, yet
// it is held within the planned range of robot 2 — |x - .5| <= sqrt(1.4999^2 - 1) =
// 1.1179 m, u <= 1.1179 at every step, where flat out it could cover 2.1 m. Under the old
// one-sided rule (nothing binds the plans in force: keep_relied_links off does that for
// the first robot) it counts on robot 3 driving along and leaves robot 2 out of range.
TEST(TwoSidedLinks, AnEarlierRobotKeepsTheLinkALaterPlanInForceCountsOn) {
  std::map<int, RobotPlan> in_force;
  const RobotPlan bound = firstRobotsPlan(deterministic(), &in_force);
  EXPECT_EQ(in_force.at(2).links, Links(10, std::vector<int>{1}));
  EXPECT_FALSE(bound.fallback);
  const double reach = std::sqrt(1.4999 * 1.4999 - 1.0);
  for (int k = 0; k < bound.horizon(); ++k) {
    EXPECT_LE(bound.arc_lengths[k], reach + 1e-6) << "step " << k + 1;
    EXPECT_LE((bound.points[k] - Eigen::Vector2d(0.5, 3.0)).norm(), 1.5) << "step " << k + 1;
  }
  EXPECT_GT(bound.arc_lengths.back(), 1.0);  // it goes as far as the link lets it

  PlannerOptions one_sided = deterministic();
  one_sided.keep_relied_links = false;
  const RobotPlan unbound = firstRobotsPlan(one_sided, &in_force);
  EXPECT_GT(largestDistanceTo(unbound, {0.5, 3.0}), 1.5);
}

// The same with robot 2 frozen (its pose stale): held at rest where last seen, its links
// chosen before the round as for a robot without a plan — robot 1 — and robot 1 is held
// within range of it just the same.
TEST(TwoSidedLinks, AFrozenRobotsPlanInForceBindsToo) {
  std::map<int, RobotPlan> in_force;
  const RobotPlan bound = firstRobotsPlan(deterministic(), &in_force, true);
  EXPECT_EQ(in_force.at(2).solve_path, SolvePath::kFrozen);
  EXPECT_EQ(in_force.at(2).links, Links(10, std::vector<int>{1}));
  for (int k = 0; k < bound.horizon(); ++k)
    EXPECT_LE((bound.points[k] - Eigen::Vector2d(0.5, 3.0)).norm(), 1.5) << "step " << k + 1;
  EXPECT_GT(bound.arc_lengths.back(), 1.0);
}

// Fixed after 3bbbf12 (it failed there): a robot without a plan that starts
// moving (robot 3 at 0.2 m/s) brakes to rest in its plan in force (plan::restingPlan: u =
// .05 .1 .1 ... at a_min = -.1), yet that plan is labelled kAtGoal, so holdsStill counts it
// as holding still — others' declared and holding links prefer it as a partner that
// stays put, and its plan message says "at goal" far from the goal. The robot at rest
// (robot 1) does stay put.
TEST(TwoSidedLinks, ABrakingRobotWithoutAPlanDoesNotHoldStill) {
  const scenario::Scenario sc = scenario::parseScenario(kThreeLanes, "three_lanes");
  SequentialPlanner planner(sc, deterministic());
  const std::map<int, RobotPlan> in_force =
      planner.shiftedPlans(0, {{1, {}}, {2, {}}, {3, {0.0, 0.2}}});
  const RobotPlan& braking = in_force.at(3);
  EXPECT_NEAR(braking.arc_lengths[0], 0.15, 1e-12);  // (.2 + .1) / 2
  EXPECT_NEAR(braking.arc_lengths[1], 0.2, 1e-12);   // + (.1 + 0) / 2
  EXPECT_TRUE(holdsStill(in_force.at(1)));
  EXPECT_FALSE(holdsStill(braking)) << plan::toString(braking.solve_path);
}

// ---- right of way from the goal rule ---------------------------------------------------------

namespace {

// Robot 1 (first in right of way, 0.3 m/s) comes down x = 2.5 from y = 3.1 to its goal at
// (2.5, 1.1) (2 m), .1 m from robot 2's lane y = 1 (x .5 to 4.5, 0.1 m/s). Enforced distance
// sqrt(.3^2 + (.5 (.3 + .1) 1)^2) + 1e-4 = .36066 m.
const char* const kGoalOnTheLane = R"(
name: goal_on_the_lane
arena: {width: 5.0, height: 3.5}
limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 3.0, n_conn: 0, order: [1, 2],
          safety_subsamples: 1}
robots:
  - {id: 1, tag: {id: 0}, waypoints: [[2.5, 3.1], [2.5, 1.1]]}
  - {id: 2, tag: {id: 1}, limits: {s_max: 0.1}, waypoints: [[0.5, 1.0], [4.5, 1.0]]}
)";

}  // namespace

// One checked instant per step: D = sqrt((.3 + e)^2 + ((.3 + .1) / 2)^2) + 1e-4 with the
// bow e = (sqrt(.3^2 + .1^2) + sqrt(.1^2 + .1^2)) / 8 = .057206 (safety_distance.h), so
// D = .409485. Robot 1 alone reaches its goal in about 9 s; robot 2 needs over 20 s to get
// past x = 2.5 + sqrt(D^2 - .1^2) = 2.8971 (u = 2.3971), where it leaves the enforced
// distance of robot 1's goal. Robot 1 at its goal would block robot 2 for good (blocksAtGoal), so
// it gives way although it comes first: it may not rest where it is within D of robot 2's lane — u
// > 2.1 - D = 1.6905 — until robot 2 has passed, and arrives only after that. FAILS on 3bbbf12:
// robot 1 parks at its goal (RightOfWay.NoRestingGapBeyondAZoneThatReaches- TheGoal); with a 1.9 m
// path it passed, the zone's end then lying 2e-16 m beyond the goal.
TEST(GoalRightOfWay, AHigherPriorityRobotWaitsBeforeAGoalOnTheOthersPath) {
  const scenario::Scenario sc = scenario::parseScenario(kGoalOnTheLane, "goal_on_the_lane");
  const double d =
      scenario::enforcedSafeDistance(sc.planner, sc.robot(1).limits, sc.robot(2).limits);
  const double bow = (std::sqrt(0.1) + std::sqrt(0.02)) / 8.0;
  ASSERT_NEAR(d, std::sqrt(std::pow(0.3 + bow, 2) + 0.04) + 1e-4, 1e-12);
  ASSERT_NEAR(d, 0.409485, 1e-6);
  EXPECT_TRUE(blocksAtGoal(conflictZones(sc.robot(1), sc.robot(2), d), sc.robot(1)));
  EXPECT_FALSE(blocksAtGoal(conflictZones(sc.robot(2), sc.robot(1), d), sc.robot(2)));

  const OfflineRun run = runOffline(sc, deterministic(), 200);
  ASSERT_TRUE(run.finished);
  EXPECT_FALSE(run.unsolvable);
  const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_TRUE(audit.all_arrived);
  EXPECT_EQ(audit.safety_violations, 0);
  ASSERT_EQ(run.robot_ids, (std::vector<int>{1, 2}));
  const std::vector<double>&u1 = run.u[0], &s1 = run.s[0], &u2 = run.u[1];
  // Robot 2's u is its x - .5; robot 1's u is 3.1 - its y.
  const double passed = 2.0 + std::sqrt(d * d - 0.01), zone_from = 2.1 - d;
  bool waited = false;
  for (std::size_t k = 0; k < u1.size(); ++k) {
    if (u2[k] >= passed - 1e-9) break;  // robot 2 has passed
    const bool at_rest = s1[k] <= 1e-6;
    if (at_rest) {
      EXPECT_LE(u1[k], zone_from + 1e-3) << "robot 1 rests in robot 2's way at instant " << k;
    }
    waited = waited || (at_rest && u1[k] > 1.0);
  }
  EXPECT_TRUE(waited) << "robot 1 should wait before its goal";
  const long arrival = std::lround(audit.arrival_time.at(1) / sc.planner.dt);
  EXPECT_GE(u2.at(arrival), passed - 1e-6);
  EXPECT_GT(audit.arrival_time.at(1), 15.0);
}

// ---- stuck detection -------------------------------------------------------------------------

namespace {

// Two parallel lanes 1 m apart (5 m each), no links: nothing holds either robot, so the
// progress the test feeds in is all there is.
const char* const kTwoLanes = R"(
name: two_lanes
arena: {width: 6.0, height: 3.0}
limits: {s_min: 0.0, s_max: 0.3, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.3, eta_d: 1.5, n_conn: 0, order: [1, 2]}
robots:
  - {id: 1, tag: {id: 0}, waypoints: [[0.5, 1.0], [5.5, 1.0]]}
  - {id: 2, tag: {id: 1}, waypoints: [[0.5, 2.0], [5.5, 2.0]]}
)";

}  // namespace

// stuck_steps 3. Robot 1 moves on every round; robot 2 is held at u = 0 from round 0: at
// round 3 (3 rounds without moving on) it is stuck — one detection — and solves first
// (order 2, 1) while it stays stuck, without further detections; a creep of .5 mm (less
// than the 1 mm that counts as moving on) changes nothing; at round 7 it moves 1 cm: one
// resolution, order 1, 2 again. Not deadlocked while robot 1 moves.
TEST(StuckDetection, ARobotHeldForStuckStepsIsDetectedOnceAndResolvedWhenItMovesOn) {
  const scenario::Scenario sc = scenario::parseScenario(kTwoLanes, "two_lanes");
  PlannerOptions options = deterministic();
  options.stuck_steps = 3;
  SequentialPlanner planner(sc, options);
  const std::vector<double> u2 = {0, 0, 0, 0, 0, 0, 0.0005, 0.01};
  const std::vector<int> detected = {0, 0, 0, 1, 0, 0, 0, 0}, resolved = {0, 0, 0, 0, 0, 0, 0, 1};
  for (long step = 0; step < 8; ++step) {
    const std::map<int, RobotState> state = {{1, {0.1 * step, 0.0}}, {2, {u2[step], 0.0}}};
    const RoundReport report = planner.plan(step, state);
    EXPECT_EQ(report.deadlocks_detected, detected[step]) << "round " << step;
    EXPECT_EQ(report.deadlocks_resolved, resolved[step]) << "round " << step;
    const bool stuck = step >= 3 && step < 7;
    EXPECT_EQ(report.order, stuck ? (std::vector<int>{2, 1}) : (std::vector<int>{1, 2}))
        << "round " << step;
    const std::vector<StuckRobot> now = planner.stuckRobots();
    ASSERT_EQ(now.size(), stuck ? 1u : 0u) << "round " << step;
    if (stuck) {
      EXPECT_EQ(now[0].robot, 2);
      EXPECT_EQ(now[0].since_step, 0);
    }
    EXPECT_FALSE(planner.deadlocked(state)) << "round " << step;
  }
}

// deadlocked(): every robot not at its goal is stuck. Both held from round 0: at round 3
// both are stuck (two detections) — deadlocked. Then robot 1 at its goal (u = 5, at rest)
// and robot 2 still held: still deadlocked (robot 1 does not count); both at their goals:
// not deadlocked, robot 2 resolved.
TEST(StuckDetection, DeadlockedOnlyWhenEveryRobotNotAtItsGoalIsStuck) {
  const scenario::Scenario sc = scenario::parseScenario(kTwoLanes, "two_lanes");
  PlannerOptions options = deterministic();
  options.stuck_steps = 3;
  SequentialPlanner planner(sc, options);
  const std::map<int, RobotState> held = {{1, {}}, {2, {}}};
  for (long step = 0; step < 3; ++step) {
    EXPECT_EQ(planner.plan(step, held).deadlocks_detected, 0);
    EXPECT_FALSE(planner.deadlocked(held)) << "round " << step;
  }
  EXPECT_EQ(planner.plan(3, held).deadlocks_detected, 2);
  EXPECT_TRUE(planner.deadlocked(held));
  const std::map<int, RobotState> one_arrived = {{1, {5.0, 0.0}}, {2, {}}};
  const RoundReport arrived = planner.plan(4, one_arrived);
  EXPECT_EQ(arrived.deadlocks_resolved, 1);  // robot 1, at its goal
  EXPECT_TRUE(planner.deadlocked(one_arrived));
  const std::map<int, RobotState> both = {{1, {5.0, 0.0}}, {2, {5.0, 0.0}}};
  EXPECT_EQ(planner.plan(5, both).deadlocks_resolved, 1);
  EXPECT_FALSE(planner.deadlocked(both));
  EXPECT_TRUE(planner.stuckRobots().empty());
}

// What holds a stuck robot is named, its own n_conn included. n_conn 1, eta_d 1.5: robot 2
// held at u = 0 (x .5, y 2), robot 1 at u = 1.1 (x 1.6, y 1), 1.487 m from it. A step on
// (s_max .3 m/s, dt 1 s) robot 1 would be at u = 1.4 (x 1.9), 1.72 m from robot 2 (at most
// x .55 after its first step): none of the others within range, so it names that.
TEST(StuckDetection, AStuckRobotThatWouldLeaveEveryoneSRangeSaysSo) {
  std::string text = kTwoLanes;
  text.replace(text.find("n_conn: 0"), 9, "n_conn: 1");
  const scenario::Scenario sc = scenario::parseScenario(text, "two_lanes_linked");
  PlannerOptions options = deterministic();
  options.stuck_steps = 3;
  SequentialPlanner planner(sc, options);
  const std::map<int, RobotState> held = {{1, {1.1, 0.0}}, {2, {0.0, 0.0}}};
  for (long step = 0; step < 4; ++step) planner.plan(step, held);
  const std::vector<StuckRobot> stuck = planner.stuckRobots();
  const auto one =
      std::find_if(stuck.begin(), stuck.end(), [](const StuckRobot& r) { return r.robot == 1; });
  ASSERT_NE(one, stuck.end());
  EXPECT_NE(std::find(one->waits.begin(), one->waits.end(),
                      "needs 1 robots in range: a step on, at u = 1.40 m, only 0 of the others "
                      "stand within 1.50 m"),
            one->waits.end());
}

// ---- the round planner chosen by name -----------------------------------------------------

TEST(RoundKinds, EveryNameRoundTripsAndAnUnknownOneIsRefused) {
  for (const std::string& name : roundKindNames()) {
    const auto kind = roundKindNamed(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_EQ(roundKindName(*kind), name);
  }
  EXPECT_EQ(roundKindName(PlannerOptions().round), "sequential");  // the default
  EXPECT_FALSE(roundKindNamed("chain").has_value());
  EXPECT_FALSE(roundKindNamed("Sequential").has_value());  // names are exact
  EXPECT_EQ(expectedRoundKinds().rfind("expected sequential", 0), 0u) << expectedRoundKinds();
}

TEST(RoundKinds, TheFactoryMakesTheSequentialRoundThatRunOfflineUses) {
  const scenario::Scenario sc = scenario::parseScenario(kTwoLanes, "two_lanes");
  PlannerOptions options = deterministic();
  options.round = RoundKind::kSequential;
  const std::unique_ptr<RoundPlanner> made = makeRoundPlanner(sc, options);
  ASSERT_NE(dynamic_cast<SequentialPlanner*>(made.get()), nullptr);
  // Through the interface, the same plans as the class itself makes.
  SequentialPlanner direct(sc, options);
  std::map<int, RobotState> start;
  for (const scenario::Robot& r : sc.robots) start[r.id] = {0.0, 0.0};
  made->plan(0, start);
  direct.plan(0, start);
  for (const scenario::Robot& r : sc.robots) {
    EXPECT_EQ(made->plan(r.id).speeds, direct.plan(r.id).speeds) << "robot " << r.id;
  }
}

// ---- decision-order policies ---------------------------------------------------------------

// Three 5 m lanes, right of way 2, 3, 1 (the file's list order is irrelevant to a policy:
// `ids` is the right of way). Robot 1 at u = 1 (4 m to go at 0.3 m/s: 13.3 s), robot 2 at
// u = 3 (2 m at 0.3: 6.7 s), robot 3 at u = 2 (3 m to go at 0.1 m/s: 30 s).
//   distance_to_go: 1 (4 m), 3 (3 m), 2 (2 m)
//   least_slack:    3 (30 s), 1 (13.3 s), 2 (6.7 s)
//   given:          the right of way, 2 3 1
TEST(OrderPolicies, EachPolicyOrdersTheRobotsByItsOwnKey) {
  std::string text = kThreeLanes;
  text.replace(text.find("order: [1, 2, 3]"), 16, "order: [2, 3, 1]");
  text.replace(text.find("waypoints: [[0.5, 1.0], [5.5, 1.0]]}"), 36,
               "waypoints: [[0.5, 1.0], [5.5, 1.0]], limits: {s_max: 0.1}}");
  scenario::Scenario sc = scenario::parseScenario(text, "three_lanes");
  const std::map<int, RobotState> start = {{1, {1.0, 0.0}}, {2, {3.0, 0.0}}, {3, {2.0, 0.0}}};
  const auto order_with = [&](scenario::OrderPolicy policy) {
    sc.planner.order.policy = policy;
    return SequentialPlanner(sc, deterministic()).decisionOrder(0, start);
  };
  EXPECT_EQ(order_with(scenario::OrderPolicy::kGiven), (std::vector<int>{2, 3, 1}));
  EXPECT_EQ(order_with(scenario::OrderPolicy::kDistanceToGo), (std::vector<int>{1, 3, 2}));
  EXPECT_EQ(order_with(scenario::OrderPolicy::kLeastSlack), (std::vector<int>{3, 1, 2}));
  // Without fallbacks, reorder_after_fallback is the given order; random is a permutation.
  EXPECT_EQ(order_with(scenario::OrderPolicy::kReorderAfterFallback), (std::vector<int>{2, 3, 1}));
  std::vector<int> shuffled = order_with(scenario::OrderPolicy::kRandom);
  std::sort(shuffled.begin(), shuffled.end());
  EXPECT_EQ(shuffled, (std::vector<int>{1, 2, 3}));
}

// reorder_after_fallback: a robot whose latest plan is a fallback solves first next round.
TEST(OrderPolicies, ARobotThatFellBackSolvesFirstNextRound) {
  scenario::Scenario sc = scenario::parseScenario(kThreeLanes, "three_lanes");
  sc.planner.order.policy = scenario::OrderPolicy::kReorderAfterFallback;
  SequentialPlanner planner(sc, deterministic());
  const std::map<int, RobotState> start = {{1, {0.0, 0.0}}, {2, {0.0, 0.0}}, {3, {0.0, 0.0}}};
  RobotPlan fallen = plan::restingPlan(sc.robot(3).path, 3, 0, 1.0, 10, 0.0, 0.0, -0.1);
  fallen.fallback = true;
  fallen.solve_path = SolvePath::kFallback;
  planner.recordPlan(fallen);
  EXPECT_EQ(planner.decisionOrder(1, start), (std::vector<int>{3, 1, 2}));
}

// A policy name in the file, and the refusal of a name that is none.
TEST(OrderPolicies, TheScenarioFileNamesAPolicyOrRefusesAnUnknownOne) {
  std::string text = kThreeLanes;
  text.replace(text.find("order: [1, 2, 3]"), 16, "order: least_slack");
  const scenario::Scenario sc = scenario::parseScenario(text, "three_lanes");
  EXPECT_EQ(sc.planner.order.policy, scenario::OrderPolicy::kLeastSlack);
  EXPECT_EQ(sc.planner.order.ids, (std::vector<int>{1, 2, 3}));  // right of way: as listed
  // Without `order:`, the measured default (README "Decision order"): random.
  std::string without = kThreeLanes;
  without.replace(without.find(", order: [1, 2, 3]"), 18, "");
  EXPECT_EQ(scenario::parseScenario(without, "three_lanes").planner.order.policy,
            scenario::OrderPolicy::kRandom);
  text.replace(text.find("order: least_slack"), 18, "order: fastest");
  try {
    scenario::parseScenario(text, "three_lanes");
    FAIL() << "an unknown policy was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.order: expected a list of robot ids or a policy "
                                         "(given, random, distance_to_go, least_slack, "
                                         "reorder_after_fallback), got 'fastest'"),
              std::string::npos)
        << e.what();
  }
}
