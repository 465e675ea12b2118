#include "mvpc_testbed/planner/turn_rate_cap.h"

#include <algorithm>
#include <cmath>

namespace mvpc::planner {

TurnRateCap::TurnRateCap(const path::SplinePath& path, const scenario::Limits& limits, double dt)
    : path_(&path) {
  const double spacing = 0.01;  // m
  const int n = std::max(4, static_cast<int>(std::ceil(path.length() / spacing)));
  const double h = path.length() / n;
  std::vector<double> us(n + 1), abs_kappa(n + 1);
  for (int i = 0; i <= n; ++i) {
    us[i] = i * h;
    abs_kappa[i] = std::abs(path.curvature(us[i]));
  }
  // Sliding maximum of |kappa| over the window ahead, one window = s_max dt of path.
  const int window = std::max(1, static_cast<int>(std::ceil(limits.s_max * dt / h)));
  const double clip = 2.0 * limits.s_max;
  std::vector<double> cap(n + 1);
  for (int i = 0; i <= n; ++i) {
    double worst = 0.0;
    for (int j = i; j <= i + window; ++j) {
      const int idx = path.closed() ? j % n : std::min(j, n);
      worst = std::max(worst, abs_kappa[idx]);
    }
    cap[i] = worst > 0.0 ? std::min(clip, limits.omega_max / worst) : clip;
  }
  // Erode by one sample so the interpolant cannot overshoot above a true minimum.
  std::vector<double> eroded(cap);
  for (int i = 0; i <= n; ++i) {
    const int lo = path.closed() ? (i + n - 1) % n : std::max(0, i - 1);
    const int hi = path.closed() ? (i + 1) % n : std::min(n, i + 1);
    eroded[i] = std::min({cap[lo], cap[i], cap[hi]});
  }
  if (path.closed()) eroded[n] = eroded[0];
  binds_ = *std::min_element(eroded.begin(), eroded.end()) < limits.s_max;
  cap_ = path::CubicSpline(us, eroded,
                           path.closed() ? path::SplineEnd::kPeriodic : path::SplineEnd::kNotAKnot);
}

void TurnRateCap::evaluate(double u, double* value, double* first, double* second) const {
  cap_.evaluate(path_->wrap(u), value, first, second);
}

double TurnRateCap::value(double u) const { return cap_.value(path_->wrap(u)); }

}  // namespace mvpc::planner
