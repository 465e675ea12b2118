// The speed-profile NLP as constraint sets: Ipopt's derivative checker (second order) over
// every family the planner registers, one case each; the evaluator's assembly and its own
// feasibility check on values worked out by hand; and a constraint family the planner
// does not have — a keep-out disc — added as one class plus its registration, checked and
// solved, against the optimum worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "derivative_check.h"
#include "mvpc_testbed/planner/constraint_sets.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/problem_evaluator.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"

using namespace mvpc;
using namespace mvpc::planner;
using mvpc::test::expectCleanDerivatives;

namespace {

// A curved path, a turn-rate cap that binds on it, two sub-samples per step (so the
// distance rows also read sub-instants) and a robot part-way along it, moving.
struct CurvedFixture {
  scenario::Limits limits;
  path::SplinePath path{{{0.5, 0.5}, {1.2, 1.4}, {2.2, 1.0}, {3.0, 1.8}}, false};
  static constexpr int kHorizon = 8, kSamples = 2, kBinaries = 3;
  TurnRateCap cap;
  SpeedProfile profile;
  std::vector<double> start;  // speeds, then binaries strictly inside (0, 1)

  CurvedFixture()
      : limits(makeLimits()),
        cap(path, limits, 1.0),
        profile(path, kHorizon, 1.0, 0.6, 0.1, kSamples),
        start{0.15, 0.18, 0.19, 0.2, 0.17, 0.12, 0.05, 0.0, 0.6, 0.3, 0.8} {}

  static scenario::Limits makeLimits() {
    scenario::Limits l;
    l.s_max = 0.2;
    l.a_min = -0.1;
    l.a_max = 0.1;
    l.omega_max = 0.1;
    return l;
  }
  VariableBounds bounds() const {
    VariableBounds b;
    b.s_max = limits.s_max;
    b.turn_cap = &cap;
    b.binary_lo.assign(kBinaries, 0.0);
    b.binary_hi.assign(kBinaries, 1.0);
    return b;
  }
  // Another robot's planned point near where this one is at step k (off its path).
  Eigen::Vector2d near(int k) const {
    return path.position(0.6 + 0.15 * k) + Eigen::Vector2d(0.12, -0.2);
  }
};

struct SetCase {
  const char* name;
  std::function<std::unique_ptr<ConstraintSet>(const CurvedFixture&)> make;
};

std::vector<SetCase> plannerSets() {
  const int h = CurvedFixture::kHorizon;
  return {
      {"acceleration",
       [h](const CurvedFixture&) { return std::make_unique<AccelerationSet>(h, -0.1, 0.1); }},
      {"goal_progress",
       [h](const CurvedFixture& f) {
         return std::make_unique<GoalProgressSet>(h, f.path.length());
       }},
      {"resting_gap",
       [h](const CurvedFixture& f) {
         auto set = std::make_unique<RestingGapSet>(h, f.path.length());
         set->setWindow(0.9, 1.6);
         return set;
       }},
      {"turn_rate_cap",
       [h](const CurvedFixture& f) { return std::make_unique<TurnRateCapSet>(h, f.cap); }},
      {"pair_safety",
       [h](const CurvedFixture& f) {
         auto set = std::make_unique<PairSafetySet>();
         for (int k = 1; k <= h; ++k) {
           for (int j = 1; j <= CurvedFixture::kSamples; ++j)
             set->add(f.profile.sampleOf(k, j), f.near(k), 0.3);
         }
         set->bindLink(3, 1.5);  // one two-sided row
         return set;
       }},
      {"link_distance",
       [h](const CurvedFixture& f) {
         auto set = std::make_unique<LinkDistanceSet>();
         for (int k = 2; k <= h; k += 2) set->add(f.profile.instantSample(k), f.near(k), 1.0);
         return set;
       }},
      {"big_m_link",
       [](const CurvedFixture& f) {
         auto set = std::make_unique<BigMLinkSet>();
         for (int b = 0; b < CurvedFixture::kBinaries; ++b) {
           const int k = 2 + 2 * b;
           set->add(f.profile.instantSample(k), f.near(k), b, 2.0, 0.5);
         }
         return set;
       }},
      {"link_count",
       [](const CurvedFixture&) {
         auto set = std::make_unique<LinkCountSet>();
         set->add({0, 1}, 1.0);
         set->add({2}, 1.0);
         return set;
       }},
  };
}

void PrintTo(const SetCase& c, std::ostream* os) { *os << c.name; }

class EverySet : public ::testing::TestWithParam<SetCase> {};

}  // namespace

