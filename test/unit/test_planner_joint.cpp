// The joint round planner (issue 16 item 2): its NLP over every robot's speeds, checked by
// Ipopt's derivative checker over every joint family and by values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "derivative_check.h"
#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/eval/run_summary.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/joint_problem.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/safety_distance.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using namespace mvpc::planner;
using mvpc::test::expectCleanDerivatives;

namespace {

scenario::Robot makeRobot(int id, std::vector<Eigen::Vector2d> waypoints, double omega_max) {
  scenario::Robot r;
  r.id = id;
  r.limits.omega_max = omega_max;
  r.waypoints = waypoints;
  r.path = path::SplinePath(waypoints, false);
  return r;
}

// Three robots on curved paths that cross near (1.2, 1.2), moving, and a fourth at rest
// near them (fixed: at its goal), two sub-samples per step, n_conn 1.
struct CrossingFixture {
  static constexpr int kHorizon = 6;
  std::vector<scenario::Robot> robots;
  std::vector<TurnRateCap> caps;
  std::vector<JointRobot> joint;
  scenario::PlannerSettings settings;
  PlannerOptions options;

  CrossingFixture() {
    robots.push_back(makeRobot(1, {{0.2, 0.4}, {0.9, 1.0}, {1.6, 1.5}, {2.4, 1.7}}, 0.1));
    robots.push_back(makeRobot(2, {{0.4, 2.2}, {1.1, 1.7}, {1.3, 1.0}, {1.9, 0.6}}, 0.1));
    robots.push_back(makeRobot(3, {{2.4, 0.6}, {1.8, 1.0}, {1.2, 1.3}, {0.3, 1.2}}, 1.0));
    robots.push_back(makeRobot(4, {{2.2, 2.4}, {2.0, 2.0}}, 1.0));
    caps.reserve(robots.size());
    for (const scenario::Robot& r : robots) caps.emplace_back(r.path, r.limits, 1.0);
    settings.horizon = kHorizon;
    settings.safety_subsamples = 2;
    settings.n_conn = 1;
    settings.eta_d = 1.5;
    const double starts[] = {0.3, 0.25, 0.35};
    for (int r = 0; r < 3; ++r) joint.push_back({&robots[r], &caps[r], {starts[r], 0.12}, false});
    joint.push_back({&robots[3], &caps[3], {robots[3].path.length(), 0.0}, true});
  }
  // Speeds inside their bounds (the fixed robot's at 0), not at rest at the end: the
  // checker perturbs every one.
  std::vector<double> speeds() const {
    std::vector<double> x;
    for (int r = 0; r < 3; ++r) {
      for (int k = 1; k <= kHorizon; ++k) x.push_back(0.06 + 0.02 * r + 0.015 * k);
    }
    x.resize(x.size() + kHorizon, 0.0);
    return x;
  }
};

}  // namespace

TEST(JointProblem, TheCurvedRobotsBindTheTurnRateCap) {
  const CrossingFixture f;
  EXPECT_TRUE(f.caps[0].binds());
  EXPECT_TRUE(f.caps[1].binds());
}

TEST(JointDerivatives, LinksFixed) {
  const CrossingFixture f;
  const JointSetup setup(f.joint, f.settings, f.options);
  // Robot 1 linked to 2 at every step, 3 to 4 at steps 1-3: the link rows on the safety
  // rows of those instants, or alone where the pair cannot come within the safety distance.
  Links links(CrossingFixture::kHorizon);
  for (int k = 1; k <= CrossingFixture::kHorizon; ++k) {
    links[k - 1].push_back(setup.pairOf(0, 1));
    if (k <= 3) links[k - 1].push_back(setup.pairOf(2, 3));
  }
  std::unique_ptr<JointProblem> problem = setup.withLinks(links);
  ASSERT_GT(problem->rows(), 0);
  expectCleanDerivatives(IpoptRunner::checkDerivatives(*problem, f.speeds()));
}

TEST(JointDerivatives, BranchAndBoundRoot) {
  const CrossingFixture f;
  const JointSetup setup(f.joint, f.settings, f.options);
  std::vector<Binary> binaries;
  std::vector<LinkCountRow> rows;
  const Links none(CrossingFixture::kHorizon);
  ASSERT_EQ(setup.linkBinaries(none, &binaries, &rows), "");
  ASSERT_FALSE(binaries.empty());
  // Every robot, the fixed one too, counts at every step.
  EXPECT_EQ(rows.size(), 4u * CrossingFixture::kHorizon);
  std::unique_ptr<JointProblem> problem =
      setup.relaxation(none, binaries, rows, Node(binaries.size(), -1));
  std::vector<double> start = f.speeds();
  for (std::size_t b = 0; b < binaries.size(); ++b) start.push_back(0.3 + 0.05 * (b % 7));
  expectCleanDerivatives(IpoptRunner::checkDerivatives(*problem, start));
}

