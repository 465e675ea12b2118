// NLP-based branch-and-bound over the relaxed binaries C_j(k) (4.14-4.16) of the steps
// whose fixed links do not reach n_conn. Depth-first, the C = 1 branch first, pruned by
// the incumbent's objective. It asks an oracle for the NLPs — Ipopt in the planner, a
// scripted fake in the tests — so the search itself is solver-free.
#pragma once

#include <limits>

#include <vector>

#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/links.h"

namespace mvpc::planner {

class RelaxationOracle {
 public:
  virtual ~RelaxationOracle() = default;
  // False once the budget for more nodes is spent.
  virtual bool timeLeft() const = 0;
  // The relaxation at `node`, warm-started from the speeds `warm`; false: none found
  // (infeasible, or the solve failed).
  virtual bool relax(const Node& node, const std::vector<double>& warm, NlpResult* out) = 0;
  // The NLP with `links` fixed (every binary decided), warm-started from `warm`.
  virtual bool fixLinks(const Links& links, const std::vector<double>& warm, NlpResult* out) = 0;
};

struct BranchAndBoundResult {
  bool found = false;  // an integral choice that solved
  Links links;         // the best one
  NlpResult best;      // its NLP solution
  int nodes = 0;       // nodes explored
  // The root relaxation's objective: a bound on every integral choice's objective, but not
  // a certified one — Ipopt finds local optima and the problem is nonconvex. NaN when the
  // root did not solve.
  double relaxation_bound = std::numeric_limits<double>::quiet_NaN();
  bool exhausted = false;  // the search ended with no node left (not on a limit)
};

// `must`: the links fixed in every node; `rows` count over `binaries`; `warm`: the speeds
// the first relaxation starts from (later ones from the last relaxation rounded). At most
// max_nodes nodes; a relaxation within `gap` of the incumbent is not branched on.
// `horizon`: the number of speed variables, before the binaries (H for one robot, N H for
// the joint round, whose Binary::id is a pair of robots).
BranchAndBoundResult branchAndBound(int horizon, const Links& must,
                                    const std::vector<Binary>& binaries,
                                    const std::vector<LinkCountRow>& rows, std::vector<double> warm,
                                    int max_nodes, double gap, RelaxationOracle& oracle);

// A relaxation's start: `speeds`, then each binary at its node's value or, where free,
// 1 if `heuristic` links that robot (or pair) then, else 0 (so from a point the
// fixed-link NLP would accept).
std::vector<double> relaxationStart(const std::vector<double>& speeds,
                                    const std::vector<Binary>& binaries, const Node& node,
                                    const Links& heuristic);

}  // namespace mvpc::planner
