// Ipopt behind one door: every Ipopt option the planner uses is set here, and an
// NlpProblem (one robot's ProblemEvaluator, or the joint NLP) is handed to Ipopt through a
// thin TNLP adapter (src/planner/
// ipopt_adapter.h, the only other code that includes Ipopt). This header does not.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/nlp_problem.h"
#include "mvpc_testbed/planner/planner_options.h"

namespace mvpc::planner {

struct NlpResult {
  bool solved = false;  // Ipopt converged (to its tolerance or to the acceptable one)
  int iterations = 0;
  double objective = 0.0;
  std::vector<double> x;
  std::string status;        // Ipopt's verdict in words
  bool out_of_time = false;  // Ipopt stopped on its time limit
};

// Ipopt's max_cpu_time when no wall-clock budget applies (its own default).
constexpr double kNoTimeLimit = 1e6;

// Owns one Ipopt application (reused across solves); not thread-safe.
class IpoptRunner {
 public:
  IpoptRunner(LinearSolver linear_solver, double tolerance);
  ~IpoptRunner();
  IpoptRunner(const IpoptRunner&) = delete;
  IpoptRunner& operator=(const IpoptRunner&) = delete;

  // Solves from `start` (size problem.variables()) within max_iterations and max_seconds
  // (Ipopt's clock: wall time, src/planner/ipopt_clock.cpp).
  NlpResult solve(NlpProblem& problem, const std::vector<double>& start, int max_iterations,
                  double max_seconds);

  // Ipopt's derivative checker (first and second order) at `start`; its printed output.
  static std::string checkDerivatives(NlpProblem& problem, const std::vector<double>& start);

 private:
  struct Application;
  std::unique_ptr<Application> app_;
  LinearSolver linear_solver_;
};

}  // namespace mvpc::planner
