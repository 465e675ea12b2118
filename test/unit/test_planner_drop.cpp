// A robot that drops out (issue 18 item 2, planner/drop_out.h): the growth of its
// obstacle, the distance the others keep from it, who is left short of n_conn, when a lost
// pose drops a robot, and the planner's round after a drop. Expected values worked by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/drop_out.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

namespace {

using namespace mvpc;
using planner::DropWatch;

const std::string kSource = MVPC_SOURCE_DIR;

TEST(DropGrowth, TopSpeedOverThePoseTimeoutPlusTheBrakingDistance) {
  scenario::Limits limits;  // s_max 0.2 m/s, a_min -0.1 m/s^2
  // 0.2 x 0.5 + 0.2^2 / (2 x 0.1) = 0.1 + 0.2
  EXPECT_NEAR(planner::dropGrowth(limits, 0.5), 0.3, 1e-12);
  limits.s_max = 0.15;
  limits.a_min = -0.3;
  // 0.15 x 0.25 + 0.0225 / 0.6 = 0.0375 + 0.0375
  EXPECT_NEAR(planner::dropGrowth(limits, 0.25), 0.075, 1e-12);
  // No timeout: the braking distance alone.
  EXPECT_NEAR(planner::dropGrowth(limits, 0.0), 0.0375, 1e-12);
}

TEST(DropClearance, ThePairDistanceForTheGrownRadiusAgainstAFixedPoint) {
  scenario::PlannerSettings settings;
  settings.dt = 1.0;
  settings.safety_subsamples = 2;
  settings.d_safe = 0.3;
  const scenario::Limits mine;  // s_max 0.2, a +-0.1, omega_max 1
  // tau 0.5 s; |p''| <= sqrt(0.2^2 + 0.1^2) = 0.2236 for the robot, 0 for the point:
  // bow 0.2236 x 0.25 / 8 = 0.006988; half chord (0.2 + 0) x 0.5 / 2 = 0.05;
  // sqrt((0.3 + 0.3 + 0.006988)^2 + 0.05^2) + 1e-4 = 0.609144.
  EXPECT_NEAR(planner::dropClearance(settings, mine, 0.3), 0.609144, 1e-6);
}

TEST(ShortOfNeighbours, DroppingTheMiddleOfAChainLeavesBothEndsAlone) {
  const std::map<int, Eigen::Vector2d> chain = {{1, {0.0, 0.0}}, {2, {0.7, 0.0}}, {3, {1.4, 0.0}}};
  EXPECT_TRUE(planner::shortOfNeighbours(chain, 1, 0.8).empty());
  std::map<int, Eigen::Vector2d> without_middle = chain;
  without_middle.erase(2);
  EXPECT_EQ(planner::shortOfNeighbours(without_middle, 1, 0.8), (std::vector<int>{1, 3}));
  std::map<int, Eigen::Vector2d> without_end = chain;
  without_end.erase(3);
  EXPECT_TRUE(planner::shortOfNeighbours(without_end, 1, 0.8).empty());
  // n_conn 2: in the whole chain only the middle has two.
  EXPECT_EQ(planner::shortOfNeighbours(chain, 2, 0.8), (std::vector<int>{1, 3}));
  EXPECT_TRUE(planner::shortOfNeighbours(without_middle, 0, 0.8).empty());
}

TEST(DropWatch, APoseLostLongerThanTheTimeoutDropsTheRobotForGood) {
  DropWatch watch(2.0);
  EXPECT_EQ(watch.update(1, 10.0, 9.0), DropWatch::Verdict::kIn);
  EXPECT_EQ(watch.update(1, 11.0, 9.0), DropWatch::Verdict::kIn);  // exactly the timeout
  EXPECT_EQ(watch.update(1, 11.5, 9.0), DropWatch::Verdict::kDrops);
  EXPECT_TRUE(watch.out(1));
  EXPECT_EQ(watch.update(1, 12.0, 9.0), DropWatch::Verdict::kOut);
  // Seen again: said once, and it stays out.
  EXPECT_EQ(watch.update(1, 12.6, 12.5), DropWatch::Verdict::kSeenAgain);
  EXPECT_EQ(watch.update(1, 12.7, 12.6), DropWatch::Verdict::kOut);
  EXPECT_TRUE(watch.out(1));
  // Never seen: not dropped (the run does not start without it).
  EXPECT_EQ(watch.update(2, 100.0, -1.0), DropWatch::Verdict::kIn);
  // Removed by the operator, with a fresh pose.
  watch.remove(3);
  EXPECT_EQ(watch.update(3, 5.0, 5.0), DropWatch::Verdict::kOut);
}

planner::PlannerOptions deterministic() {
  planner::PlannerOptions options;
  options.deterministic = true;
  return options;
}

// Plans `steps` rounds from `state`, each robot executing its first planned step exactly.
void run(planner::SequentialPlanner* planner, long from, long steps,
         std::map<int, plan::RobotState>* state, std::vector<planner::RoundReport>* reports) {
  for (long step = from; step < from + steps; ++step) {
    reports->push_back(planner->plan(step, *state));
    for (int id : planner->robotIds()) {
      const plan::RobotPlan& p = planner->plan(id);
      (*state)[id] = {p.arc_lengths.front(), p.speeds.front()};
    }
  }
}

bool countsOn(const plan::RobotPlan& plan, int id) {
  return std::any_of(plan.links.begin(), plan.links.end(), [id](const std::vector<int>& at) {
    return std::find(at.begin(), at.end(), id) != at.end();
  });
}

class PlannerDrop : public testing::Test {
 protected:
  PlannerDrop()
      : sc(scenario::loadScenario(kSource + "/test/data/drop_four_lanes.yaml")),
        planner(sc, deterministic()) {
    for (const scenario::Robot& r : sc.robots) state[r.id] = {};
    run(&planner, 0, 4, &state, &reports);
  }
  Eigen::Vector2d at(int id) const { return sc.robot(id).path.position(state.at(id).u); }
  scenario::Scenario sc;
  planner::SequentialPlanner planner;
  std::map<int, plan::RobotState> state;
  std::vector<planner::RoundReport> reports;
};

TEST_F(PlannerDrop, TheEndOfTheChainDropsOutAndTheOthersDriveOnWithoutIt) {
  ASSERT_TRUE(countsOn(planner.plan(4), 3));  // the chain 1-2-3-4
  const Eigen::Vector2d last_seen = at(4);
  const planner::RoundPlanner::DropResult drop = planner.dropOut(4, last_seen, 0.5);
  EXPECT_TRUE(drop.dropped);
  EXPECT_TRUE(drop.stranded.empty());
  EXPECT_FALSE(planner.hasRobot(4));
  EXPECT_EQ(planner.robotIds(), (std::vector<int>{1, 2, 3}));
  // Released at once: no plan in force counts on it.
  for (const auto& [id, plan] : planner.plans()) EXPECT_FALSE(countsOn(plan, 4)) << id;
  state.erase(4);
  // The grown radius: d_safe 0.3 + 0.15 x 0.5 + 0.15^2 / 0.2 = 0.4875 m.
  ASSERT_EQ(planner.droppedRobots().size(), 1u);
  EXPECT_NEAR(planner.droppedRobots()[0].growth, 0.1875, 1e-12);
  const double u3 = state.at(3).u;
  run(&planner, 4, 6, &state, &reports);
  for (const auto& [id, plan] : planner.plans()) {
    EXPECT_FALSE(countsOn(plan, 4)) << id;
    EXPECT_FALSE(plan.fallback) << id;
    for (const Eigen::Vector2d& p : plan.points) EXPECT_GE((p - last_seen).norm(), 0.4875) << id;
  }
  EXPECT_GT(state.at(3).u, u3 + 0.5);  // robot 3 drives on, its link now to robot 2
  EXPECT_TRUE(countsOn(planner.plan(3), 2));
  // A plan made elsewhere that still counts on it (distributed: a node that has not seen
  // the drop yet): released when recorded.
  plan::RobotPlan late = planner.plan(3);
  late.links.assign(late.horizon(), {2, 4});
  planner.recordPlan(late);
  EXPECT_FALSE(countsOn(planner.plan(3), 4));
  EXPECT_TRUE(countsOn(planner.plan(3), 2));
}

TEST_F(PlannerDrop, DroppingTheMiddleLeavesTheEndStrandedAtRest) {
  const planner::RoundPlanner::DropResult drop = planner.dropOut(3, at(3), 0.5);
  EXPECT_TRUE(drop.dropped);
  EXPECT_EQ(drop.stranded, (std::vector<int>{4}));  // 1.4 m from robot 2, eta_d 0.8
  EXPECT_TRUE(planner.stranded(4));
  state.erase(3);
  const double s4 = state.at(4).s;
  ASSERT_GT(s4, 0.0);
  // Stranded rounds well past stuck_steps: robot 4 brakes at a_min (-0.1 m/s^2, dt 1 s)
  // and stays; it is neither stuck nor a deadlock; robots 1 and 2 drive on.
  const int rounds = planner.options().stuck_steps + 5;
  run(&planner, 4, rounds, &state, &reports);
  const plan::RobotPlan& held = planner.plan(4);
  EXPECT_EQ(held.solve_path, plan::SolvePath::kStranded);
  for (double s : held.speeds) EXPECT_EQ(s, 0.0);
  EXPECT_EQ(state.at(4).s, 0.0);
  for (const planner::StuckRobot& stuck : planner.stuckRobots()) EXPECT_NE(stuck.robot, 4);
  EXPECT_FALSE(planner.deadlocked(state));
  EXPECT_GT(state.at(1).u, 2.0);
  EXPECT_GT(state.at(2).u, 2.0);
}

TEST_F(PlannerDrop, ARobotWhosePlanInForceEntersTheGrownDiscBrakes) {
  // The operator removes robot 4 reported 0.35 m ahead of robot 3 in its lane (a pose
  // that was wrong, say): robot 3's plan in force runs into the disc (radius 0.4875 m).
  const Eigen::Vector2d ahead = at(3) + Eigen::Vector2d(0.35, 0.0);
  EXPECT_TRUE(planner.dropOut(4, ahead, 0.5).dropped);
  state.erase(4);
  const double s3 = state.at(3).s;
  ASSERT_GT(s3, 0.05);
  run(&planner, 4, 1, &state, &reports);
  EXPECT_EQ(reports.back().braking_for_dropped, (std::vector<int>{3}));
  const plan::RobotPlan& brake = planner.plan(3);
  EXPECT_TRUE(brake.fallback);
  // Braking at a_min from s3: each step 0.1 m/s slower until at rest.
  for (int k = 0; k < brake.horizon(); ++k)
    EXPECT_NEAR(brake.speeds[k], std::max(0.0, s3 - 0.1 * (k + 1)), 1e-9) << k;
}

}  // namespace
