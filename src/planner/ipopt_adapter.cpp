#include "ipopt_adapter.h"

#include <algorithm>

namespace mvpc::planner {

using Ipopt::Index;
using Ipopt::Number;

IpoptAdapter::IpoptAdapter(NlpProblem& problem, const std::vector<double>& start)
    : problem_(problem), start_(start) {
  MVPC_CHECK_MSG(static_cast<int>(start.size()) == problem.variables(),
                 "start point of size " + std::to_string(start.size()) + " for " +
                     std::to_string(problem.variables()) + " variables");
}

bool IpoptAdapter::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                                IndexStyleEnum& index_style) {
  n = problem_.variables();
  m = problem_.rows();
  nnz_jac_g = problem_.jacobianNonZeros();
  nnz_h_lag = problem_.hessianNonZeros();
  index_style = C_STYLE;
  return true;
}

bool IpoptAdapter::get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                                   Number* g_u) {
  problem_.bounds(x_l, x_u, g_l, g_u);
  return true;
}

bool IpoptAdapter::get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                                      Number*) {
  std::copy(start_.begin(), start_.end(), x);
  return true;
}

bool IpoptAdapter::eval_f(Index, const Number* x, bool new_x, Number& obj_value) {
  at(x, new_x);
  obj_value = problem_.objective();
  return true;
}

bool IpoptAdapter::eval_grad_f(Index, const Number* x, bool new_x, Number* grad_f) {
  at(x, new_x);
  problem_.objectiveGradient(grad_f);
  return true;
}

bool IpoptAdapter::eval_g(Index, const Number* x, bool new_x, Index, Number* g) {
  at(x, new_x);
  problem_.constraints(g);
  return true;
}

bool IpoptAdapter::eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* iRow,
                              Index* jCol, Number* values) {
  if (values == nullptr) {
    problem_.jacobianPattern(iRow, jCol);
    return true;
  }
  at(x, new_x);
  problem_.jacobianValues(values);
  return true;
}

bool IpoptAdapter::eval_h(Index, const Number* x, bool new_x, Number, Index, const Number* lambda,
                          bool, Index, Index* iRow, Index* jCol, Number* values) {
  if (values == nullptr) {
    problem_.hessianPattern(iRow, jCol);
    return true;
  }
  at(x, new_x);
  problem_.hessianValues(lambda, values);
  return true;
}

void IpoptAdapter::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                     const Number*, const Number*, Index, const Number*,
                                     const Number*, Number obj_value, const Ipopt::IpoptData*,
                                     Ipopt::IpoptCalculatedQuantities*) {
  result_.x.assign(x, x + n);
  result_.objective = obj_value;
  switch (status) {
    case Ipopt::SUCCESS:
      result_.status = "solved";
      break;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      result_.status = "acceptable";
      break;
    case Ipopt::LOCAL_INFEASIBILITY:
      result_.status = "locally infeasible";
      break;
    case Ipopt::MAXITER_EXCEEDED:
      result_.status = "iteration limit";
      break;
    case Ipopt::CPUTIME_EXCEEDED:
      result_.status = "time budget exceeded";
      result_.out_of_time = true;
      break;
    case Ipopt::RESTORATION_FAILURE:
      result_.status = "restoration failed";
      break;
    default:
      result_.status = "ipopt status " + std::to_string(static_cast<int>(status));
      break;
  }
}

}  // namespace mvpc::planner
