#include "mvpc_testbed/planner/turn_rate_cap.h"

#include <algorithm>
#include <cmath>

namespace mvpc::planner {

namespace {

constexpr double kKnotSpacing = 0.01;  // m, knots of the cap's spline
constexpr int kFinePerKnot = 5;        // curvature samples per knot interval (2 mm)

// |d3 ps / du3| just ahead of u (ahead = 1) or just behind it (-1): p'' is linear within a
// piece of the path, so its difference quotient over a short step is exact.
double thirdDerivative(const path::SplinePath& path, double u, double ahead) {
  const double step = 1e-6 * ahead;  // m
  return (path.sample(u + step).second - path.sample(u).second).norm() / std::abs(step);
}

}  // namespace

TurnRateCap::TurnRateCap(const path::SplinePath& path, const scenario::Limits& limits, double dt)
    : path_(&path) {
  const bool closed = path.closed();
  const int n = std::max(4, static_cast<int>(std::ceil(path.length() / kKnotSpacing)));
  const double h = path.length() / n;
  const int nf = n * kFinePerKnot;
  const double hf = h / kFinePerKnot;
  const auto wrapped = [nf](int f) { return ((f % nf) + nf) % nf; };
  // A bound of |kappa| over each fine interval [u_f, u_f+1]: at unit speed kappa =
  // x'y'' - y'x'' has |kappa'| = |x'y''' - y'x'''| <= |p'''|, so |kappa| there is at most
  // (|kappa_f| + |kappa_f+1| + |p'''| hf) / 2 — exact where the interval holds at most one
  // knot of the path (p''' is constant within a piece).
  std::vector<double> interval_kappa(nf);
  for (int f = 0; f < nf; ++f) {
    // Within [0, U] (rounding would put the last end past it, where the path goes straight).
    const double lo = f * hf, hi = f + 1 == nf ? path.length() : (f + 1) * hf;
    const double slope = std::max(thirdDerivative(path, lo, 1.0), thirdDerivative(path, hi, -1.0));
    interval_kappa[f] =
        0.5 * (std::abs(path.curvature(lo)) + std::abs(path.curvature(hi)) + slope * hf);
  }
  // Beyond an open path's ends it goes straight on (and u <= U anyway).
  const auto interval = [&](int f) {
    if (closed) return interval_kappa[wrapped(f)];
    return f < 0 || f >= nf ? 0.0 : interval_kappa[f];
  };
  // The cap for every u within one fine sample of u_f: omega_max over the largest |kappa| in
  // [u_f - hf, u_f + hf + s_max dt], which holds each of their windows [u, u + s_max dt].
  const int window = static_cast<int>(std::ceil(limits.s_max * dt / hf));
  const double clip = 2.0 * limits.s_max;
  std::vector<double> fine_cap(nf + 1);
  for (int f = 0; f <= nf; ++f) {
    double worst = 0.0;
    for (int j = f - 1; j <= f + window; ++j) worst = std::max(worst, interval(j));
    fine_cap[f] = worst > 0.0 ? std::min(clip, limits.omega_max / worst) : clip;
  }
  // The cap is the uniform cubic B-spline sum_i c_i B_i(u), B_i >= 0 supported on
  // [u_{i-2}, u_{i+2}] and summing to 1, with c_i the least fine cap over that support: at
  // every u it is a convex combination of coefficients each below the fine cap near u, so
  // it never exceeds it (no interpolation overshoot) and is never negative.
  const auto coefficient = [&](int i) {
    double c = clip;
    for (int f = (i - 2) * kFinePerKnot; f <= (i + 2) * kFinePerKnot; ++f)
      c = std::min(c, fine_cap[closed ? wrapped(f) : std::clamp(f, 0, nf)]);
    return c;
  };
  std::vector<double> c(n + 3);  // c[i + 1] = c_i, i = -1..n+1
  for (int i = -1; i <= n + 1; ++i) c[i + 1] = coefficient(i);
  // The same C2 cubic, as the spline interpolating its knot values (c_{i-1} + 4 c_i +
  // c_{i+1}) / 6 with its end slopes (c_{i+1} - c_{i-1}) / (2 h) (periodic on a loop).
  std::vector<double> us(n + 1), values(n + 1);
  for (int i = 0; i <= n; ++i) {
    us[i] = i * h;
    values[i] = (c[i] + 4.0 * c[i + 1] + c[i + 2]) / 6.0;
  }
  if (closed) values[n] = values[0];
  // Never below its least coefficient, so at or above s_max everywhere when that is.
  binds_ = *std::min_element(c.begin(), c.end()) < limits.s_max;
  cap_ = closed ? path::CubicSpline(us, values, path::SplineEnd::kPeriodic)
                : path::CubicSpline(us, values, path::SplineEnd::kClamped,
                                    (c[2] - c[0]) / (2.0 * h), (c[n + 2] - c[n]) / (2.0 * h));
}

void TurnRateCap::evaluate(double u, double* value, double* first, double* second) const {
  cap_.evaluate(path_->wrap(u), value, first, second);
}

double TurnRateCap::value(double u) const { return cap_.value(path_->wrap(u)); }

}  // namespace mvpc::planner
