#include "mvpc_testbed/planner/problem_builder.h"

#include <algorithm>

#include "mvpc_testbed/planner/branch_and_bound.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

ProblemBuilder::ProblemBuilder(const PlanRequest& rq, const PlannerOptions& options)
    : request_(&rq),
      geometry_(rq, rq.settings->safety_subsamples),
      profile_(rq.robot->path, rq.settings->horizon, rq.settings->dt, rq.start.u, rq.start.s,
               rq.settings->safety_subsamples),
      goal_u_(rq.robot->loop ? kInfinity : rq.robot->path.length()) {
  const scenario::Robot& r = *rq.robot;
  const int h = rq.settings->horizon, m = rq.settings->safety_subsamples;
  bounds_.s_max = r.limits.s_max;
  bounds_.turn_cap = rq.cap != nullptr && rq.cap->binds() ? rq.cap : nullptr;
  bounds_.end_at_rest = options.end_at_rest;
  // Safety against every neighbour that can come close.
  safety_row_.assign(rq.others.size() * h, -1);
  for (std::size_t n = 0; n < rq.others.size(); ++n) {
    const double d_eff =
        scenario::enforcedSafeDistance(*rq.settings, r.limits, rq.others[n].robot->limits);
    for (int k = 1; k <= h; ++k) {
      if (!geometry_.withinReach(n, k, d_eff)) continue;
      for (int j = 1; j <= m; ++j) {
        const int row = safety_.add(profile_.sampleOf(k, j), geometry_.target(n, k, j), d_eff);
        if (j == m) safety_row_[n * h + (k - 1)] = row;
      }
    }
  }
  // ... and every robot that dropped out, a fixed point, wherever the robot can reach it.
  for (const Obstacle& o : rq.obstacles) {
    for (int k = 1; k <= h; ++k) {
      if ((o.at - geometry_.here()).norm() > geometry_.reach(k) + o.clearance) continue;
      for (int j = 1; j <= m; ++j) safety_.add(profile_.sampleOf(k, j), o.at, o.clearance);
    }
  }
  warm_.assign(h, 0.0);
  if (rq.previous != nullptr && rq.previous->horizon() == h) {
    for (int k = 0; k < h; ++k) warm_[k] = std::clamp(rq.previous->speeds[k], 0.0, r.limits.s_max);
  }
}

SpeedProblem ProblemBuilder::assemble(VariableBounds bounds, const Links& fixed) const {
  const PlanRequest& rq = *request_;
  const int h = profile_.horizon();
  const double eta = rq.settings->eta_d;
  SpeedProblem p;
  p.evaluator = std::make_unique<ProblemEvaluator>(profile_, std::move(bounds), goal_u_);
  ProblemEvaluator& e = *p.evaluator;
  e.add(std::make_unique<AccelerationSet>(h, rq.robot->limits.a_min, rq.robot->limits.a_max));
  if (goal_u_ < kInfinity) {
    e.add(std::make_unique<GoalProgressSet>(h, goal_u_));
    p.resting_gap = &e.add(std::make_unique<RestingGapSet>(h, goal_u_));
  }
  if (bounds_.turn_cap != nullptr) e.add(std::make_unique<TurnRateCapSet>(h, *bounds_.turn_cap));
  auto safety = std::make_unique<PairSafetySet>(safety_);
  auto links = std::make_unique<LinkDistanceSet>();
  for (int k = 1; k <= h; ++k) {
    for (int id : fixed[k - 1]) {
      const std::size_t n = neighbourIndex(rq, id);
      const int row = safety_row_[n * h + (k - 1)];
      if (row >= 0) {
        safety->bindLink(row, eta);
      } else {
        links->add(profile_.instantSample(k), geometry_.instantTarget(n, k), eta);
      }
    }
  }
  e.add(std::move(safety));
  e.add(std::move(links));
  return p;
}

SpeedProblem ProblemBuilder::withLinks(const Links& links) const {
  return assemble(bounds_, links);
}

SpeedProblem ProblemBuilder::relaxation(const Links& must, const std::vector<Binary>& binaries,
                                        const std::vector<LinkCountRow>& rows,
                                        const Node& node) const {
  MVPC_CHECK(node.size() == binaries.size());
  VariableBounds bounds = bounds_;
  bounds.binary_lo.assign(binaries.size(), 0.0);
  bounds.binary_hi.assign(binaries.size(), 1.0);
  for (std::size_t b = 0; b < binaries.size(); ++b) {
    if (node[b] >= 0) bounds.binary_lo[b] = bounds.binary_hi[b] = node[b];
  }
  SpeedProblem p = assemble(std::move(bounds), must);
  auto big_m = std::make_unique<BigMLinkSet>();
  for (std::size_t b = 0; b < binaries.size(); ++b) {
    const Binary& bin = binaries[b];
    const Eigen::Vector2d& target = geometry_.instantTarget(bin.n, bin.k);
    // |p - q| <= |q - here| + the reach: C = 0 leaves the row slack wherever the robot is.
    big_m->add(profile_.instantSample(bin.k), target, static_cast<int>(b),
               (target - geometry_.here()).norm() + geometry_.reach(bin.k),
               request_->settings->eta_d);
  }
  auto count = std::make_unique<LinkCountSet>();
  for (const LinkCountRow& row : rows) count->add(row.binaries, row.rhs);
  p.evaluator->add(std::move(big_m));
  p.evaluator->add(std::move(count));
  return p;
}

std::vector<double> ProblemBuilder::relaxationStart(const std::vector<double>& speeds,
                                                    const std::vector<Binary>& binaries,
                                                    const Node& node,
                                                    const Links& heuristic) const {
  return planner::relaxationStart(speeds, binaries, node, heuristic);
}

}  // namespace mvpc::planner