// Two robots on straight parallel lanes .3 m apart, B .5 m ahead: A from (0, 0), B from
// (.5, .3), both at rest, H = 2, one checked instant per step. Speeds A (.1, 0), B (.2, 0):
// u_A = .05, .1 and u_B = .1, .2 (trapezoids), so at step 1 A is at (.05, 0), B at (.6, .3):
// |d|^2 = .55^2 + .09 = .3925; at step 2 (.1, 0) and (.7, .3): .36 + .09 = .45. From rest
// each can cover .05 m by step 1 and .2 m by step 2, so from .5831 m apart they can come
// within D = .4083 m (d_safe .3, dt 1, m 1) only at step 2: one safety row, there. A link
// fixed at step 1 is then a row of its own, below eta^2 = 1.
TEST(JointProblem, PairRowsAreTheSquaredDistanceOfBothVariablePoints) {
  std::vector<scenario::Robot> lanes = {makeRobot(1, {{0.0, 0.0}, {3.0, 0.0}}, 1.0),
                                        makeRobot(2, {{0.5, 0.3}, {3.5, 0.3}}, 1.0)};
  scenario::PlannerSettings settings;
  settings.horizon = 2;
  settings.safety_subsamples = 1;
  settings.n_conn = 1;
  settings.eta_d = 1.0;
  const PlannerOptions options;
  const std::vector<JointRobot> robots = {{&lanes[0], nullptr, {0.0, 0.0}, false},
                                          {&lanes[1], nullptr, {0.0, 0.0}, false}};
  const JointSetup setup(robots, settings, options);
  const double d = scenario::enforcedSafeDistance(settings, lanes[0].limits, lanes[1].limits);
  // sqrt((.3 + e)^2 + .2^2) + 1e-4, bow e = 2 sqrt(.2^2 + .1^2) / 8 = .055902.
  ASSERT_NEAR(d, 0.408347, 1e-6);
  EXPECT_FALSE(setup.withinReach(0, 1, d));
  EXPECT_TRUE(setup.withinReach(0, 2, d));
  std::unique_ptr<JointProblem> problem = setup.withLinks({{0}, {}});
  // Per robot: 2 acceleration rows, goal progress at step 1, u(2) <= U; then the link row
  // (step 1) and the safety row (step 2).
  ASSERT_EQ(problem->rows(), 10);
  ASSERT_EQ(problem->variables(), 4);
  const std::vector<double> x = {0.1, 0.0, 0.2, 0.0};
  std::vector<double> g(10), x_lo(4), x_hi(4), g_lo(10), g_hi(10);
  problem->bounds(x_lo.data(), x_hi.data(), g_lo.data(), g_hi.data());
  problem->setPoint(x.data());
  problem->constraints(g.data());
  EXPECT_NEAR(g[8], 0.3925, 1e-12);
  EXPECT_LE(g_lo[8], -kInfinity);
  EXPECT_NEAR(g_hi[8], 1.0, 1e-12);
  EXPECT_NEAR(g[9], 0.45, 1e-12);
  EXPECT_NEAR(g_lo[9], d * d, 1e-12);
  EXPECT_GE(g_hi[9], kInfinity);
  // The summed distance to goal: A (3 - .05) + (3 - .1), B (3 - .1) + (3 - .2).
  EXPECT_NEAR(problem->objective(), 11.55, 1e-9);
  // B's first step accelerates at .2 m/s^2, a_max .1: its acceleration row, by .1.
  EXPECT_NEAR(problem->maxViolation(x), 0.1, 1e-12);
}

// ---- the joint round in closed form: runOffline with round joint ---------------------------

namespace {

PlannerOptions jointRound() {
  PlannerOptions options;
  options.round = RoundKind::kJoint;
  options.deterministic = true;
  return options;
}

// Two robots on straight 2.83 m diagonals that cross at (1.5, 1.5), both 1.41 m from it:
// flat out (.2 m/s after 2 s) both would be there at 8 s. d_safe .5 m, one link needed
// (eta_d 3 m: always in range).
const char* const kCrossing = R"(
name: joint_crossing
arena: {width: 3.0, height: 3.0}
limits: {s_min: 0.0, s_max: 0.2, a_min: -0.1, a_max: 0.1, omega_max: 1.0}
planner: {dt: 1.0, horizon: 10, d_safe: 0.5, eta_d: 3.0, n_conn: 1, order: [1, 2]}
robots:
  - {id: 1, tag: {id: 10}, waypoints: [[0.5, 0.5], [2.5, 2.5]]}
  - {id: 2, tag: {id: 11}, waypoints: [[2.5, 0.5], [0.5, 2.5]]}
)";

}  // namespace

