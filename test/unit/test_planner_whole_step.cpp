// Constraints that hold over the whole step (docs/planner.md "Constraints over the whole
// step"): the turn-rate cap bounds both end speeds of every step by the curvature of the
// arc the step travels, and the enforced safety distance keeps d_safe between checked
// instants on curved paths. Known values worked out by hand or from closed-form circles,
// not from the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "mvpc_testbed/planner/constraint_sets.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/problem_evaluator.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"
#include "mvpc_testbed/scenario/safety_distance.h"

using namespace mvpc;
using namespace mvpc::planner;

namespace {

// Straight from (0, 0) to (0.55, 0), then a quarter circle of radius 0.2 (kappa = 5)
// centred at (0.55, 0.2), waypoints 1 cm apart: the arc starts at u = 0.55.
path::SplinePath leadInPath() {
  std::vector<Eigen::Vector2d> w;
  for (int i = 0; i <= 55; ++i) w.emplace_back(0.01 * i, 0.0);
  for (int i = 1; i <= 31; ++i) {
    const double theta = 0.05 * i;  // 1 cm of arc per waypoint
    w.emplace_back(0.55 + 0.2 * std::sin(theta), 0.2 - 0.2 * std::cos(theta));
  }
  return path::SplinePath(w, false);
}

scenario::Limits leadInLimits() {
  scenario::Limits l;
  l.s_max = 0.2;
  l.a_min = -0.25;
  l.a_max = 0.2;
  l.omega_max = 0.1;  // on the arc the speed must stay below 0.1 / 5 = 0.02 m/s
  return l;
}

// omega_max over the largest |kappa| sampled every 0.25 mm in [u, u + s_max dt], at every
// 0.5 mm u of the path: at or above the true cap of each window (a sampled maximum is at
// most the true one).
std::vector<double> sampledWindowCaps(const path::SplinePath& p, const scenario::Limits& l,
                                      double dt) {
  const double step = 2.5e-4;
  const int n = static_cast<int>(p.length() / step), window = static_cast<int>(l.s_max * dt / step);
  std::vector<double> abs_kappa(n + window + 2);
  for (std::size_t i = 0; i < abs_kappa.size(); ++i) {
    const double v = i * step;
    abs_kappa[i] = std::abs(p.curvature(p.closed() ? p.wrap(v) : std::min(v, p.length())));
  }
  std::vector<double> caps;
  for (int i = 0; i <= n; i += 2) {
    const double worst =
        *std::max_element(abs_kappa.begin() + i, abs_kappa.begin() + i + window + 1);
    caps.push_back(worst > 0.0 ? l.omega_max / worst : kInfinity);
  }
  return caps;
}

// Largest s |kappa(u)| over step k (speed linear from s0 to s1), at 200 instants.
double largestTurnRate(const path::SplinePath& p, double u0, double s0, double s1, double dt) {
  double worst = 0.0;
  for (int j = 0; j <= 200; ++j) {
    const double tau = dt * j / 200.0;
    const double s = s0 + (s1 - s0) * tau / dt;
    const double u = u0 + s0 * tau + 0.5 * (s1 - s0) / dt * tau * tau;
    worst = std::max(worst, s * std::abs(p.curvature(u)));
  }
  return worst;
}

}  // namespace

