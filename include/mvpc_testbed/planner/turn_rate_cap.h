// The turn-rate bound omega = s kappa(u) (seed 4.3) as a smooth speed cap along a path
// (DESIGN.md): v_turn(u) <= omega_max / max |kappa| over [u, u + s_max dt], precomputed
// once per path as a C2 cubic spline so the planner's rows s <= v_turn(u) stay twice
// differentiable. It is built as a B-spline whose coefficients are local minima of the
// sampled cap, so it never rises above it between its knots (no interpolation overshoot)
// and is never negative; |kappa| is bounded on every 2 mm of path. Values far above s_max are
// clipped at 2 s_max, where the cap can never bind (s <= s_max is a bound of its own).
#pragma once

#include "mvpc_testbed/path/cubic_spline.h"
#include "mvpc_testbed/path/spline_path.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

class TurnRateCap {
 public:
  TurnRateCap() = default;
  TurnRateCap(const path::SplinePath& path, const scenario::Limits& limits, double dt);

  // False when the cap is above s_max everywhere: the constraint can be left out.
  bool binds() const { return binds_; }
  // Cap, first and second derivative at arc length u (wrapped on a closed path).
  void evaluate(double u, double* value, double* first, double* second) const;
  double value(double u) const;

 private:
  const path::SplinePath* path_ = nullptr;
  path::CubicSpline cap_;
  bool binds_ = false;
};

}  // namespace mvpc::planner
