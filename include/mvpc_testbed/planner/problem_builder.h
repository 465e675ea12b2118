// The speed-profile NLPs of one request. Built once per solve: the sampled profile, the
// safety rows against every neighbour that can come close, the warm start. Each NLP the
// solve tries — a choice of fixed links, a branch-and-bound node's relaxation — is then a
// fresh ProblemEvaluator with the planner's constraint sets registered in their order
// (constraint_sets.h).
#pragma once

#include <memory>
#include <vector>

#include "mvpc_testbed/planner/constraint_sets.h"
#include "mvpc_testbed/planner/links.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"
#include "mvpc_testbed/planner/problem_evaluator.h"
#include "mvpc_testbed/planner/request_geometry.h"

namespace mvpc::planner {

// One NLP: its evaluator, and its resting-gap set (null on a loop, which has no goal) whose
// window the solve moves from gap to gap.
struct SpeedProblem {
  std::unique_ptr<ProblemEvaluator> evaluator;
  RestingGapSet* resting_gap = nullptr;
};

class ProblemBuilder {
 public:
  // Both must outlive the builder and every problem it builds.
  ProblemBuilder(const PlanRequest& request, const PlannerOptions& options);
  ProblemBuilder(const ProblemBuilder&) = delete;
  ProblemBuilder& operator=(const ProblemBuilder&) = delete;

  const RequestGeometry& geometry() const { return geometry_; }
  const SpeedProfile& profile() const { return profile_; }
  const PairSafetySet& safetyRows() const { return safety_; }
  // The own previous plan shifted (feasible for the robot's own limits), or at rest.
  const std::vector<double>& warmStart() const { return warm_; }

  // Every link of `links` fixed: |p(k) - q_j(k)| <= eta_d, on the safety row of that
  // instant where there is one.
  SpeedProblem withLinks(const Links& links) const;
  // A branch-and-bound node: `must` fixed, `binaries` relaxed or fixed by `node`, the count
  // rows over them.
  SpeedProblem relaxation(const Links& must, const std::vector<Binary>& binaries,
                          const std::vector<LinkCountRow>& rows, const Node& node) const;
  // A relaxation's start: `speeds`, then each binary at its node's value or, where free,
  // 1 if `heuristic` links that robot then, else 0 (so from a point the fixed-link NLP
  // would accept).
  std::vector<double> relaxationStart(const std::vector<double>& speeds,
                                      const std::vector<Binary>& binaries, const Node& node,
                                      const Links& heuristic) const;

 private:
  SpeedProblem assemble(VariableBounds bounds, const Links& fixed) const;

  const PlanRequest* request_;
  RequestGeometry geometry_;
  SpeedProfile profile_;
  VariableBounds bounds_;  // without binaries
  double goal_u_;          // path length, kInfinity on a loop
  PairSafetySet safety_;
  std::vector<int> safety_row_;  // [n H + k - 1]: safety row at instant k, or -1
  std::vector<double> warm_;
};

}  // namespace mvpc::planner
