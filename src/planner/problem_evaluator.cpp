#include "mvpc_testbed/planner/problem_evaluator.h"

#include <algorithm>

namespace mvpc::planner {

ProblemEvaluator::ProblemEvaluator(const SpeedProfile& profile, VariableBounds bounds,
                                   double goal_u)
    : profile_(&profile),
      bounds_(std::move(bounds)),
      goal_u_(goal_u),
      point_(profile),
      objective_gradient_(profile.horizon(), 0.0) {
  MVPC_CHECK(bounds_.binary_lo.size() == bounds_.binary_hi.size());
  for (int k = 1; k <= profile.horizon(); ++k) {
    const AffineArc& a = profile.stepArc(k);
    for (std::size_t m = 0; m < a.w.size(); ++m) objective_gradient_[m] -= a.w[m];
  }
}

void ProblemEvaluator::addSet(std::unique_ptr<ConstraintSet> set) {
  MVPC_CHECK_MSG(set->binariesRead() <= bounds_.binaries(),
                 set->name() + " reads binary " + std::to_string(set->binariesRead() - 1) +
                     " but the problem has " + std::to_string(bounds_.binaries()));
  JacobianPattern count(set->rows(), variables(), nullptr, nullptr);
  set->jacobianPattern(*profile_, count);
  row_begin_.push_back(rows_);
  row_count_.push_back(set->rows());
  jacobian_begin_.push_back(jacobian_nonzeros_);
  rows_ += set->rows();
  jacobian_nonzeros_ += count.count();
  sets_.push_back(std::move(set));
}

void ProblemEvaluator::bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  bounds_.fill(*profile_, x_lo, x_hi);
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    MVPC_CHECK_MSG(sets_[i]->rows() == row_count_[i],
                   sets_[i]->name() + " changed its row count after it was added");
    sets_[i]->bounds(*profile_, g_lo + row_begin_[i], g_hi + row_begin_[i]);
  }
}

double ProblemEvaluator::objective() const {
  // sum_k (U - u(k)); the constant U H does not change the minimiser but keeps the
  // reported value the seed's "distance to goal".
  const double goal = goal_u_ < kInfinity ? goal_u_ : 0.0;
  double f = 0.0;
  for (int k = 1; k <= profile_->horizon(); ++k) f += goal - point_.stepU(k);
  return f;
}

void ProblemEvaluator::objectiveGradient(double* grad) const {
  std::fill(grad, grad + variables(), 0.0);
  std::copy(objective_gradient_.begin(), objective_gradient_.end(), grad);
}

void ProblemEvaluator::constraints(double* g) const {
  for (std::size_t i = 0; i < sets_.size(); ++i) sets_[i]->values(point_, g + row_begin_[i]);
}

void ProblemEvaluator::jacobianPattern(int* row, int* column) const {
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    const int begin = jacobian_begin_[i];
    JacobianPattern out(row_count_[i], variables(), row + begin, column + begin);
    sets_[i]->jacobianPattern(*profile_, out);
    for (int e = begin; e < begin + out.count(); ++e) row[e] += row_begin_[i];
  }
}

void ProblemEvaluator::jacobianValues(double* values) const {
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    const int begin = jacobian_begin_[i];
    const int expected =
        (i + 1 < sets_.size() ? jacobian_begin_[i + 1] : jacobian_nonzeros_) - begin;
    JacobianValues out(expected, values + begin);
    sets_[i]->jacobianValues(point_, out);
    MVPC_CHECK_MSG(out.count() == expected, sets_[i]->name() + " gave " +
                                                std::to_string(out.count()) + " of " +
                                                std::to_string(expected) + " Jacobian values");
  }
}

void ProblemEvaluator::hessianPattern(int* row, int* column) const {
  const int h = profile_->horizon();
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c <= r; ++c) {
      row[HessianAccumulator::lower(r, c)] = r;
      column[HessianAccumulator::lower(r, c)] = c;
    }
  }
  for (int b = 0; b < bounds_.binaries(); ++b) {
    row[h * (h + 1) / 2 + b] = h + b;
    column[h * (h + 1) / 2 + b] = h + b;
  }
}

void ProblemEvaluator::hessianValues(const double* lambda, double* values) const {
  std::fill(values, values + hessianNonZeros(), 0.0);
  HessianAccumulator out(profile_->horizon(), values);
  for (std::size_t i = 0; i < sets_.size(); ++i)
    sets_[i]->addHessian(point_, lambda + row_begin_[i], out);
}

}  // namespace mvpc::planner
