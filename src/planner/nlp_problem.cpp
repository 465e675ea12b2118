#include "mvpc_testbed/planner/nlp_problem.h"

#include <algorithm>

#include "mvpc_testbed/check/check.h"

namespace mvpc::planner {

double NlpProblem::maxViolation(const std::vector<double>& x) {
  MVPC_CHECK(static_cast<int>(x.size()) == variables());
  const int n = variables(), m = rows();
  std::vector<double> xl(n), xu(n), gl(m), gu(m), g(m);
  bounds(xl.data(), xu.data(), gl.data(), gu.data());
  setPoint(x.data());
  constraints(g.data());
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = std::max({worst, xl[i] - x[i], x[i] - xu[i]});
  for (int i = 0; i < m; ++i) worst = std::max({worst, gl[i] - g[i], g[i] - gu[i]});
  return worst;
}

}  // namespace mvpc::planner
