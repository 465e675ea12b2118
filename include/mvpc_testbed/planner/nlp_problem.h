// What a solver asks of a smooth NLP: sizes, bounds, values, the Jacobian and the
// Lagrangian's Hessian at the point last set. One robot's speed-profile NLP
// (ProblemEvaluator) and the joint NLP over every robot (JointProblem) both answer it, so
// IpoptRunner solves and derivative-checks either. Nothing here includes Ipopt.
#pragma once

#include <vector>

namespace mvpc::planner {

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;

  virtual int variables() const = 0;
  virtual int rows() const = 0;
  virtual int jacobianNonZeros() const = 0;
  virtual int hessianNonZeros() const = 0;

  virtual void bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const = 0;
  // Every evaluation below reads the point last set (x must stay valid until then).
  virtual void setPoint(const double* x) = 0;
  virtual void samePoint(const double* x) = 0;  // the values of the last setPoint
  virtual double objective() const = 0;
  virtual void objectiveGradient(double* grad) const = 0;
  virtual void constraints(double* g) const = 0;
  virtual void jacobianPattern(int* row, int* column) const = 0;
  virtual void jacobianValues(double* values) const = 0;
  virtual void hessianPattern(int* row, int* column) const = 0;
  // sum_i lambda[i] g_i''(x), lower triangle (the objectives are linear).
  virtual void hessianValues(const double* lambda, double* values) const = 0;

  // Largest violation of any bound or row at x (0 when feasible); sets the point to x.
  double maxViolation(const std::vector<double>& x);
};

}  // namespace mvpc::planner
