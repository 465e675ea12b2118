#include "mvpc_testbed/planner/constraint_sets.h"

#include <algorithm>

namespace mvpc::planner {

void VariableBounds::fill(const SpeedProfile& profile, double* lo, double* hi) const {
  const int h = profile.horizon();
  for (int i = 0; i < h; ++i) {
    lo[i] = 0.0;
    hi[i] = s_max;
  }
  if (turn_cap != nullptr)
    hi[0] = std::min(hi[0], std::max(0.0, turn_cap->value(profile.startU())));
  if (end_at_rest) hi[h - 1] = 0.0;
  for (int c = 0; c < binaries(); ++c) {
    lo[h + c] = binary_lo[c];
    hi[h + c] = binary_hi[c];
  }
}

// ---- acceleration ------------------------------------------------------------------------

AccelerationSet::AccelerationSet(int horizon, double a_min, double a_max)
    : ConstraintSet("acceleration"), horizon_(horizon), a_min_(a_min), a_max_(a_max) {}

void AccelerationSet::bounds(const SpeedProfile& profile, double* lo, double* hi) const {
  const double dv_lo = a_min_ * profile.dt(), dv_hi = a_max_ * profile.dt();
  // Row 1 is s(1) alone: s(0) is the known start speed.
  lo[0] = profile.startS() + dv_lo;
  hi[0] = profile.startS() + dv_hi;
  for (int k = 1; k < horizon_; ++k) {
    lo[k] = dv_lo;
    hi[k] = dv_hi;
  }
}

void AccelerationSet::values(const ProfilePoint& at, double* g) const {
  const double* x = at.x();
  g[0] = x[0];
  for (int k = 1; k < horizon_; ++k) g[k] = x[k] - x[k - 1];
}

void AccelerationSet::jacobianPattern(const SpeedProfile&, JacobianPattern& out) const {
  out.add(0, 0);
  for (int k = 1; k < horizon_; ++k) {
    out.add(k, k - 1);
    out.add(k, k);
  }
}

void AccelerationSet::jacobianValues(const ProfilePoint&, JacobianValues& out) const {
  out.add(1.0);
  for (int k = 1; k < horizon_; ++k) {
    out.add(-1.0);
    out.add(1.0);
  }
}

// ---- arc length at the step instants: goal and resting gap -------------------------------

StepArcRows::StepArcRows(std::string name, int first_step, int last_step)
    : ConstraintSet(std::move(name)), first_(first_step), last_(last_step) {}

void StepArcRows::values(const ProfilePoint& at, double* g) const {
  for (int k = first_; k <= last_; ++k) g[k - first_] = at.stepU(k) - at.profile().stepArc(k).c0;
}

void StepArcRows::jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const {
  for (int k = first_; k <= last_; ++k) {
    for (std::size_t m = 0; m < profile.stepArc(k).w.size(); ++m)
      out.add(k - first_, static_cast<int>(m));
  }
}

void StepArcRows::jacobianValues(const ProfilePoint& at, JacobianValues& out) const {
  for (int k = first_; k <= last_; ++k) {
    for (double w : at.profile().stepArc(k).w) out.add(w);
  }
}

GoalProgressSet::GoalProgressSet(int horizon, double goal_u)
    : StepArcRows("goal progress", 1, horizon - 1), goal_u_(goal_u) {}

void GoalProgressSet::bounds(const SpeedProfile& profile, double* lo, double* hi) const {
  for (int k = first_; k <= last_; ++k) {
    lo[k - first_] = -kInfinity;
    hi[k - first_] = goal_u_ - profile.stepArc(k).c0;
  }
}

RestingGapSet::RestingGapSet(int horizon, double goal_u)
    : StepArcRows("resting gap", horizon, horizon), goal_u_(goal_u) {}

void RestingGapSet::setWindow(double lo, double hi) {
  lo_ = lo;
  hi_ = hi;
}

void RestingGapSet::bounds(const SpeedProfile& profile, double* lo, double* hi) const {
  const double c0 = profile.stepArc(last_).c0;
  lo[0] = lo_ > -kInfinity ? lo_ - c0 : -kInfinity;
  hi[0] = std::min(goal_u_, hi_) - c0;
}

// ---- turn-rate cap ------------------------------------------------------------------------

TurnRateCapSet::TurnRateCapSet(int horizon, const TurnRateCap& cap)
    : ConstraintSet("turn-rate cap"), cap_(&cap) {
  // Step k's end speed against the cap at its start (k = 2..H; k = 1 is a variable bound),
  // then its start speed s(k-1) against the same cap (k = 2..H, i.e. s(k) <= v_turn(u(k))
  // for k = 1..H-1; s(0) is the given start state): both ends of every step under the cap
  // of the arc that step travels (docs/planner.md "Constraints over the whole step").
  for (int k = 2; k <= horizon; ++k) rows_.push_back({k, k - 1});
  for (int k = 1; k < horizon; ++k) rows_.push_back({k, k});
}

void TurnRateCapSet::bounds(const SpeedProfile&, double* lo, double* hi) const {
  for (int r = 0; r < rows(); ++r) {
    lo[r] = -kInfinity;
    hi[r] = 0.0;
  }
}

// Row r: s(speed) - v_turn(u(arc)) <= 0.
void TurnRateCapSet::values(const ProfilePoint& at, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r)
    g[r] = at.speed(rows_[r].speed) - cap_->value(at.stepU(rows_[r].arc));
}

