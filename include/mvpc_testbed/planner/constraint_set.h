// The speed-profile NLP's building blocks (DESIGN.md "The problem, exactly"). Variables
// x = [s(1..H), C(0..nc-1)]: the speeds at the step instants and the relaxed connectivity
// binaries still free in a branch-and-bound node. Every arc length a constraint reads is
// affine in the speeds, u = c0 + w . s (speed linear within a step), so the only
// nonlinearity is the path ps(u) (and the turn-rate cap v_turn(u)).
//
// A constraint family is one ConstraintSet: it owns its rows — how many, their bounds,
// values, Jacobian (pattern and values, listed in the same order) and their part of the
// Lagrangian's Hessian. ProblemEvaluator (problem_evaluator.h) stacks the registered sets;
// no set knows its row offset, and none of this includes Ipopt.
#pragma once

#include <string>
#include <vector>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/path/spline_path.h"

namespace mvpc::planner {

constexpr double kInfinity = 1e20;  // Ipopt's default nlp_upper_bound_inf: no bound

// u = c0 + sum_m w[m] s(m+1).
struct AffineArc {
  double c0 = 0.0;
  std::vector<double> w;

  double at(const double* x) const {
    double u = c0;
    for (std::size_t m = 0; m < w.size(); ++m) u += w[m] * x[m];
    return u;
  }
};

// The arc lengths the speeds determine: H steps of dt from (start_u, start_s), each
// sampled at `samples_per_step` instants f dt, f = j / m (j = 1..m; the last one is the
// step instant k itself).
class SpeedProfile {
 public:
  SpeedProfile(const path::SplinePath& path, int horizon, double dt, double start_u, double start_s,
               int samples_per_step);

  const path::SplinePath& path() const { return *path_; }
  int horizon() const { return horizon_; }
  double dt() const { return dt_; }
  double startU() const { return start_u_; }
  double startS() const { return start_s_; }
  int samplesPerStep() const { return samples_per_step_; }
  int sampleCount() const { return static_cast<int>(samples_.size()); }

  // Sample j (1..m) of step k (1..H), and the one at the step instant k.
  int sampleOf(int k, int j) const { return (k - 1) * samples_per_step_ + (j - 1); }
  int instantSample(int k) const { return sampleOf(k, samples_per_step_); }
  const AffineArc& sampleArc(int i) const { return samples_[i]; }
  const AffineArc& stepArc(int k) const { return samples_[instantSample(k)]; }  // u(k)

 private:
  const path::SplinePath* path_;
  int horizon_, samples_per_step_;
  double dt_, start_u_, start_s_;
  std::vector<AffineArc> samples_;
};

// The profile at one point x: the arc length of every sample and the path there.
class ProfilePoint {
 public:
  // x must stay valid while the point is read (it is the solver's current iterate).
  explicit ProfilePoint(const SpeedProfile& profile);
  // The speeds s(1..H) at x and the binaries after them; or, in the joint NLP, where the
  // binaries of every robot are (`binaries`).
  void set(const double* x) { set(x, x + profile_->horizon()); }
  void set(const double* x, const double* binaries);
  // The same values as the last set(), at another address.
  void rebind(const double* x) { rebind(x, x + profile_->horizon()); }
  void rebind(const double* x, const double* binaries) {
    x_ = x;
    binaries_ = binaries;
  }

  const SpeedProfile& profile() const { return *profile_; }
  const double* x() const { return x_; }
  double speed(int k) const { return x_[k - 1]; }  // s(k), k = 1..H
  double binary(int b) const { return binaries_[b]; }
  double stepU(int k) const { return sample_u_[profile_->instantSample(k)]; }  // u(k)
  const path::PathSample& sample(int i) const { return sample_path_[i]; }

 private:
  const SpeedProfile* profile_;
  const double* x_ = nullptr;
  const double* binaries_ = nullptr;
  std::vector<double> sample_u_;
  std::vector<path::PathSample> sample_path_;
};

// Column of variable s(k) and of binary C(b).
inline int speedColumn(int k) { return k - 1; }
inline int binaryColumn(const SpeedProfile& p, int b) { return p.horizon() + b; }

// A set's Jacobian entries, rows counted within the set. jacobianPattern lists (row,
// column) once per solve; jacobianValues then gives the values in the same order.
class JacobianPattern {
 public:
  JacobianPattern(int rows, int columns, int* row_out, int* column_out)
      : rows_(rows), columns_(columns), row_out_(row_out), column_out_(column_out) {}
  void add(int row, int column) {
    MVPC_CHECK_MSG(row >= 0 && row < rows_ && column >= 0 && column < columns_,
                   "Jacobian entry (" + std::to_string(row) + ", " + std::to_string(column) +
                       ") outside " + std::to_string(rows_) + " x " + std::to_string(columns_));
    if (row_out_ != nullptr) {
      row_out_[count_] = row;
      column_out_[count_] = column;
    }
    ++count_;
  }
  int count() const { return count_; }

