// Whole scenarios through planner::runOffline in the deterministic mode (test/data/*.yaml,
// whose header comments say what each tests and why it is hard): two the resting-gap rule
// of priority alone could not finish (goals on each other's paths; a cyclic wait of
// three), one stuck for good under right of way although its diagram is passable, and
// late_braking.yaml, which the loader must keep accepting. Checked from the executed
// motion by eval::audit, never from the planner's own constraint values.
// GoalsOnEachOthersPathsComplete and ACyclicWaitOfThreeCompletes FAIL on 3bbbf12: robot 1
// parks at its goal in robot 2's way (RightOfWay.NoRestingGapBeyondAZoneThatReachesTheGoal
// in test_planner_parts is the bug on its own).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/safety_distance.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

const std::string kSource = MVPC_SOURCE_DIR;

planner::PlannerOptions deterministic() {
  planner::PlannerOptions options;
  options.deterministic = true;
  return options;
}

struct Finished {
  planner::OfflineRun run;
  eval::AuditResult audit;
  int detected = 0, resolved = 0;
};

// Loads (and checks the diagrams of) `file`, runs it, audits it, and expects it done:
// every robot at its goal, no violation of safety, connectivity or the robots' limits.
Finished runToTheEnd(const scenario::Scenario& sc, long max_steps) {
  Finished f;
  f.run = planner::runOffline(sc, deterministic(), max_steps);
  f.audit = eval::audit(sc, eval::executedTrajectories(f.run));
  for (const planner::RoundReport& round : f.run.rounds) {
    f.detected += round.deadlocks_detected;
    f.resolved += round.deadlocks_resolved;
  }
  std::string stuck;
  for (const planner::StuckRobot& r : f.run.deadlock) {
    stuck += " robot " + std::to_string(r.robot) + ":";
    for (const std::string& w : r.waits) stuck += " " + w + ";";
  }
  EXPECT_TRUE(f.run.finished) << sc.name << " not complete after " << f.run.steps << " steps"
                              << stuck;
  EXPECT_FALSE(f.run.unsolvable) << sc.name << stuck;
  EXPECT_TRUE(f.audit.all_arrived) << sc.name;
  EXPECT_EQ(f.audit.safety_violations, 0) << sc.name;
  EXPECT_EQ(f.audit.connectivity_violations, 0) << sc.name;
  EXPECT_EQ(f.audit.speed_violations, 0) << sc.name;
  EXPECT_EQ(f.audit.acceleration_violations, 0) << sc.name;
  EXPECT_EQ(f.audit.turn_rate_violations, 0) << sc.name;
  EXPECT_EQ(f.audit.goal_overrun_violations, 0) << sc.name;
  EXPECT_LE(f.resolved, f.detected) << sc.name;
  return f;
}

scenario::Scenario load(const std::string& file) {
  const scenario::Scenario sc = scenario::loadScenario(kSource + file);
  scenario::requireCoordination(sc);  // throws, naming the pair, if the loader would refuse
  return sc;
}

// The first instant at which `robot`, executing `u`, is past every point of its path
// within `distance` of `point` (-1: never).
long passedAt(const scenario::Robot& robot, const std::vector<double>& u,
              const Eigen::Vector2d& point, double distance) {
  double last_near = -1.0;
  for (double a = 0.0; a <= robot.path.length(); a += 0.001) {
    if ((robot.path.position(a) - point).norm() < distance) last_near = a;
  }
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (u[k] > last_near) return static_cast<long>(k);
  }
  return -1;
}

}  // namespace

// test/data/goals_on_paths.yaml: robot 1 (fast, first in right of way) has its goal on
// robot 2's path; under the resting rule of priority alone it would park there before
// slow robot 2 has passed. Done, and robot 1 arrives only once robot 2 has got past every
// point within the enforced distance of robot 1's goal.
TEST(Scenarios, GoalsOnEachOthersPathsComplete) {
  const scenario::Scenario sc = load("/test/data/goals_on_paths.yaml");
  const Finished f = runToTheEnd(sc, 200);
  ASSERT_TRUE(f.audit.all_arrived);
  const double d =
      scenario::enforcedSafeDistance(sc.planner, sc.robot(1).limits, sc.robot(2).limits);
  const long passed = passedAt(sc.robot(2), f.run.u[1], sc.robot(1).path.position(4.0), d);
  ASSERT_GE(passed, 0);
  EXPECT_GE(f.audit.arrival_time.at(1), passed * sc.planner.dt);
}

// test/data/cyclic_wait_three.yaml: each goal on the next robot's path round a triangle.
// Robot 1 waits for slow robot 2 some 28 rounds (header comment), more than stuck_steps:
// at least one detection, and done, so every detection was resolved.
TEST(Scenarios, ACyclicWaitOfThreeCompletes) {
  const scenario::Scenario sc = load("/test/data/cyclic_wait_three.yaml");
  ASSERT_EQ(deterministic().stuck_steps, 20);
  const Finished f = runToTheEnd(sc, 300);
  EXPECT_GE(f.detected, 1);
  EXPECT_EQ(f.resolved, f.detected);
  // Each robot reaches its goal only once the next has passed it.
  for (int i = 1; i <= 3; ++i) {
    const int next = i % 3 + 1;
    const scenario::Robot& r = sc.robot(i);
    const double d = scenario::enforcedSafeDistance(sc.planner, r.limits, sc.robot(next).limits);
    const long passed =
        passedAt(sc.robot(next), f.run.u[next - 1], r.path.position(r.path.length()), d);
    ASSERT_GE(passed, 0) << "robot " << next;
    EXPECT_GE(f.audit.arrival_time.at(i), passed * sc.planner.dt) << "robot " << i;
  }
}

// test/data/mutual_yield.yaml: robot 1 gives way to robot 2 (its goal would block it),
// robot 2 to robot 1 (priority), and robot 2 is too slow to cross its stretch near robot
// 1's path within one plan (header comment), while the pair's diagram is passable. Both
// get stuck; robot 2, stuck giving way by priority to a robot that has not passed, is
// promoted above robot 1 (SequentialPlanner::promote), crosses robot 1's path first, and
// the run completes: every detection resolved, nobody closer than d_safe.
TEST(Scenarios, AMutualYieldIsDetectedAndResolved) {
  const scenario::Scenario sc = load("/test/data/mutual_yield.yaml");
  const planner::OfflineRun run = planner::runOffline(sc, deterministic(), 400);
  EXPECT_TRUE(run.finished);
  EXPECT_FALSE(run.unsolvable);
  int detected = 0, resolved = 0;
  for (const planner::RoundReport& round : run.rounds) {
    detected += round.deadlocks_detected;
    resolved += round.deadlocks_resolved;
  }
  EXPECT_GE(detected, 1);
  EXPECT_EQ(resolved, detected);
  const eval::AuditResult a = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_EQ(a.safety_violations, 0);
  EXPECT_TRUE(a.all_arrived);  // robot 1 did not park on robot 2's lane before it passed
}

// config/scenarios/late_braking.yaml: robot 2's lane passes 0.32 m from robot 1's start,
// inside their enforced distance sqrt(.3^2 + (.5 (.05 + .3))^2) + 1e-4 = .347 m, so robot
// 1 must move off first; the diagram has a way through (robot 1 first), so the loader keeps
// accepting it, and it completes.
TEST(Scenarios, LateBrakingIsAcceptedAndCompletes) {
  const scenario::Scenario sc = load("/config/scenarios/late_braking.yaml");
  EXPECT_NO_THROW(scenario::requireCoordination(sc));
  runToTheEnd(sc, 200);
}
