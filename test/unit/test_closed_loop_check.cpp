// The closed-loop check (eval/closed_loop_check.h) on run reports made by hand, whose
// verdicts follow from the figures in the comments: arrivals (loops need none), pairs
// closer than d_safe - tolerance, connectivity shortfalls, a report without an audit.
#include <gtest/gtest.h>

#include "mvpc_testbed/eval/closed_loop_check.h"

using mvpc::eval::checkClosedLoop;
using mvpc::eval::checkJson;
using mvpc::eval::checkLine;
using mvpc::eval::ClosedLoopCheck;
using mvpc::eval::RobotReport;
using mvpc::eval::RunReport;
using mvpc::scenario::Robot;
using mvpc::scenario::Scenario;

namespace {

// Robots 1 and 2 drive to goals, robot 3 runs a loop; d_safe 0.4 m, n_conn 1.
Scenario threeRobots() {
  Scenario sc;
  sc.planner.d_safe = 0.4;
  sc.planner.n_conn = 1;
  sc.planner.eta_d = 2.0;
  for (int id : {1, 2, 3}) {
    Robot r;
    r.id = id;
    r.loop = id == 3;
    sc.robots.push_back(r);
  }
  return sc;
}

RobotReport robotReport(int id, double arrival, double rms) {
  RobotReport r;
  r.robot_id = id;
  r.arrival = arrival;
  r.position.samples = 100;
  r.position.rms = rms;
  return r;
}

// Every robot with a goal arrived; pair distances at two samples, all >= 0.42 m; no
// connectivity shortfall over 30 step instants.
RunReport cleanRun() {
  RunReport report;
  report.robots = {robotReport(1, 30.0, 0.010), robotReport(2, 32.5, 0.020),
                   robotReport(3, -1.0, 0.015)};
  report.audit.audited = true;
  report.audit.measured.min_pair_distance = 0.42;
  report.audit.measured.step_instants = 30;
  report.audit.pair_distances.pairs = {{1, 2}, {1, 3}, {2, 3}};
  report.audit.pair_distances.t = {0.0, 0.02};
  report.audit.pair_distances.distance = {{0.50, 0.42, 1.00}, {0.45, 0.43, 0.90}};
  return report;
}

}  // namespace

TEST(ClosedLoopCheck, ACleanRunPassesAndTheLoopNeedsNoArrival) {
  const Scenario sc = threeRobots();
  const ClosedLoopCheck check = checkClosedLoop(sc, cleanRun(), 0.0);
  EXPECT_TRUE(check.passed());
  EXPECT_EQ(check.robots_with_goal, 2);  // robot 3 is a loop
  EXPECT_EQ(check.arrived(), 2);
  EXPECT_TRUE(check.unsafe_pairs.empty());
  EXPECT_DOUBLE_EQ(check.min_pair_distance, 0.42);
  EXPECT_EQ(check.step_instants, 30);
  EXPECT_DOUBLE_EQ(check.worst_position_rmse, 0.020);
  EXPECT_EQ(check.worst_rmse_robot, 2);
  EXPECT_EQ(checkLine(sc, check).rfind("PASS  arrived 2/2  safety 0 pair(s)", 0), 0u)
      << checkLine(sc, check);
  EXPECT_TRUE(checkJson(check)["passed"].get<bool>());
}

// Robot 2 never arrived; pair 2-3 came to 0.36 m and pair 1-3 to 0.38 m: with a 3 cm
// tolerance only 2-3 is below d_safe - tolerance = 0.37 m, with none both are.
TEST(ClosedLoopCheck, NamesTheRobotThatDidNotArriveAndThePairsTooClose) {
  const Scenario sc = threeRobots();
  RunReport report = cleanRun();
  report.robots[1].arrival = -1.0;
  report.audit.measured.min_pair_distance = 0.36;
  report.audit.pair_distances.distance = {{0.50, 0.39, 1.00}, {0.45, 0.38, 0.36}};
  const ClosedLoopCheck tolerant = checkClosedLoop(sc, report, 0.03);
  EXPECT_FALSE(tolerant.passed());
  EXPECT_EQ(tolerant.not_arrived, std::vector<int>{2});
  EXPECT_EQ(tolerant.arrived(), 1);
  EXPECT_EQ(tolerant.unsafe_pairs, (std::vector<std::pair<int, int>>{{2, 3}}));
  const std::string line = checkLine(sc, tolerant);
  EXPECT_EQ(line.rfind("FAIL  arrived 1/2 (not: 2)", 0), 0u) << line;
  EXPECT_NE(line.find("safety 1 pair(s) < d_safe 0.400 - 0.030 m (min 0.3600 m) [2-3]"),
            std::string::npos)
      << line;
  const ClosedLoopCheck strict = checkClosedLoop(sc, report, 0.0);
  EXPECT_EQ(strict.unsafe_pairs, (std::vector<std::pair<int, int>>{{1, 3}, {2, 3}}));
  EXPECT_EQ(checkJson(strict)["unsafe_pairs"].size(), 2u);
}

// Exactly d_safe - tolerance is not a violation; a connectivity shortfall alone fails.
TEST(ClosedLoopCheck, AShortfallFailsAndTheSafetyLimitItselfHolds) {
  const Scenario sc = threeRobots();
  RunReport report = cleanRun();
  report.audit.pair_distances.distance = {{0.50, 0.375, 1.00}};
  EXPECT_TRUE(checkClosedLoop(sc, report, 0.025).passed());
  report.audit.measured.connectivity_violations = 2;
  const ClosedLoopCheck check = checkClosedLoop(sc, report, 0.025);
  EXPECT_FALSE(check.passed());
  EXPECT_TRUE(check.unsafe_pairs.empty());
  EXPECT_NE(checkLine(sc, check).find("connectivity 2 shortfall(s) / 30 step instants (n_conn 1)"),
            std::string::npos);
}

// Without an audit (no common ground truth) nothing is shown, so the run fails.
TEST(ClosedLoopCheck, ARunWithoutAnAuditFails) {
  const Scenario sc = threeRobots();
  RunReport report = cleanRun();
  report.audit = {};
  const ClosedLoopCheck check = checkClosedLoop(sc, report, 0.0);
  EXPECT_FALSE(check.passed());
  EXPECT_FALSE(check.audited);
  EXPECT_NE(checkLine(sc, check).find("no constraint audit"), std::string::npos);
  EXPECT_FALSE(checkJson(check).contains("min_pair_distance"));
}
