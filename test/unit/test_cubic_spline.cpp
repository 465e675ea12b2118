// CubicSpline against functions it must reproduce exactly, and against its end conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "mvpc_testbed/path/cubic_spline.h"

using mvpc::path::CubicSpline;
using mvpc::path::SplineEnd;

namespace {
double cubic(double t) { return t * t * t - 2.0 * t * t + 0.5 * t + 1.0; }
double cubicD1(double t) { return 3.0 * t * t - 4.0 * t + 0.5; }
double cubicD2(double t) { return 6.0 * t - 4.0; }

const std::vector<double> kIrregularKnots = {-1.0, -0.3, 0.1, 0.8, 1.1, 2.0, 3.5};

std::vector<double> sampled(const std::vector<double>& t, double (*f)(double)) {
  std::vector<double> v;
  for (double x : t) v.push_back(f(x));
  return v;
}
}  // namespace

// A not-a-knot spline is exact on any cubic polynomial, whatever the knots.
TEST(CubicSpline, NotAKnotReproducesCubic) {
  const CubicSpline s(kIrregularKnots, sampled(kIrregularKnots, cubic), SplineEnd::kNotAKnot);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> t(-1.0, 3.5);
  for (int i = 0; i < 200; ++i) {
    const double x = t(rng);
    EXPECT_NEAR(s.value(x), cubic(x), 1e-10);
    EXPECT_NEAR(s.derivative(x), cubicD1(x), 1e-9);
    EXPECT_NEAR(s.secondDerivative(x), cubicD2(x), 1e-8);
  }
}

// A clamped spline given the true end slopes is exact on a cubic too.
TEST(CubicSpline, ClampedReproducesCubic) {
  const CubicSpline s(kIrregularKnots, sampled(kIrregularKnots, cubic), SplineEnd::kClamped,
                      cubicD1(-1.0), cubicD1(3.5));
  for (double x = -1.0; x <= 3.5; x += 0.01) {
    EXPECT_NEAR(s.value(x), cubic(x), 1e-10);
    EXPECT_NEAR(s.derivative(x), cubicD1(x), 1e-9);
  }
}

TEST(CubicSpline, NaturalHasZeroCurvatureAtEnds) {
  const CubicSpline s(kIrregularKnots, sampled(kIrregularKnots, cubic), SplineEnd::kNatural);
  EXPECT_NEAR(s.secondDerivative(-1.0), 0.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(3.5), 0.0, 1e-12);
  for (std::size_t i = 0; i < kIrregularKnots.size(); ++i) {
    EXPECT_NEAR(s.value(kIrregularKnots[i]), cubic(kIrregularKnots[i]), 1e-12);
  }
}

TEST(CubicSpline, TwoKnotsGiveTheLine) {
  const CubicSpline s({0.0, 2.0}, {1.0, 5.0}, SplineEnd::kNotAKnot);
  EXPECT_DOUBLE_EQ(s.value(0.5), 2.0);
  EXPECT_DOUBLE_EQ(s.derivative(1.7), 2.0);
  EXPECT_DOUBLE_EQ(s.secondDerivative(1.0), 0.0);
}

// Outside the knots the end is continued along its slope.
TEST(CubicSpline, ExtrapolatesLinearly) {
  const CubicSpline s(kIrregularKnots, sampled(kIrregularKnots, cubic), SplineEnd::kNotAKnot);
  EXPECT_NEAR(s.value(4.0), cubic(3.5) + 0.5 * cubicD1(3.5), 1e-9);
  EXPECT_NEAR(s.derivative(-2.0), cubicD1(-1.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.secondDerivative(-2.0), 0.0);
}

// A periodic spline of sin on one period: small error, and slope and curvature wrap.
TEST(CubicSpline, PeriodicWrapsSmoothly) {
  std::vector<double> t, v;
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    t.push_back(2.0 * M_PI * i / n);
    v.push_back(std::sin(t.back()));
  }
  v.back() = v.front();
  const CubicSpline s(t, v, SplineEnd::kPeriodic);
  for (double x = 0.0; x <= 2.0 * M_PI; x += 0.01) EXPECT_NEAR(s.value(x), std::sin(x), 2e-5);
  EXPECT_NEAR(s.derivative(0.0), s.derivative(2.0 * M_PI), 1e-12);
  EXPECT_NEAR(s.secondDerivative(0.0), s.secondDerivative(2.0 * M_PI), 1e-12);
  EXPECT_NEAR(s.derivative(0.0), 1.0, 1e-4);
}

TEST(CubicSpline, RejectsBadInput) {
  EXPECT_THROW(CubicSpline({0.0}, {1.0}, SplineEnd::kNatural), std::invalid_argument);
  EXPECT_THROW(CubicSpline({0.0, 1.0}, {1.0}, SplineEnd::kNatural), std::invalid_argument);
  EXPECT_THROW(CubicSpline({0.0, 0.0, 1.0}, {1.0, 2.0, 3.0}, SplineEnd::kNatural),
               std::invalid_argument);
  EXPECT_THROW(CubicSpline({0.0, NAN, 1.0}, {1.0, 2.0, 3.0}, SplineEnd::kNatural),
               std::invalid_argument);
  EXPECT_THROW(CubicSpline({0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, SplineEnd::kPeriodic),
               std::invalid_argument);
}