// The cap is a lower bound of omega_max / max |kappa| over the window ahead at every point
// (the interpolated cap it replaces rose 3.9 % above it on the lead-in path), never
// negative, and close to omega_max / 5 on the arc.
TEST(TurnRateCap, NeverAboveTheCapOfTheArcAhead) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> jitter(-0.35, 0.35);
  std::vector<Eigen::Vector2d> wavy;
  for (int i = 0; i <= 8; ++i) wavy.emplace_back(0.4 * i, 1.0 + jitter(rng));
  std::vector<Eigen::Vector2d> loop;
  for (int i = 0; i < 12; ++i) {
    const double a = 2.0 * M_PI * i / 12;
    loop.emplace_back(2.0 + (1.0 + 0.3 * std::cos(3 * a)) * std::cos(a),
                      2.0 + (1.0 + 0.3 * std::cos(3 * a)) * std::sin(a));
  }
  loop.push_back(loop.front());
  // A generated path whose last 2 mm sample, i U / n, rounds past U (where the path goes
  // straight on): the cap once collapsed to 1 mm/s over its last 20 cm.
  const path::SplinePath generated(
      {{2.0, 2.35}, {2.0, 3.05}, {2.429951, 4.081404}, {2.0, 5.15}, {2.0, 5.85}}, false);
  const std::vector<path::SplinePath> paths = {leadInPath(), path::SplinePath(wavy, false),
                                               path::SplinePath(loop, true), generated};
  const scenario::Limits l = leadInLimits();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const path::SplinePath& p = paths[i];
    const TurnRateCap cap(p, l, 1.0);
    int binding = 0;
    const std::vector<double> truths = sampledWindowCaps(p, l, 1.0);
    for (std::size_t j = 0; j < truths.size(); ++j) {
      const double u = 5e-4 * j, c = cap.value(u), truth = truths[j];
      EXPECT_GE(c, 0.0) << "path " << i << " u " << u;
      // Not needlessly low either: within 10 % of the lowest cap 3 cm around (the
      // B-spline's support is 2 cm either side), up to the path's ends.
      double around = kInfinity;
      for (std::size_t q = j < 60 ? 0 : j - 60; q < std::min(truths.size(), j + 61); ++q)
        around = std::min(around, truths[q]);
      ASSERT_GE(c, 0.9 * std::min(around, l.s_max)) << "path " << i << " u " << u;
      if (truth >= l.s_max) continue;  // the cap cannot bind there
      ++binding;
      ASSERT_LE(c, truth * (1.0 + 1e-9)) << "path " << i << " u " << u;
    }
    if (i < 3) {  // the generated path is gentle
      EXPECT_GT(binding, 100) << "path " << i;
    }
  }
  // Well inside the arc the cap is omega_max / 5 = 0.02, give or take the spline's
  // curvature ripple; not far below it.
  EXPECT_GT(TurnRateCap(paths[0], l, 1.0).value(0.85), 0.95 * 0.02);
}

// A straight lead-in into the arc, dt = 1 s, the robot at u = 0.3 moving at s(0) = 0.2.
// The plan s = (0.2, 0, 0): u(1) = 0.3 + (0.2 + 0.2) / 2 = 0.5, u(2) = 0.5 + 0.2 / 2 = 0.6,
// accelerations 0 and -0.2 (>= a_min = -0.25). The old cap rows hold: s(1) = 0.2 against
// the straight window [0.3, 0.5]; s(2) = s(3) = 0. But step 2 starts at 0.2 m/s and enters
// the arc at u = 0.55 (0.2 tau - 0.1 tau^2 = 0.05, tau = 0.29 s, s = 0.14): half-way,
// tau = 0.5, s = 0.1 at u = 0.575 on the arc, the turn rate is 0.1 * 5 = 0.5 rad/s = 5
// omega_max. The new row s(1) <= v_turn(u(1)) (window [0.5, 0.7], the arc: ~0.02) refuses it.
TEST(TurnRateCapSet, StartSpeedOfAStepIsCappedByTheArcItTravels) {
  const path::SplinePath p = leadInPath();
  const scenario::Limits l = leadInLimits();
  const TurnRateCap cap(p, l, 1.0);
  const int h = 3;
  const SpeedProfile profile(p, h, 1.0, 0.3, 0.2, 1);
  const std::vector<double> x = {0.2, 0.0, 0.0};
  ProfilePoint at(profile);
  at.set(x.data());
  ASSERT_NEAR(at.stepU(1), 0.5, 1e-12);
  ASSERT_NEAR(at.stepU(2), 0.6, 1e-12);

  // The rows the planner had: s(1) <= v_turn(u(0)) (a bound), s(k) <= v_turn(u(k-1)).
  EXPECT_LE(x[0], cap.value(0.3));
  EXPECT_LE(x[1], cap.value(at.stepU(1)));
  EXPECT_LE(x[2], cap.value(at.stepU(2)));
  // ... and the turn rate in step 2, half-way: 0.1 * |kappa(0.575)|, kappa ~ 5.
  EXPECT_GT(0.1 * std::abs(p.curvature(0.575)), 4.5 * l.omega_max);
  EXPECT_GT(largestTurnRate(p, 0.5, 0.2, 0.0, 1.0), 4.5 * l.omega_max);

  // The set: rows (s(k), u(k-1)) for k = 2..3, then (s(k), u(k)) for k = 1..2.
  const TurnRateCapSet set(h, cap);
  ASSERT_EQ(set.rows(), 2 * (h - 1));
  std::vector<double> g(set.rows());
  set.values(at, g.data());
  EXPECT_LE(g[0], 0.0);
  EXPECT_LE(g[1], 0.0);
  EXPECT_GT(g[2], 0.2 - 0.021) << "s(1) = 0.2 against the arc's cap ~0.02";
  EXPECT_LE(g[3], 0.0);
}

