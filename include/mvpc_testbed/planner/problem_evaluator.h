// One speed-profile NLP, solver-free: the objective (the seed's summed distance to goal,
// 4.4/4.12), the variables' bounds and the registered constraint sets stacked in the
// order of registration. It answers what a solver asks — sizes, bounds, values,
// Jacobian, Hessian of the Lagrangian — and checks a returned point on its own
// (maxViolation). Adding a constraint family is one ConstraintSet and one add() call.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "mvpc_testbed/planner/constraint_set.h"
#include "mvpc_testbed/planner/constraint_sets.h"

namespace mvpc::planner {

class ProblemEvaluator {
 public:
  // goal_u: the path length U (kInfinity on a loop: the objective is then -sum u(k)).
  // `profile` must outlive the evaluator.
  ProblemEvaluator(const SpeedProfile& profile, VariableBounds bounds, double goal_u);
  ProblemEvaluator(const ProblemEvaluator&) = delete;
  ProblemEvaluator& operator=(const ProblemEvaluator&) = delete;

  // Registers a set (built complete: its rows are counted now); returns it, so that its
  // bounds may still change between solves.
  template <class Set>
  Set& add(std::unique_ptr<Set> set) {
    Set& added = *set;
    addSet(std::move(set));
    return added;
  }

  const SpeedProfile& profile() const { return *profile_; }
  const VariableBounds& variableBounds() const { return bounds_; }
  int variables() const { return profile_->horizon() + bounds_.binaries(); }
  int rows() const { return rows_; }
  int jacobianNonZeros() const { return jacobian_nonzeros_; }
  int hessianNonZeros() const {
    return HessianAccumulator::entries(profile_->horizon(), bounds_.binaries());
  }
  const std::vector<std::unique_ptr<ConstraintSet>>& sets() const { return sets_; }
  int firstRow(std::size_t set) const { return row_begin_[set]; }

  void bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const;
  // Every evaluation below reads the point last set (x must stay valid until then).
  void setPoint(const double* x) { point_.set(x); }
  void samePoint(const double* x) { point_.rebind(x); }  // the values of the last setPoint
  double objective() const;
  void objectiveGradient(double* grad) const;
  void constraints(double* g) const;
  void jacobianPattern(int* row, int* column) const;
  void jacobianValues(double* values) const;
  void hessianPattern(int* row, int* column) const;
  // sum_i lambda[i] g_i''(x), lower triangle (the objective is linear).
  void hessianValues(const double* lambda, double* values) const;

  // Largest violation of any bound or row at x (0 when feasible); sets the point to x.
  double maxViolation(const std::vector<double>& x);

 private:
  void addSet(std::unique_ptr<ConstraintSet> set);

  const SpeedProfile* profile_;
  VariableBounds bounds_;
  double goal_u_;
  ProfilePoint point_;
  std::vector<double> objective_gradient_;
  std::vector<std::unique_ptr<ConstraintSet>> sets_;
  std::vector<int> row_begin_, row_count_, jacobian_begin_;
  int rows_ = 0, jacobian_nonzeros_ = 0;
};

}  // namespace mvpc::planner
