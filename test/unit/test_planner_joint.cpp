// The joint round planner (issue 16 item 2): its NLP over every robot's speeds, checked by
// Ipopt's derivative checker over every joint family and by values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "derivative_check.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/joint_problem.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/safety_distance.h"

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
