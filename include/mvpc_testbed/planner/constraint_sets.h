// The planner's constraint families (DESIGN.md "The problem, exactly"), one class each,
// and the variables' bounds, in one place. ProblemBuilder registers them in this order:
//
//   AccelerationSet   a_min dt <= s(k) - s(k-1) <= a_max dt, k = 1..H              (4.11)
//   GoalProgressSet   u(k) <= U, k = 1..H-1 (open paths)                           (4.7)
//   RestingGapSet     gap_lo <= u(H) <= min(U, gap_hi): where the plan comes to rest
//   TurnRateCapSet    s(k) <= v_turn(u(k-1)), k = 2..H; s(k) <= v_turn(u(k)),      (4.3)
//                     k = 1..H-1: both end speeds of a step under its arc's cap
//   PairSafetySet     |p - q_j|^2 >= d_eff^2 at the samples                        (4.13*)
//   LinkDistanceSet   |p - q_j|^2 <= eta_d^2 for a link fixed at an instant        (4.14, C = 1)
//   BigMLinkSet       |p - q_j|^2 <= (M (1 - C) + eta_d)^2, C relaxed              (4.14 as 4.17)
//   LinkCountSet      sum_j C_j(k) >= n_conn (minus the fixed links)               (4.15)
//
// A fixed link at an instant with a safety row is that row's upper bound (one two-sided
// row: PairSafetySet::bindLink), elsewhere a LinkDistanceSet row. Committed links — the
// ones earlier robots' new plans count on — are fixed links.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mvpc_testbed/planner/constraint_set.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"

namespace mvpc::planner {

// Every variable's bounds: 0 = s_min <= s(k) <= s_max (4.10); s(1) <= v_turn(u(0)) — the
// first step's turn-rate cap, a bound because u(0) is known; s(H) = 0 when plans end at
// rest; and each binary C(b) in [binary_lo[b], binary_hi[b]] ([0, 1] relaxed, 0 or 1
// fixed by a branch-and-bound node).
struct VariableBounds {
  double s_max = 0.0;
  const TurnRateCap* turn_cap = nullptr;  // null: no turn-rate constraint
  bool end_at_rest = true;
  std::vector<double> binary_lo, binary_hi;

  int binaries() const { return static_cast<int>(binary_lo.size()); }
  void fill(const SpeedProfile& profile, double* lo, double* hi) const;
};

class AccelerationSet : public ConstraintSet {
 public:
  AccelerationSet(int horizon, double a_min, double a_max);
  int rows() const override { return horizon_; }
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;

 private:
  int horizon_;
  double a_min_, a_max_;
};

// Rows u(k) - c0(k) of the listed step instants: linear in the speeds.
class StepArcRows : public ConstraintSet {
 public:
  StepArcRows(std::string name, int first_step, int last_step);
  int rows() const override { return last_ - first_ + 1; }
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;

 protected:
  int first_, last_;
};

class GoalProgressSet : public StepArcRows {
 public:
  GoalProgressSet(int horizon, double goal_u);
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;

 private:
  double goal_u_;
};

// The window [lo, hi] of u(H) changes between solves of one problem (one gap after the
// other); the default is the goal bound alone.
class RestingGapSet : public StepArcRows {
 public:
  RestingGapSet(int horizon, double goal_u);
  void setWindow(double lo, double hi);
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;

 private:
  double goal_u_, lo_ = -kInfinity, hi_ = kInfinity;
};

// Speed is linear within a step, so over step k it is at most max(s(k-1), s(k)), and the
// arc travelled lies in [u(k-1), u(k-1) + s_max dt], the window v_turn(u(k-1)) covers:
// bounding both end speeds by it keeps s |kappa| <= omega_max at every instant of the step
// (docs/planner.md "Constraints over the whole step").
class TurnRateCapSet : public ConstraintSet {
 public:
  TurnRateCapSet(int horizon, const TurnRateCap& cap);
  int rows() const override { return static_cast<int>(rows_.size()); }  // 2 (H - 1)
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;
  void addHessian(const ProfilePoint& at, const double* lambda,
                  HessianAccumulator& out) const override;

 private:
  struct Row {
    int speed;  // k of s(k)
    int arc;    // i of u(i), >= 1 (u(0) is known: s(1)'s cap is a variable bound)
  };
  const TurnRateCap* cap_;
  std::vector<Row> rows_;
};

// Rows lo <= |ps(u(sample)) - target|^2 <= hi, for the families that bound the distance to
// another robot's planned point.
class DistanceRows : public ConstraintSet {
 public:
  using ConstraintSet::ConstraintSet;
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;
  void addHessian(const ProfilePoint& at, const double* lambda,
                  HessianAccumulator& out) const override;

 protected:
  struct Row {
    int sample;
    Eigen::Vector2d target;
    double lo, hi;
  };
  int addRow(const Row& row);
  std::vector<Row> rows_;
};

class PairSafetySet : public DistanceRows {
 public:
  PairSafetySet() : DistanceRows("pair safety") {}
  // Returns the row.
  int add(int sample, const Eigen::Vector2d& target, double d_eff);
  // A link fixed at the row's instant: the same row also keeps |p - q| <= eta.
  void bindLink(int row, double eta);
};

class LinkDistanceSet : public DistanceRows {
 public:
  LinkDistanceSet() : DistanceRows("link distance") {}
  void add(int sample, const Eigen::Vector2d& target, double eta);
};

// The radius M (1 - C) + eta_d of a big-M link row (4.17) at the relaxed binary C: eta_d
// when the link is chosen, M (a bound of the distance wherever the robots can be) more
// when not. Its derivative in C is -M.
inline double bigMRadius(double big_m, double eta, double c) { return big_m * (1.0 - c) + eta; }

class BigMLinkSet : public ConstraintSet {
 public:
  BigMLinkSet() : ConstraintSet("big-M link") {}
  // big_m: a bound of |p - q| wherever the robot can be, so C = 0 leaves the row slack.
  void add(int sample, const Eigen::Vector2d& target, int binary, double big_m, double eta);
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;
  void addHessian(const ProfilePoint& at, const double* lambda,
                  HessianAccumulator& out) const override;
  int binariesRead() const override;

 private:
  struct Row {
    int sample;
    Eigen::Vector2d target;
    int binary;
    double big_m, eta;
  };
  std::vector<Row> rows_;
};

class LinkCountSet : public ConstraintSet {
 public:
  LinkCountSet() : ConstraintSet("link count") {}
  // sum of C(binaries) >= rhs.
  void add(const std::vector<int>& binaries, double rhs);
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(const SpeedProfile& profile, double* lo, double* hi) const override;
  void values(const ProfilePoint& at, double* g) const override;
  void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const override;
  void jacobianValues(const ProfilePoint& at, JacobianValues& out) const override;
  int binariesRead() const override;

 private:
  struct Row {
    std::vector<int> binaries;
    double rhs;
  };
  std::vector<Row> rows_;
};

}  // namespace mvpc::planner