TEST(CurvedFixture, CapBindsWhereTheRobotDrives) {
  const CurvedFixture f;
  ASSERT_TRUE(f.cap.binds());
  double lowest = 1.0;
  for (int k = 1; k <= CurvedFixture::kHorizon; ++k)
    lowest = std::min(lowest, f.cap.value(0.6 + 0.15 * k));
  EXPECT_LT(lowest, 0.15);  // so the cap's derivatives are checked where it is curved
}

TEST_P(EverySet, IpoptDerivativeCheckerFindsNoErrors) {
  const CurvedFixture f;
  ProblemEvaluator problem(f.profile, f.bounds(), f.path.length());
  const ConstraintSet& set = problem.add(GetParam().make(f));
  ASSERT_GT(set.rows(), 0);
  ASSERT_EQ(problem.rows(), set.rows());
  expectCleanDerivatives(IpoptRunner::checkDerivatives(problem, f.start));
}

INSTANTIATE_TEST_SUITE_P(PlannerSets, EverySet, ::testing::ValuesIn(plannerSets()),
                         [](const ::testing::TestParamInfo<SetCase>& info) {
                           return std::string(info.param.name);
                         });

// ---- the evaluator ----------------------------------------------------------------------

namespace {

scenario::Limits straightLimits() {
  scenario::Limits l;
  l.s_max = 0.2;
  l.a_min = -0.1;
  l.a_max = 0.1;
  return l;
}

VariableBounds speedBounds(double s_max) {
  VariableBounds b;
  b.s_max = s_max;
  return b;
}

}  // namespace

// Sets stack in registration order; sizes and one point's values and violation by hand.
TEST(ProblemEvaluator, StacksSetsAndChecksAPointOnItsOwn) {
  const path::SplinePath line({{0.5, 0.5}, {3.5, 0.5}}, false);  // U = 3
  const int h = 4;
  const SpeedProfile profile(line, h, 1.0, 0.0, 0.0, 1);
  ProblemEvaluator problem(profile, speedBounds(0.2), line.length());
  problem.add(std::make_unique<AccelerationSet>(h, -0.1, 0.1));
  problem.add(std::make_unique<GoalProgressSet>(h, line.length()));
  RestingGapSet& gap = problem.add(std::make_unique<RestingGapSet>(h, line.length()));
  ASSERT_EQ(problem.sets().size(), 3u);
  // 4 acceleration rows (7 entries: s(1); then s(k) - s(k-1)), goal rows u(1..3) (1 + 2 + 3
  // entries), the resting row u(4) (4 entries).
  EXPECT_EQ(problem.rows(), 8);
  EXPECT_EQ(problem.firstRow(1), 4);
  EXPECT_EQ(problem.firstRow(2), 7);
  EXPECT_EQ(problem.jacobianNonZeros(), 7 + 6 + 4);
  EXPECT_EQ(problem.hessianNonZeros(), 10);

  // Speeds .1 .25 .1 0: u = .05 .225 .4 .45. s(2) breaks s_max = .2 by .05 and the
  // acceleration .15 > .1 by .05; s(3) - s(2) = -.15 < -.1 by .05.
  std::vector<double> x = {0.1, 0.25, 0.1, 0.0};
  EXPECT_NEAR(problem.maxViolation(x), 0.05, 1e-12);
  std::vector<double> g(8);
  problem.constraints(g.data());
  const std::vector<double> want = {0.1, 0.15, -0.15, -0.1, 0.05, 0.225, 0.4, 0.45};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(g[i], want[i], 1e-12) << "row " << i;
  EXPECT_NEAR(problem.objective(), 4 * 3.0 - (0.05 + 0.225 + 0.4 + 0.45), 1e-12);

  // Within the limits: .1 .2 .1 0 (u = .05 .2 .35 .4) is feasible...
  x = {0.1, 0.2, 0.1, 0.0};
  EXPECT_NEAR(problem.maxViolation(x), 0.0, 1e-12);
  // ... until the plan must rest in [1, 2]: u(4) = .4 is .6 short.
  gap.setWindow(1.0, 2.0);
  EXPECT_NEAR(problem.maxViolation(x), 0.6, 1e-12);
}