// Solo, a 2.828 m path takes 2 s up to .2 m/s (.2 m), 2 s down (.2 m) and 12.14 s at .2
// for the rest: arrival at 16.14 s, so 17 s in whole steps. Together one must let the
// other by: the joint plan does, keeping the enforced distance at the checked instants
// and d_safe at every instant (the audit's 10 per step), without driving wide of it.
TEST(JointRound, TwoCrossingRobotsBothPassWithoutAViolation) {
  const scenario::Scenario sc = scenario::parseScenario(kCrossing, "joint_crossing");
  const OfflineRun run = runOffline(sc, jointRound(), 100);
  ASSERT_TRUE(run.finished);
  const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_TRUE(audit.all_arrived);
  EXPECT_EQ(eval::totalViolations(audit), 0)
      << eval::summaryRow(eval::summarizeOfflineRun(sc, run));
  const double d =
      scenario::enforcedSafeDistance(sc.planner, sc.robot(1).limits, sc.robot(2).limits);
  EXPECT_GE(audit.min_pair_distance, sc.planner.d_safe);
  EXPECT_LE(audit.min_pair_distance, d + 0.02);  // the safety distance binds
  // The first to pass is not held back: it arrives as it would alone.
  const double first = std::min(audit.arrival_time.at(1), audit.arrival_time.at(2));
  EXPECT_EQ(first, 17.0);
  for (const RoundReport& round : run.rounds) EXPECT_EQ(round.fallbacks, 0) << round.step;
}

// The shipped five-robot scenario (n_conn 1, curved paths, right-of-way conflicts for the
// sequential round) through the joint round: the same audit, nothing violated.
TEST(JointRound, FiveRobotsPassTheAudit) {
  const scenario::Scenario sc =
      scenario::loadScenario(std::string(MVPC_SOURCE_DIR) + "/config/scenarios/five_robots.yaml");
  const OfflineRun run = runOffline(sc, jointRound(), 200);
  ASSERT_TRUE(run.finished);
  EXPECT_FALSE(run.unsolvable);
  const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_TRUE(audit.all_arrived);
  EXPECT_EQ(eval::totalViolations(audit), 0)
      << eval::summaryRow(eval::summarizeOfflineRun(sc, run));
}

// Nothing solves (no Ipopt iteration allowed): every robot keeps its plan in force — at
// the start, resting where it is, with the links chosen for it — and the robots stay put
// and connected, a fallback each per round.
TEST(JointRound, WhenNothingSolvesEveryRobotKeepsItsPlanInForce) {
  const scenario::Scenario sc = scenario::parseScenario(kCrossing, "joint_crossing");
  PlannerOptions options = jointRound();
  options.max_iterations = 0;
  const OfflineRun run = runOffline(sc, options, 3);
  ASSERT_EQ(run.rounds.size(), 3u);
  for (const RoundReport& round : run.rounds) EXPECT_EQ(round.fallbacks, 2);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(run.u[r], std::vector<double>(4, 0.0));
    EXPECT_EQ(run.s[r], std::vector<double>(4, 0.0));
  }
  for (const OfflineStep& row : run.rows) {
    EXPECT_TRUE(row.fallback);
    EXPECT_EQ(row.solve_path, SolvePath::kFallback);
  }
  const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
  EXPECT_EQ(audit.connectivity_violations, 0);
  EXPECT_EQ(audit.safety_violations, 0);
}

// Generated instances of the classes the planner is judged on (tiles, a shared arena's
// circle and lane grid; n_conn 0, 1, 2; seeded): the joint round's runs pass the audit.
// Not that they finish: the lane grid's ends with the four robots resting in each other's
// way for good (the joint round has no right of way; docs/planner.md "The joint round").
TEST(JointRound, GeneratedInstancesPassTheAudit) {
  struct Case {
    scenario::GeneratorLayout layout;
    int robots, n_conn;
    unsigned seed;
  };
  const std::vector<Case> cases = {{scenario::GeneratorLayout::kTiles, 5, 2, 1},
                                   {scenario::GeneratorLayout::kCircle, 4, 1, 7},
                                   {scenario::GeneratorLayout::kLaneGrid, 4, 0, 3}};
  for (const Case& c : cases) {
    scenario::GeneratorSettings gen;
    gen.layout = c.layout;
    gen.robots = c.robots;
    gen.n_conn = c.n_conn;
    gen.seed = c.seed;
    const scenario::Scenario sc = scenario::parseScenario(scenario::generateScenarioYaml(gen),
                                                          scenario::generatorCommand(gen));
    const OfflineRun run = runOffline(sc, jointRound(), 300);
    const eval::AuditResult audit = eval::audit(sc, eval::executedTrajectories(run));
    EXPECT_EQ(eval::totalViolations(audit), 0)
        << sc.source << ": " << eval::summaryRow(eval::summarizeOfflineRun(sc, run));
  }
}
