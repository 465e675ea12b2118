// One-dimensional interpolating cubic spline on strictly increasing knots.
//
// The building block of the arc-length paths (position x(u), y(u)) and of smooth
// per-path profiles such as the planner's turn-rate speed cap. C2 everywhere inside
// the knot range; outside it the end cubic is continued linearly (value and slope
// of the end), so callers that overshoot slightly get a sane, C1 answer.
#pragma once

#include <vector>

namespace mvpc::path {

enum class SplineEnd {
  kNatural,   // zero second derivative at both ends
  kNotAKnot,  // third derivative continuous across the second and second-to-last knots
  kClamped,   // first derivative given at both ends
  kPeriodic,  // value, slope and curvature wrap around (first and last values must agree)
};

class CubicSpline {
 public:
  CubicSpline() = default;

  // knots strictly increasing, values.size() == knots.size() >= 2.
  // For kClamped, slope_begin / slope_end are the end derivatives.
  // Throws std::invalid_argument on sizes, non-increasing knots or non-finite input.
  CubicSpline(std::vector<double> knots, std::vector<double> values, SplineEnd end,
              double slope_begin = 0.0, double slope_end = 0.0);

  double value(double t) const;
  double derivative(double t) const;
  double secondDerivative(double t) const;
  // Value, first and second derivative in one segment look-up.
  void evaluate(double t, double* value, double* first, double* second) const;

  double front() const { return knots_.front(); }
  double back() const { return knots_.back(); }
  const std::vector<double>& knots() const { return knots_; }
  bool empty() const { return knots_.empty(); }

 private:
  // Index of the segment [knots_[i], knots_[i+1]] holding t (clamped to the ends).
  std::size_t segment(double t) const;

  std::vector<double> knots_;
  // Per segment i: y = a + b h + c h^2 + d h^3 with h = t - knots_[i].
  std::vector<double> a_, b_, c_, d_;
};

}  // namespace mvpc::path