// ---- a new constraint family: a keep-out disc ----------------------------------------------

namespace {

// |p(u(k)) - centre| >= radius at every step instant: one class, built on the distance
// helpers of constraint_set.h.
class KeepOutDisc : public ConstraintSet {
 public:
  KeepOutDisc(int horizon, const Eigen::Vector2d& centre, double radius)
      : ConstraintSet("keep-out disc"), horizon_(horizon), centre_(centre), radius_(radius) {}
  int rows() const override { return horizon_; }
  void bounds(const SpeedProfile&, double* lo, double* hi) const override {
    for (int k = 1; k <= horizon_; ++k) {
      lo[k - 1] = radius_ * radius_;
      hi[k - 1] = kInfinity;
    }
  }
  void values(const ProfilePoint& at, double* g) const override {
    for (int k = 1; k <= horizon_; ++k)
      g[k - 1] = squaredDistance(at.sample(at.profile().instantSample(k)), centre_);
  }
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override {
    for (int k = 1; k <= horizon_; ++k)
      addSquaredDistancePattern(profile, k - 1, profile.instantSample(k), out);
  }
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override {
    for (int k = 1; k <= horizon_; ++k)
      addSquaredDistanceJacobian(at, at.profile().instantSample(k), centre_, out);
  }
  void addHessian(const ProfilePoint& at, const double* lambda,
                  HessianAccumulator& out) const override {
    for (int k = 1; k <= horizon_; ++k)
      addSquaredDistanceHessian(at, at.profile().instantSample(k), centre_, lambda[k - 1], out);
  }

 private:
  int horizon_;
  Eigen::Vector2d centre_;
  double radius_;
};

}  // namespace