 private:
  int rows_, columns_;
  int* row_out_;
  int* column_out_;
  int count_ = 0;
};

class JacobianValues {
 public:
  JacobianValues(int expected, double* out) : expected_(expected), out_(out) {}
  void add(double value) {
    MVPC_CHECK_MSG(count_ < expected_, "more Jacobian values than pattern entries");
    out_[count_++] = value;
  }
  int count() const { return count_; }

 private:
  int expected_;
  double* out_;
  int count_ = 0;
};

// The Lagrangian's Hessian, lower triangle: every pair of speeds (dense — each arc
// length depends on all earlier speeds) and the diagonal of the binaries. Every family's
// curvature fits this pattern.
class HessianAccumulator {
 public:
  HessianAccumulator(int horizon, double* values) : horizon_(horizon), values_(values) {}
  static int entries(int horizon, int binaries) { return horizon * (horizon + 1) / 2 + binaries; }
  static int lower(int r, int c) { return r * (r + 1) / 2 + c; }  // speed block, c <= r

  // scale w w^T on the speeds s(1..w.size()).
  void addOuter(const std::vector<double>& w, double scale) {
    for (std::size_t r = 0; r < w.size(); ++r) {
      const double wr = scale * w[r];
      for (std::size_t c = 0; c <= r; ++c)
        values_[lower(static_cast<int>(r), static_cast<int>(c))] += wr * w[c];
    }
  }
  void addBinaryDiagonal(int b, double value) {
    values_[horizon_ * (horizon_ + 1) / 2 + b] += value;
  }

 private:
  int horizon_;
  double* values_;
};

// A row over |ps(u(sample)) - q|^2, u = c0 + w . s: its value, its Jacobian entries
// (pattern, then values, in the same order) and `weight` times its curvature. By the chain
// rule, with ps' the unit tangent: d/ds_m = 2 (ps - q) . ps' w_m and d2/ds_m ds_n =
// 2 (|ps'|^2 + (ps - q) . ps'') w_m w_n.
double squaredDistance(const path::PathSample& p, const Eigen::Vector2d& q);
// d|ps - q|^2 / du = 2 (ps - q) . ps', and d2/du2 = 2 (|ps'|^2 + (ps - q) . ps'').
double squaredDistanceSlope(const path::PathSample& p, const Eigen::Vector2d& q);
double squaredDistanceCurvature(const path::PathSample& p, const Eigen::Vector2d& q);
// Columns first_column + m for the speeds s(m+1) the sample reads (the joint NLP places
// each robot's speeds at its own offset).
void addSquaredDistancePattern(const SpeedProfile& profile, int row, int sample,
                               JacobianPattern& out, int first_column = 0);
void addSquaredDistanceJacobian(const ProfilePoint& at, int sample, const Eigen::Vector2d& q,
                                JacobianValues& out);
void addSquaredDistanceHessian(const ProfilePoint& at, int sample, const Eigen::Vector2d& q,
                               double weight, HessianAccumulator& out);

// One constraint family: rows lo <= g(x) <= hi. Rows are numbered within the set; the
// evaluator places them. Ipopt asks for the pattern once per solve (jacobianPattern, with
// no point) and for everything else at its iterates.
class ConstraintSet {
 public:
  explicit ConstraintSet(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintSet() = default;
  const std::string& name() const { return name_; }

  virtual int rows() const = 0;
  virtual void bounds(const SpeedProfile& profile, double* lo, double* hi) const = 0;
  virtual void values(const ProfilePoint& at, double* g) const = 0;
  virtual void jacobianPattern(const SpeedProfile& profile, JacobianPattern& out) const = 0;
  virtual void jacobianValues(const ProfilePoint& at, JacobianValues& out) const = 0;
  // Adds sum_i lambda[i] g_i''(x). Linear rows have none (the default).
  virtual void addHessian(const ProfilePoint& at, const double* lambda,
                          HessianAccumulator& out) const {
    (void)at;
    (void)lambda;
    (void)out;
  }
  // How many binaries the rows read (largest index + 1): the evaluator checks they exist.
  virtual int binariesRead() const { return 0; }

 private:
  std::string name_;
};

}  // namespace mvpc::planner