// From the same start the NLP with the new rows plans a profile whose turn rate stays
// within omega_max at every instant of every step (checked at 200 per step).
TEST(TurnRateCapSet, SolvedPlanKeepsTheTurnRateOverEveryStep) {
  const path::SplinePath p = leadInPath();
  const scenario::Limits l = leadInLimits();
  const TurnRateCap cap(p, l, 1.0);
  const int h = 12;
  const double goal = p.length();
  const SpeedProfile profile(p, h, 1.0, 0.3, 0.2, 1);
  VariableBounds bounds;
  bounds.s_max = l.s_max;
  bounds.turn_cap = &cap;
  ProblemEvaluator problem(profile, bounds, goal);
  problem.add(std::make_unique<AccelerationSet>(h, l.a_min, l.a_max));
  problem.add(std::make_unique<GoalProgressSet>(h, goal));
  problem.add(std::make_unique<RestingGapSet>(h, goal));
  problem.add(std::make_unique<TurnRateCapSet>(h, cap));
  IpoptRunner runner(LinearSolver::kDense, 1e-8);
  const NlpResult r = runner.solve(problem, std::vector<double>(h, 0.0), 300, kNoTimeLimit);
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_LE(problem.maxViolation(r.x), 1e-7);
  double u = 0.3, s = 0.2;
  for (int k = 1; k <= h; ++k) {
    const double next = r.x[k - 1];
    EXPECT_LE(largestTurnRate(p, u, s, next, 1.0), l.omega_max + 1e-6) << "step " << k;
    u += 0.5 * (s + next);
    s = next;
  }
  EXPECT_GT(u, 0.58) << "the plan must reach into the arc (from 0.55) for the check to mean it";
}

// ---- the safety distance on curved paths -----------------------------------------------

namespace {

scenario::Limits limits(double s_max, double a_min, double a_max, double omega_max) {
  return {0.0, s_max, a_min, a_max, omega_max};  // s_min first
}

scenario::PlannerSettings settings(double dt, double d_safe, int subsamples) {
  scenario::PlannerSettings s;
  s.dt = dt;
  s.d_safe = d_safe;
  s.safety_subsamples = subsamples;
  return s;
}

// Two robots at 0.2 m/s on mirrored arcs of radius 0.2 (turn rate 0.2 / 0.2 = 1 rad/s) that
// bow towards each other: A on the circle about (0, c), B = -A, each turning through 1 rad
// in the checked interval tau = 1 s, symmetric about the y axis. |r| = 2 |p_A|; at the ends
// p_A = (+-0.2 sin 0.5, c - 0.2 cos 0.5), half-way (0, c - 0.2). c puts the ends D apart.
struct MirroredArcs {
  double c;
  explicit MirroredArcs(double d) {
    const double x = 0.2 * std::sin(0.5), y = 0.2 * std::cos(0.5);
    c = y + std::sqrt(d * d / 4.0 - x * x);
  }
  double distanceAt(double t) const {  // t in [0, 1]
    const double theta = t - 0.5;
    return 2.0 * std::hypot(0.2 * std::sin(theta), c - 0.2 * std::cos(theta));
  }
  double closest() const {
    double d = kInfinity;
    for (int i = 0; i <= 1000; ++i) d = std::min(d, distanceAt(i / 1000.0));
    return d;
  }
};

}  // namespace