// A robot at rest at the start of the line y = .5 from x = .5 (U = 3), s_max .2, a = +-.1,
// dt 1, H = 8, ending at rest. The disc (1.3, .8), r = .5 cuts the line where
// (u - .8)^2 + .09 < .25: u in (.4, 1.2). No step covers .8 m (s_max dt = .2), so at some
// instant a robot passing would be inside: every u(k) <= .4. Largest u(k) one at a time:
// u(1) <= .05 (s(1) <= .1), u(2) <= .2, u(3) <= .35 (s(3) > .1 would need s(4) > 0 and
// overshoot .4: u(3) + s(3) / 2 + (s(3) - .1) / 2 <= .4 with u(3) <= .3 + s(3) / 2), u(4..8)
// <= .4. Speeds .1 .2 .1 0 0 0 0 0 reach every bound at once, so they are the optimum.
TEST(KeepOutDisc, OneNewClassAddedCheckedAndSolved) {
  const path::SplinePath line({{0.5, 0.5}, {3.5, 0.5}}, false);
  const int h = 8;
  const double goal = line.length();
  const SpeedProfile profile(line, h, 1.0, 0.0, 0.0, 1);
  const scenario::Limits l = straightLimits();
  const Eigen::Vector2d centre(1.3, 0.8);
  const double radius = 0.5;
  const auto build = [&](bool with_disc) {
    auto problem = std::make_unique<ProblemEvaluator>(profile, speedBounds(l.s_max), goal);
    problem->add(std::make_unique<AccelerationSet>(h, l.a_min, l.a_max));
    problem->add(std::make_unique<GoalProgressSet>(h, goal));
    problem->add(std::make_unique<RestingGapSet>(h, goal));
    if (with_disc) problem->add(std::make_unique<KeepOutDisc>(h, centre, radius));  // registered
    return problem;
  };

  std::unique_ptr<ProblemEvaluator> problem = build(true);
  EXPECT_EQ(problem->rows(), h + (h - 1) + 1 + h);
  // Derivatives where the robot drives towards the disc.
  expectCleanDerivatives(
      IpoptRunner::checkDerivatives(*problem, {0.1, 0.15, 0.2, 0.15, 0.1, 0.05, 0.02, 0.0}));

  IpoptRunner runner(LinearSolver::kDense, 1e-8);
  const std::vector<double> rest(h, 0.0);
  const NlpResult r = runner.solve(*problem, rest, 200, kNoTimeLimit);
  ASSERT_TRUE(r.solved) << r.status;
  const std::vector<double> speeds = {0.1, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0};
  const std::vector<double> u = {0.05, 0.2, 0.35, 0.4, 0.4, 0.4, 0.4, 0.4};
  double uk = 0.0, sk = 0.0;
  for (int k = 1; k <= h; ++k) {
    EXPECT_NEAR(r.x[k - 1], speeds[k - 1], 1e-5) << "s(" << k << ")";
    uk += 0.5 * (sk + r.x[k - 1]);
    sk = r.x[k - 1];
    EXPECT_NEAR(uk, u[k - 1], 1e-5) << "u(" << k << ")";
    EXPECT_GE((line.position(uk) - centre).norm(), radius - 1e-6) << "inside the disc at " << k;
  }
  EXPECT_NEAR(r.objective, h * goal - 2.6, 1e-4);
  EXPECT_LE(problem->maxViolation(r.x), 1e-7);

  // Without the disc the same robot drives through it: .1 .2 .2 .2 .2 .2 .1 0, u(8) = 1.2.
  std::unique_ptr<ProblemEvaluator> open = build(false);
  const NlpResult free_run = runner.solve(*open, rest, 200, kNoTimeLimit);
  ASSERT_TRUE(free_run.solved) << free_run.status;
  double u_end = 0.0;
  sk = 0.0;
  for (double s : free_run.x) {
    u_end += 0.5 * (sk + s);
    sk = s;
  }
  EXPECT_NEAR(u_end, 1.2, 1e-5);
}

// ---- broken invariants stop with the check's message ----------------------------------------

TEST(ConstraintSetDeathTest, ASetReadingABinaryTheProblemLacksStops) {
  const path::SplinePath line({{0.5, 0.5}, {3.5, 0.5}}, false);
  const SpeedProfile profile(line, 4, 1.0, 0.0, 0.0, 1);
  VariableBounds bounds = speedBounds(0.2);
  bounds.binary_lo.assign(2, 0.0);
  bounds.binary_hi.assign(2, 1.0);
  ProblemEvaluator problem(profile, bounds, line.length());
  auto count = std::make_unique<LinkCountSet>();
  count->add({0, 2}, 1.0);  // binary 2 of 0..1
  EXPECT_DEATH(problem.add(std::move(count)),
               "check failed: set->binariesRead\\(\\) <= bounds_.binaries\\(\\): link count "
               "reads binary 2 but the problem has 2");
}

TEST(ConstraintSetDeathTest, AStartPointOfTheWrongSizeStops) {
  const path::SplinePath line({{0.5, 0.5}, {3.5, 0.5}}, false);
  const SpeedProfile profile(line, 4, 1.0, 0.0, 0.0, 1);
  ProblemEvaluator problem(profile, speedBounds(0.2), line.length());
  problem.add(std::make_unique<AccelerationSet>(4, -0.1, 0.1));
  IpoptRunner runner(LinearSolver::kDense, 1e-8);
  EXPECT_DEATH(runner.solve(problem, {0.0, 0.0, 0.0}, 10, kNoTimeLimit),
               "check failed: .*start point of size 3 for 4 variables");
}