// d/ds = e_speed - v_turn'(u) w(arc). When arc == speed, u(k) reads s(k) itself: the
// speed's entry is folded into w's, so no (row, column) pair is listed twice.
namespace {
bool arcReadsSpeed(const SpeedProfile& profile, int arc, int speed) {
  return static_cast<int>(profile.stepArc(arc).w.size()) > speedColumn(speed);
}
}  // namespace

void TurnRateCapSet::jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const int row = static_cast<int>(r);
    for (std::size_t m = 0; m < profile.stepArc(rows_[r].arc).w.size(); ++m)
      out.add(row, static_cast<int>(m));
    if (!arcReadsSpeed(profile, rows_[r].arc, rows_[r].speed))
      out.add(row, speedColumn(rows_[r].speed));
  }
}

void TurnRateCapSet::jacobianValues(const ProfilePoint& at, JacobianValues& out) const {
  for (const Row& row : rows_) {
    double v = 0.0, dv = 0.0, ddv = 0.0;
    cap_->evaluate(at.stepU(row.arc), &v, &dv, &ddv);
    const std::vector<double>& w = at.profile().stepArc(row.arc).w;
    for (std::size_t m = 0; m < w.size(); ++m)
      out.add(-dv * w[m] + (static_cast<int>(m) == speedColumn(row.speed) ? 1.0 : 0.0));
    if (!arcReadsSpeed(at.profile(), row.arc, row.speed)) out.add(1.0);
  }
}

// d2/ds2 = -v_turn''(u) w w^T.
void TurnRateCapSet::addHessian(const ProfilePoint& at, const double* lambda,
                                HessianAccumulator& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    if (lambda[r] == 0.0) continue;
    double v = 0.0, dv = 0.0, ddv = 0.0;
    cap_->evaluate(at.stepU(rows_[r].arc), &v, &dv, &ddv);
    out.addOuter(at.profile().stepArc(rows_[r].arc).w, -lambda[r] * ddv);
  }
}

// ---- distance to another robot's planned point ---------------------------------------------

int DistanceRows::addRow(const Row& row) {
  rows_.push_back(row);
  return static_cast<int>(rows_.size()) - 1;
}

void DistanceRows::bounds(const SpeedProfile&, double* lo, double* hi) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    lo[r] = rows_[r].lo;
    hi[r] = rows_[r].hi;
  }
}

void DistanceRows::values(const ProfilePoint& at, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r)
    g[r] = squaredDistance(at.sample(rows_[r].sample), rows_[r].target);
}

void DistanceRows::jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r)
    addSquaredDistancePattern(profile, static_cast<int>(r), rows_[r].sample, out);
}

void DistanceRows::jacobianValues(const ProfilePoint& at, JacobianValues& out) const {
  for (const Row& row : rows_) addSquaredDistanceJacobian(at, row.sample, row.target, out);
}

