#include "mvpc_testbed/planner/branch_and_bound.h"

#include <algorithm>
#include <utility>

namespace mvpc::planner {
namespace {

// The most fractional binary of a relaxation (farther than 1e-6 from 0 and 1), or -1 when
// every one is integral.
int mostFractional(int horizon, std::size_t binaries, const NlpResult& relaxed) {
  int branch = -1;
  double most = 1e-6;
  for (std::size_t b = 0; b < binaries; ++b) {
    const double c = relaxed.x[horizon + b];
    const double frac = std::min(c, 1.0 - c);
    if (frac > most) {
      most = frac;
      branch = static_cast<int>(b);
    }
  }
  return branch;
}

// Per step, the largest C up to the row's count, and any other above one half (exact when
// the relaxation is integral).
Links rounded(int horizon, const Links& must, const std::vector<Binary>& binaries,
              const std::vector<LinkCountRow>& rows, const NlpResult& relaxed) {
  Links links = must;
  for (const LinkCountRow& row : rows) {
    std::vector<std::pair<double, int>> by_value;
    for (int b : row.binaries) by_value.emplace_back(-relaxed.x[horizon + b], b);
    std::sort(by_value.begin(), by_value.end());
    for (std::size_t i = 0; i < by_value.size(); ++i) {
      const int b = by_value[i].second;
      if (static_cast<double>(i) >= row.rhs && relaxed.x[horizon + b] < 0.5) break;
      links[binaries[b].k - 1].push_back(binaries[b].id);
    }
  }
  return links;
}

}  // namespace

BranchAndBoundResult branchAndBound(int horizon, const Links& must,
                                    const std::vector<Binary>& binaries,
                                    const std::vector<LinkCountRow>& rows, std::vector<double> warm,
                                    int max_nodes, double gap, RelaxationOracle& oracle) {
  BranchAndBoundResult result;
  if (binaries.empty()) {  // the fixed links already give n_conn everywhere
    result.links = must;
    result.found = oracle.fixLinks(must, warm, &result.best);
    return result;
  }
  std::vector<Node> stack = {Node(binaries.size(), -1)};
  while (!stack.empty() && result.nodes < max_nodes && oracle.timeLeft()) {
    const Node node = stack.back();
    stack.pop_back();
    ++result.nodes;
    NlpResult relaxed;
    if (!oracle.relax(node, warm, &relaxed)) continue;  // infeasible: prune
    if (result.nodes == 1) result.relaxation_bound = relaxed.objective;
    if (result.found && relaxed.objective >= result.best.objective - 1e-9) continue;  // bound
    const int branch = mostFractional(horizon, binaries.size(), relaxed);
    // Round and polish with those choices fixed, so every incumbent is exactly feasible.
    // An interior-point relaxation leaves binaries the objective does not care about near
    // the middle of [0, 1]; rounding at every node finds incumbents early and lets the
    // bound prune the rest.
    const Links links = rounded(horizon, must, binaries, rows, relaxed);
    warm.assign(relaxed.x.begin(), relaxed.x.begin() + horizon);
    NlpResult polished;
    if (oracle.fixLinks(links, warm, &polished) &&
        (!result.found || polished.objective < result.best.objective)) {
      result.best = polished;
      result.links = links;
      result.found = true;
    }
    if (branch < 0 || (result.found && relaxed.objective >= result.best.objective - gap)) continue;
    Node zero = node, one = node;
    zero[branch] = 0;
    one[branch] = 1;
    stack.push_back(zero);
    stack.push_back(one);  // explored first
  }
  result.exhausted = stack.empty();
  return result;
}

std::vector<double> relaxationStart(const std::vector<double>& speeds,
                                    const std::vector<Binary>& binaries, const Node& node,
                                    const Links& heuristic) {
  std::vector<double> start = speeds;
  for (std::size_t b = 0; b < binaries.size(); ++b) {
    const std::vector<int>& pick = heuristic[binaries[b].k - 1];
    const bool picked = std::find(pick.begin(), pick.end(), binaries[b].id) != pick.end();
    start.push_back(node[b] >= 0 ? node[b] : picked ? 1.0 : 0.0);
  }
  return start;
}

}  // namespace mvpc::planner
