#include "mvpc_testbed/path/cubic_spline.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mvpc::path {

CubicSpline::CubicSpline(std::vector<double> knots, std::vector<double> values, SplineEnd end,
                         double slope_begin, double slope_end)
    : knots_(std::move(knots)) {
  const std::size_t n = knots_.size();
  if (n < 2 || values.size() != n) {
    throw std::invalid_argument("CubicSpline: need >= 2 knots and one value per knot");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(knots_[i]) || !std::isfinite(values[i])) {
      throw std::invalid_argument("CubicSpline: non-finite knot or value at index " +
                                  std::to_string(i));
    }
    if (i > 0 && !(knots_[i] > knots_[i - 1])) {
      throw std::invalid_argument("CubicSpline: knots not strictly increasing at index " +
                                  std::to_string(i));
    }
  }
  // Not-a-knot needs four knots to mean anything; with fewer it degenerates to natural
  // (two knots: a line) — the interpolant is then the lowest-order one through the data.
  if (end == SplineEnd::kNotAKnot && n < 4) end = SplineEnd::kNatural;
  if (end == SplineEnd::kPeriodic && n < 3) {
    throw std::invalid_argument("CubicSpline: periodic spline needs >= 3 knots");
  }

  // Unknowns: second derivatives M_i at every knot. Row i is the C1 condition at knot i
  // (interior), or the end condition.
  const std::size_t segments = n - 1;
  std::vector<double> h(segments), slope(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    h[i] = knots_[i + 1] - knots_[i];
    slope[i] = (values[i + 1] - values[i]) / h[i];
  }
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  const auto add = [&triplets](std::size_t r, std::size_t c, double v) {
    triplets.emplace_back(static_cast<int>(r), static_cast<int>(c), v);
  };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    add(i, i - 1, h[i - 1]);
    add(i, i, 2.0 * (h[i - 1] + h[i]));
    add(i, i + 1, h[i]);
    rhs[static_cast<Eigen::Index>(i)] = 6.0 * (slope[i] - slope[i - 1]);
  }
  const std::size_t last = n - 1;
  switch (end) {
    case SplineEnd::kNatural:
      add(0, 0, 1.0);
      add(last, last, 1.0);
      break;
    case SplineEnd::kClamped:
      add(0, 0, 2.0 * h[0]);
      add(0, 1, h[0]);
      rhs[0] = 6.0 * (slope[0] - slope_begin);
      add(last, last - 1, h[segments - 1]);
      add(last, last, 2.0 * h[segments - 1]);
      rhs[static_cast<Eigen::Index>(last)] = 6.0 * (slope_end - slope[segments - 1]);
      break;
    case SplineEnd::kNotAKnot:
      // d_0 = d_1:  (M1 - M0)/h0 = (M2 - M1)/h1, likewise at the other end.
      add(0, 0, h[1]);
      add(0, 1, -(h[0] + h[1]));
      add(0, 2, h[0]);
      add(last, last - 2, h[segments - 1]);
      add(last, last - 1, -(h[segments - 2] + h[segments - 1]));
      add(last, last, h[segments - 2]);
      break;
    case SplineEnd::kPeriodic:
      if (std::abs(values.front() - values.back()) > 1e-9 * (1.0 + std::abs(values.front()))) {
        throw std::invalid_argument("CubicSpline: periodic spline needs equal end values");
      }
      // M_0 = M_last, and C1 across the wrap: knot 0 sees segment last-1 before it.
      add(0, 0, 1.0);
      add(0, last, -1.0);
      add(last, last - 1, h[segments - 1]);
      add(last, last, 2.0 * (h[segments - 1] + h[0]));
      add(last, 1, h[0]);
      rhs[static_cast<Eigen::Index>(last)] = 6.0 * (slope[0] - slope[segments - 1]);
      break;
  }
  Eigen::SparseMatrix<double> system(static_cast<int>(n), static_cast<int>(n));
  system.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
  solver.compute(system);
  if (solver.info() != Eigen::Success) {
    throw std::invalid_argument("CubicSpline: singular spline system");
  }
  const Eigen::VectorXd m = solver.solve(rhs);

  a_.resize(segments);
  b_.resize(segments);
  c_.resize(segments);
  d_.resize(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const double m0 = m[static_cast<Eigen::Index>(i)];
    const double m1 = m[static_cast<Eigen::Index>(i + 1)];
    a_[i] = values[i];
    b_[i] = slope[i] - h[i] * (2.0 * m0 + m1) / 6.0;
    c_[i] = m0 / 2.0;
    d_[i] = (m1 - m0) / (6.0 * h[i]);
  }
}

std::size_t CubicSpline::segment(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  if (it == knots_.begin()) return 0;
  return std::min<std::size_t>(static_cast<std::size_t>(it - knots_.begin()) - 1,
                               knots_.size() - 2);
}

void CubicSpline::evaluate(double t, double* value, double* first, double* second) const {
  const double lo = knots_.front();
  const double hi = knots_.back();
  if (t < lo || t > hi) {
    // Linear continuation of the end: C1, zero second derivative.
    const double edge = t < lo ? lo : hi;
    double v = 0.0, s = 0.0, unused = 0.0;
    evaluate(edge, &v, &s, &unused);
    if (value) *value = v + s * (t - edge);
    if (first) *first = s;
    if (second) *second = 0.0;
    return;
  }
  const std::size_t i = segment(t);
  const double h = t - knots_[i];
  if (value) *value = a_[i] + h * (b_[i] + h * (c_[i] + h * d_[i]));
  if (first) *first = b_[i] + h * (2.0 * c_[i] + 3.0 * h * d_[i]);
  if (second) *second = 2.0 * c_[i] + 6.0 * h * d_[i];
}

double CubicSpline::value(double t) const {
  double v = 0.0;
  evaluate(t, &v, nullptr, nullptr);
  return v;
}

double CubicSpline::derivative(double t) const {
  double d = 0.0;
  evaluate(t, nullptr, &d, nullptr);
  return d;
}

double CubicSpline::secondDerivative(double t) const {
  double d2 = 0.0;
  evaluate(t, nullptr, nullptr, &d2);
  return d2;
}

}  // namespace mvpc::path