void DistanceRows::addHessian(const ProfilePoint& at, const double* lambda,
                              HessianAccumulator& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    if (lambda[r] == 0.0) continue;
    addSquaredDistanceHessian(at, rows_[r].sample, rows_[r].target, lambda[r], out);
  }
}

int PairSafetySet::add(int sample, const Eigen::Vector2d& target, double d_eff) {
  return addRow({sample, target, d_eff * d_eff, kInfinity});
}

void PairSafetySet::bindLink(int row, double eta) {
  MVPC_CHECK_MSG(row >= 0 && row < rows(), "no safety row " + std::to_string(row));
  rows_[row].hi = eta * eta;
}

void LinkDistanceSet::add(int sample, const Eigen::Vector2d& target, double eta) {
  addRow({sample, target, -kInfinity, eta * eta});
}

// ---- big-M relaxed link ---------------------------------------------------------------------

// Row: |p - q|^2 - (M (1 - C) + eta)^2 <= 0.
void BigMLinkSet::add(int sample, const Eigen::Vector2d& target, int binary, double big_m,
                      double eta) {
  MVPC_CHECK(binary >= 0);
  rows_.push_back({sample, target, binary, big_m, eta});
}

int BigMLinkSet::binariesRead() const {
  int n = 0;
  for (const Row& row : rows_) n = std::max(n, row.binary + 1);
  return n;
}

void BigMLinkSet::bounds(const SpeedProfile&, double* lo, double* hi) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    lo[r] = -kInfinity;
    hi[r] = 0.0;
  }
}

void BigMLinkSet::values(const ProfilePoint& at, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    const double radius = bigMRadius(row.big_m, row.eta, at.binary(row.binary));
    g[r] = squaredDistance(at.sample(row.sample), row.target) - radius * radius;
  }
}

void BigMLinkSet::jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    addSquaredDistancePattern(profile, static_cast<int>(r), rows_[r].sample, out);
    out.add(static_cast<int>(r), binaryColumn(profile, rows_[r].binary));
  }
}

void BigMLinkSet::jacobianValues(const ProfilePoint& at, JacobianValues& out) const {
  for (const Row& row : rows_) {
    addSquaredDistanceJacobian(at, row.sample, row.target, out);
    const double radius = bigMRadius(row.big_m, row.eta, at.binary(row.binary));
    out.add(2.0 * row.big_m * radius);
  }
}

void BigMLinkSet::addHessian(const ProfilePoint& at, const double* lambda,
                             HessianAccumulator& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const double l = lambda[r];
    if (l == 0.0) continue;
    const Row& row = rows_[r];
    addSquaredDistanceHessian(at, row.sample, row.target, l, out);
    out.addBinaryDiagonal(row.binary, -l * 2.0 * row.big_m * row.big_m);
  }
}

// ---- link count -----------------------------------------------------------------------------

void LinkCountSet::add(const std::vector<int>& binaries, double rhs) {
  for (int b : binaries) MVPC_CHECK(b >= 0);
  rows_.push_back({binaries, rhs});
}

int LinkCountSet::binariesRead() const {
  int n = 0;
  for (const Row& row : rows_) {
    for (int b : row.binaries) n = std::max(n, b + 1);
  }
  return n;
}

void LinkCountSet::bounds(const SpeedProfile&, double* lo, double* hi) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    lo[r] = rows_[r].rhs;
    hi[r] = kInfinity;
  }
}

void LinkCountSet::values(const ProfilePoint& at, double* g) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    double sum = 0.0;
    for (int b : rows_[r].binaries) sum += at.binary(b);
    g[r] = sum;
  }
}

void LinkCountSet::jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (int b : rows_[r].binaries) out.add(static_cast<int>(r), binaryColumn(profile, b));
  }
}

void LinkCountSet::jacobianValues(const ProfilePoint&, JacobianValues& out) const {
  for (const Row& row : rows_) {
    for (std::size_t j = 0; j < row.binaries.size(); ++j) out.add(1.0);
  }
}

}  // namespace mvpc::planner