// With omega_max = 0 and no acceleration there is no bow: D is the straight-line distance
// sqrt(d_safe^2 + ((s_a + s_b) dt / (2 m))^2) = sqrt(0.09 + (0.3 / 4)^2) = sqrt(0.095625),
// plus the planning margin (as every D below).
TEST(SafetyDistance, StraightFormulaWithoutTurnOrAcceleration) {
  const scenario::Limits a = limits(0.2, 0.0, 0.0, 0.0), b = limits(0.1, 0.0, 0.0, 0.0);
  EXPECT_NEAR(scenario::enforcedSafeDistance(settings(1.0, 0.3, 2), a, b),
              std::sqrt(0.095625) + scenario::kPlanningMargin, 1e-12);
  EXPECT_NEAR(scenario::accelerationBound(a), 0.0, 1e-15);
}

// s_max 0.2, a = +-0.1, omega_max 1, dt 1, one sample: |p''| <= sqrt(0.2^2 + 0.1^2) =
// sqrt(0.05) each, bow = 2 sqrt(0.05) / 8 = 0.0559017, half chord 0.2:
// D = sqrt(0.3559017^2 + 0.04) = 0.408248. Halving tau quarters the bow and halves the chord.
TEST(SafetyDistance, CurvedMarginByHand) {
  const scenario::Limits l = limits(0.2, -0.1, 0.1, 1.0);
  EXPECT_NEAR(scenario::accelerationBound(l), std::sqrt(0.05), 1e-15);
  const double margin = scenario::kPlanningMargin;
  EXPECT_NEAR(scenario::enforcedSafeDistance(settings(1.0, 0.3, 1), l, l), 0.408248 + margin, 1e-6);
  // tau = 0.5: bow 0.0139754, half chord 0.1: sqrt(0.3139754^2 + 0.01) = 0.329516.
  EXPECT_NEAR(scenario::enforcedSafeDistance(settings(1.0, 0.3, 2), l, l), 0.329516 + margin, 1e-6);
}

// The mirrored arcs with their checked instants D_straight = sqrt(0.3^2 + 0.2^2) = 0.36056
// apart pass 2 (c - 0.2) = 0.2564 m apart half-way: the straight-line margin fails by 4.4 cm.
// At the curved margin's D = 0.408248 (+ the 0.1 mm planning margin) they pass 0.3115 m
// apart: d_safe = 0.3 holds.
TEST(SafetyDistance, CurvedPassWhereTheStraightMarginFails) {
  const double d_safe = 0.3;
  const MirroredArcs straight(std::sqrt(0.13));
  EXPECT_NEAR(straight.distanceAt(0.0), std::sqrt(0.13), 1e-12);
  EXPECT_NEAR(straight.distanceAt(1.0), std::sqrt(0.13), 1e-12);
  EXPECT_NEAR(straight.closest(), 0.25636, 1e-4);
  EXPECT_LT(straight.closest(), d_safe);

  const scenario::Limits l = limits(0.2, -0.1, 0.1, 1.0);  // 0.2 m/s at kappa 5 is omega_max
  const double d = scenario::enforcedSafeDistance(settings(1.0, d_safe, 1), l, l);
  const MirroredArcs curved(d);
  EXPECT_NEAR(curved.closest(), 0.31155, 1e-4);
  EXPECT_GE(curved.closest(), d_safe);
}

