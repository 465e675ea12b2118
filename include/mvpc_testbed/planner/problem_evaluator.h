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
#include "mvpc_testbed/planner/nlp_problem.h"

namespace mvpc::planner {

class ProblemEvaluator : public NlpProblem {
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
  int variables() const override { return profile_->horizon() + bounds_.binaries(); }
  int rows() const override { return rows_; }
  int jacobianNonZeros() const override { return jacobian_nonzeros_; }
  int hessianNonZeros() const override {
    return HessianAccumulator::entries(profile_->horizon(), bounds_.binaries());
  }
  const std::vector<std::unique_ptr<ConstraintSet>>& sets() const { return sets_; }
  int firstRow(std::size_t set) const { return row_begin_[set]; }

  void bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const override;
  void setPoint(const double* x) override { point_.set(x); }
  void samePoint(const double* x) override { point_.rebind(x); }
  // The profile at the point last set (the joint NLP reads its robots' samples here).
  const ProfilePoint& point() const { return point_; }
  double objective() const override;
  void objectiveGradient(double* grad) const override;
  void constraints(double* g) const override;
  void jacobianPattern(int* row, int* column) const override;
  void jacobianValues(double* values) const override;
  void hessianPattern(int* row, int* column) const override;
  void hessianValues(const double* lambda, double* values) const override;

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
