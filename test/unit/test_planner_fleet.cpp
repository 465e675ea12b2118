// The planner's robot set changes between rounds: a robot that joins plans exactly as if
// it had been in the scenario from the start (last in right of way and order), and once a
// robot leaves the others plan as if it had never been there. Reference: planners built
// from the corresponding scenarios, in deterministic mode so that runs compare exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

namespace {

using namespace mvpc;

const std::string kSource = MVPC_SOURCE_DIR;

planner::PlannerOptions deterministic() {
  planner::PlannerOptions options;
  options.deterministic = true;
  return options;
}

// `sc` without robot `id` (and without it in the decision order).
scenario::Scenario without(scenario::Scenario sc, int id) {
  sc.robots.erase(std::remove_if(sc.robots.begin(), sc.robots.end(),
                                 [id](const scenario::Robot& r) { return r.id == id; }),
                  sc.robots.end());
  std::vector<int>& order = sc.planner.order.ids;
  order.erase(std::remove(order.begin(), order.end(), id), order.end());
  return sc;
}

// Plans `steps` rounds from rest at every robot's start, each robot executing its first
// planned step exactly; the plans of every round.
std::vector<std::map<int, plan::RobotPlan>> run(planner::SequentialPlanner* planner,
                                                const std::vector<int>& ids, long from, long steps,
                                                std::map<int, plan::RobotState>* state) {
  std::vector<std::map<int, plan::RobotPlan>> rounds;
  for (int id : ids) state->emplace(id, plan::RobotState{});
  for (long step = from; step < from + steps; ++step) {
    planner->plan(step, *state);
    rounds.push_back(planner->plans());
    for (int id : ids) {
      const plan::RobotPlan& p = planner->plan(id);
      (*state)[id] = {p.arc_lengths.front(), p.speeds.front()};
    }
  }
  return rounds;
}

void expectSamePlans(const plan::RobotPlan& a, const plan::RobotPlan& b, const std::string& what) {
  EXPECT_EQ(a.speeds, b.speeds) << what;
  EXPECT_EQ(a.arc_lengths, b.arc_lengths) << what;
  EXPECT_EQ(a.links, b.links) << what;
  EXPECT_EQ(a.fallback, b.fallback) << what;
}

TEST(PlannerFleet, ARobotThatJoinsPlansAsIfItHadBeenThereFromTheStart) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  ASSERT_EQ(sc.planner.order.ids, (std::vector<int>{1, 2}));
  planner::SequentialPlanner whole(sc, deterministic());
  planner::SequentialPlanner growing(without(sc, 2), deterministic());
  EXPECT_FALSE(growing.hasRobot(2));
  growing.addRobot(sc.robot(2));
  EXPECT_EQ(growing.robotIds(), (std::vector<int>{1, 2}));
  const std::map<int, plan::RobotState> at_start = {{1, {0.0, 0.0}}, {2, {0.0, 0.0}}};
  EXPECT_EQ(growing.decisionOrder(0, at_start), whole.decisionOrder(0, at_start));
  std::map<int, plan::RobotState> s1, s2;
  const auto expected = run(&whole, {1, 2}, 0, 12, &s1);
  const auto actual = run(&growing, {1, 2}, 0, 12, &s2);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    for (int id : {1, 2})
      expectSamePlans(actual[k].at(id), expected[k].at(id),
                      "round " + std::to_string(k) + " robot " + std::to_string(id));
  }
}

TEST(PlannerFleet, OnceARobotLeavesTheOthersPlanAsIfItHadNeverBeenThere) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  planner::SequentialPlanner shrinking(sc, deterministic());
  std::map<int, plan::RobotState> state;
  run(&shrinking, {1, 2}, 0, 3, &state);
  shrinking.removeRobot(2);
  EXPECT_FALSE(shrinking.hasRobot(2));
  EXPECT_EQ(shrinking.plans().count(2), 0u);
  EXPECT_EQ(shrinking.decisionOrder(3, state), (std::vector<int>{1}));
  // The reference: robot 1 alone from the same state and its same previous plan.
  planner::SequentialPlanner alone(without(sc, 2), deterministic());
  alone.recordPlan(shrinking.plan(1));
  std::map<int, plan::RobotState> alone_state = {{1, state.at(1)}};
  std::map<int, plan::RobotState> left_state = {{1, state.at(1)}};
  const auto expected = run(&alone, {1}, 3, 8, &alone_state);
  const auto actual = run(&shrinking, {1}, 3, 8, &left_state);
  for (std::size_t k = 0; k < expected.size(); ++k)
    expectSamePlans(actual[k].at(1), expected[k].at(1), "round " + std::to_string(3 + k));
}

// Robots held by the emergency stop have not followed their plans: once those are
// forgotten, each robot is seen — by the others and as its own fallback — at rest where it
// stands, not where its shifted plan would have it.
TEST(PlannerFleet, ForgottenPlansLeaveEveryRobotAtRestWhereItStands) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  planner::SequentialPlanner planner(sc, deterministic());
  std::map<int, plan::RobotState> state;
  run(&planner, {1, 2}, 0, 4, &state);
  ASSERT_GT(planner.plan(1).speeds.front(), 0.0);  // moving: its shifted plan goes on
  // Held since: at rest where they were measured (not where the plans would have them).
  std::map<int, plan::RobotState> held = {{1, {state.at(1).u, 0.0}}, {2, {state.at(2).u, 0.0}}};
  plan::RobotPlan for_step_4 = planner.plan(2);
  for_step_4.step = 4;  // another node's plan for step 4, arrived first
  planner.recordPlan(for_step_4);
  planner.forgetPlansBefore(4);
  EXPECT_EQ(planner.plans().count(1), 0u);
  ASSERT_EQ(planner.plans().count(2), 1u);  // the step-4 plan stays
  const std::map<int, plan::RobotPlan> seen = planner.shiftedPlans(4, held);
  const plan::RobotPlan& one = seen.at(1);
  EXPECT_EQ(one.start_u, held.at(1).u);
  EXPECT_EQ(one.start_s, 0.0);
  for (int k = 0; k < one.horizon(); ++k) {
    EXPECT_EQ(one.speeds[k], 0.0) << "step " << k + 1;
    EXPECT_EQ(one.arc_lengths[k], held.at(1).u) << "step " << k + 1;
  }
}

TEST(PlannerFleetDeathTest, AnIdTwiceOrOneThatIsNotThereStops) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  planner::SequentialPlanner planner(sc, deterministic());
  EXPECT_DEATH(planner.addRobot(sc.robot(1)), "check failed: .*robot 1 already plans");
  EXPECT_DEATH(planner.removeRobot(9), "check failed: .*no robot 9");
}

}  // namespace