// Random motions within the limits (speed, acceleration, turn rate |kappa| s <= omega_max
// changing within the interval), placed so both checked instants are D apart or more,
// never come closer than d_safe between them; at the straight-line distance some do.
TEST(SafetyDistance, RandomCurvedMotionsKeepDsafeBetweenCheckedInstants) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto pick = [&](double lo, double hi) {
    const double r = unit(rng);  // extremes half of the time: that is where it is tight
    return r < 0.25 ? lo : r > 0.75 ? hi : lo + (hi - lo) * unit(rng);
  };
  struct Motion {
    std::vector<Eigen::Vector2d> p;  // at fine instants over [0, tau]
  };
  const int fine = 400;
  const auto move = [&](const scenario::Limits& l, double tau) {
    const double s0 = pick(0.0, l.s_max);
    const double a = pick(std::max(l.a_min, -s0 / tau), std::min(l.a_max, (l.s_max - s0) / tau));
    std::vector<double> omega(4);
    for (double& w : omega) w = pick(-l.omega_max, l.omega_max);
    Motion m;
    Eigen::Vector2d p(0.0, 0.0);
    double heading = 2.0 * M_PI * unit(rng);
    m.p.push_back(p);
    const double dt = tau / fine;
    for (int i = 0; i < fine; ++i) {
      const double s = s0 + a * (i + 0.5) * dt;
      const double w = omega[i * 4 / fine];
      const double mid = heading + 0.5 * w * dt;
      p += s * dt * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      heading += w * dt;
      m.p.push_back(p);
    }
    return m;
  };
  double tightest = kInfinity;  // least slack above d_safe seen
  int straight_failures = 0, trials = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const scenario::Limits la =
        limits(pick(0.05, 0.4), -pick(0.05, 0.5), pick(0.05, 0.5), pick(0.2, 3.0));
    const scenario::Limits lb =
        limits(pick(0.05, 0.4), -pick(0.05, 0.5), pick(0.05, 0.5), pick(0.2, 3.0));
    const scenario::PlannerSettings ps =
        settings(unit(rng) < 0.5 ? 0.5 : 1.0, pick(0.2, 0.5), 1 + static_cast<int>(3 * unit(rng)));
    const double tau = ps.dt / ps.safety_subsamples;
    const Motion ma = move(la, tau), mb = move(lb, tau);
    std::vector<Eigen::Vector2d> q(fine + 1);
    for (int i = 0; i <= fine; ++i) q[i] = ma.p[i] - mb.p[i];
    const double angle = 2.0 * M_PI * unit(rng);
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
    // The offset lambda n with min(|q(0) + lambda n|, |q(tau) + lambda n|) = d: the larger
    // root for one end, kept if the other end is at least as far.
    const auto place = [&](double d) {
      for (const Eigen::Vector2d& e : {q.front(), q.back()}) {
        const double b = e.dot(n), disc = b * b - e.squaredNorm() + d * d;
        const double lambda = -b + std::sqrt(std::max(0.0, disc));
        if ((q.front() + lambda * n).norm() >= d - 1e-12 &&
            (q.back() + lambda * n).norm() >= d - 1e-12)
          return lambda;
      }
      return kInfinity;
    };
    const auto closest = [&](double lambda) {
      double c = kInfinity;
      for (const Eigen::Vector2d& r : q) c = std::min(c, (r + lambda * n).norm());
      return c;
    };
    const double d = scenario::enforcedSafeDistance(ps, la, lb);
    const double lambda = place(d);
    ASSERT_LT(lambda, kInfinity);
    ++trials;
    const double slack = closest(lambda) - ps.d_safe;
    ASSERT_GE(slack, -1e-9) << "trial " << trial << ": " << closest(lambda) << " < " << ps.d_safe
                            << " with D = " << d;
    tightest = std::min(tightest, slack);
    const double half_chord = 0.5 * (la.s_max + lb.s_max) * tau;
    const double straight = std::hypot(ps.d_safe, half_chord);
    straight_failures += closest(place(straight)) < ps.d_safe - 1e-9;
  }
  EXPECT_EQ(trials, 3000);
  EXPECT_GT(straight_failures, 0);
  EXPECT_LT(tightest, 0.02) << "the margin is checked where it is nearly tight";
}
