// One robot's solve: the fast path (connectivity choices fixed from the previous plan,
// then re-fixed to the nearest robots), branch-and-bound when both fail, the fallback
// (4.18) when nothing solves in time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/planner/branch_and_bound.h"
#include "mvpc_testbed/planner/ipopt_runner.h"
#include "mvpc_testbed/planner/link_choice.h"
#include "mvpc_testbed/planner/planner.h"
#include "mvpc_testbed/planner/problem_builder.h"
#include "mvpc_testbed/planner/right_of_way.h"
#include "mvpc_testbed/planner/solve_parts.h"

namespace mvpc::planner {

using Gaps = std::vector<std::pair<double, double>>;

namespace {

// m: a plan within this of a point stays there (Ipopt meets bounds to about 1e-8).
constexpr double kStaySlack = 1e-6;

bool staysAt(const RobotPlan& plan, double u) {
  return plan.start_s <= kStaySlack &&
         std::all_of(plan.arc_lengths.begin(), plan.arc_lengths.end(),
                     [u](double a) { return std::abs(a - u) <= kStaySlack; });
}

// `links` fixed, resting in each gap in turn (best first).
bool solveWithLinks(NlpAttempts& nlp, const ProblemBuilder& builder, const Gaps& gaps,
                    const Links& links, const std::vector<double>& warm, NlpResult* out) {
  SpeedProblem problem = builder.withLinks(links);
  for (std::size_t g = 0; g < gaps.size(); ++g) {
    if (problem.resting_gap != nullptr)
      problem.resting_gap->setWindow(gaps[g].first, gaps[g].second);
    // A farther gap that is reachable converges in a handful of iterations from the
    // warm start; proving one unreachable can take a hundred. Cap the exploratory ones.
    const bool last = g + 1 == gaps.size();
    if (nlp.run(*problem.evaluator, warm, out, last ? -1 : nlp.options().exploratory_iterations))
      return true;
  }
  return false;
}

// Branch-and-bound's NLPs, solved by Ipopt within the robot's budget.
class IpoptOracle : public RelaxationOracle {
 public:
  IpoptOracle(NlpAttempts& attempts, const ProblemBuilder& builder, const Gaps& gaps,
              const Links& must, const std::vector<Binary>& binaries,
              const std::vector<LinkCountRow>& rows, const Links& heuristic)
      : attempts_(attempts),
        builder_(builder),
        gaps_(gaps),
        must_(must),
        binaries_(binaries),
        rows_(rows),
        heuristic_(heuristic) {}

  bool timeLeft() const override { return !attempts_.deadline().passed(); }
  bool relax(const Node& node, const std::vector<double>& warm, NlpResult* out) override {
    SpeedProblem problem = builder_.relaxation(must_, binaries_, rows_, node);
    return attempts_.run(*problem.evaluator,
                         builder_.relaxationStart(warm, binaries_, node, heuristic_), out);
  }
  bool fixLinks(const Links& links, const std::vector<double>& warm, NlpResult* out) override {
    return solveWithLinks(attempts_, builder_, gaps_, links, warm, out);
  }

 private:
  NlpAttempts& attempts_;
  const ProblemBuilder& builder_;
  const Gaps& gaps_;
  const Links& must_;
  const std::vector<Binary>& binaries_;
  const std::vector<LinkCountRow>& rows_;
  const Links& heuristic_;
};

}  // namespace

struct RobotSolver::Impl {
  explicit Impl(const PlannerOptions& o) : options(o), runner(o.linear_solver, o.tolerance) {}

  RobotPlan makePlan(const PlanRequest& rq, const NlpResult& result, const Links& links,
                     SolvePath solve_path) const {
    RobotPlan plan = speedPlan(*rq.robot, rq.step, rq.settings->dt, rq.start, result.x.data(),
                               rq.settings->horizon, options.end_at_rest, solve_path);
    plan.links = declaredLinks(rq, links, plan, Company(rq));
    return plan;
  }

  PlanOutcome solve(const PlanRequest& rq);
  // The plan in force kept (4.18); `stays`: it keeps the robot where it is.
  PlanOutcome fallBack(const PlanRequest& rq, Deadline::Clock::time_point t0, bool stays,
                       SolveStats stats) const;

  PlannerOptions options;
  IpoptRunner runner;
};

PlanOutcome RobotSolver::Impl::solve(const PlanRequest& rq) {
  const Deadline::Clock::time_point t0 = Deadline::Clock::now();
  const double budget = rq.time_budget >= 0.0 ? std::min(rq.time_budget, options.robot_time_budget)
                                              : options.robot_time_budget;
  const Deadline deadline = options.deterministic ? Deadline::none() : Deadline::after(t0, budget);
  SolveStats stats;
  NlpAttempts nlp(runner, options, deadline, &stats);
  SolvePath path = SolvePath::kFixedLinks;
  const ProblemBuilder builder(rq, options);
  const Gaps gaps = restingGaps(rq, builder.geometry().reach(rq.settings->horizon));
  // A robot at rest whose plan in force keeps it there, with nowhere farther to rest
  // (every resting gap ends where it stands), waits: its only plan is to stay, a point
  // an interior-point solve does not reach. Its links are chosen afresh, so that it does
  // not hold on to robots that want to move on.
  const bool in_force_still = rq.previous != nullptr && staysAt(*rq.previous, rq.start.u);
  if (in_force_still && std::all_of(gaps.begin(), gaps.end(), [&rq](const auto& gap) {
        return gap.second <= rq.start.u + kStaySlack;
      })) {
    RobotPlan wait = *rq.previous;
    wait.fallback = false;
    wait.solve_path = SolvePath::kWaiting;
    wait.links = holdingLinks(rq.others, wait, rq.previous, rq.settings->n_conn, rq.settings->eta_d,
                              Company(rq));
    stats.wall_ms = millisecondsSince(t0);
    return {wait, stats};
  }
  const std::vector<double>& warm = builder.warmStart();
  const Links must = mustLinks(rq);
  NlpResult result;
  Links links;
  bool ok = false;
  if (rq.settings->n_conn == 0) {
    links = must;
    ok = solveWithLinks(nlp, builder, gaps, links, warm, &result);
  } else if (options.fast_path) {
    // A choice short of n_conn at some step would let the plan drive out of range there:
    // only full choices are solved.
    const auto full = [&rq](const Links& l) {
      return std::all_of(l.begin(), l.end(), [&rq](const std::vector<int>& at) {
        return static_cast<int>(at.size()) >= rq.settings->n_conn;
      });
    };
    links = chooseLinks(rq, builder.geometry(), must,
                        rq.previous != nullptr ? &rq.previous->links : nullptr,
                        freeMotion(rq, options.end_at_rest));
    ok = full(links) && solveWithLinks(nlp, builder, gaps, links, warm, &result);
    if (!ok) {
      const Links nearest =
          chooseLinks(rq, builder.geometry(), must, nullptr, warmStartMotion(rq, warm));
      if (nearest != links && full(nearest)) {
        links = nearest;
        ok = solveWithLinks(nlp, builder, gaps, links, warm, &result);
        path = SolvePath::kNearestLinks;
      }
    }
  }
  if (!ok && rq.settings->n_conn > 0) {
    std::vector<Binary> binaries;
    std::vector<LinkCountRow> rows;
    const std::string shortfall = relaxedBinaries(rq, builder.geometry(), must, &binaries, &rows);
    if (!shortfall.empty()) {
      // No choice of links can keep n_conn: the robot keeps its plan in force (connected).
      stats.failure = "connectivity: " + shortfall;
      return fallBack(rq, t0, in_force_still, std::move(stats));
    }
    const Links heuristic =
        chooseLinks(rq, builder.geometry(), must, nullptr, freeMotion(rq, options.end_at_rest));
    IpoptOracle oracle(nlp, builder, gaps, must, binaries, rows, heuristic);
    BranchAndBoundResult bb = branchAndBound(rq.settings->horizon, must, binaries, rows, warm,
                                             options.max_bb_nodes, options.bb_gap, oracle);
    stats.bb_nodes += bb.nodes;
    stats.bb_relaxation = bb.relaxation_bound;
    if (bb.found) stats.bb_incumbent = bb.best.objective;
    ok = bb.found;
    links = std::move(bb.links);
    result = std::move(bb.best);
    path = SolvePath::kBranchAndBound;
  }
  if (ok) {
    stats.wall_ms = millisecondsSince(t0);
    return {makePlan(rq, result, links, path), stats};
  }
  return fallBack(rq, t0, in_force_still, std::move(stats));
}

PlanOutcome RobotSolver::Impl::fallBack(const PlanRequest& rq, Deadline::Clock::time_point t0,
                                        bool stays, SolveStats stats) const {
  RobotPlan fallback =
      rq.previous != nullptr
          ? *rq.previous
          : plan::restingPlan(rq.robot->path, rq.robot->id, rq.step, rq.settings->dt,
                              rq.settings->horizon, rq.start.u, rq.start.s, rq.robot->limits.a_min);
  fallback.fallback = true;
  fallback.solve_path = SolvePath::kFallback;
  // A fallback that stays where the robot is may count on whoever is in range now.
  if (stays) {
    fallback.links = holdingLinks(rq.others, fallback, rq.previous, rq.settings->n_conn,
                                  rq.settings->eta_d, Company(rq));
  }
  stats.wall_ms = millisecondsSince(t0);
  return {fallback, stats};
}

RobotSolver::RobotSolver(const PlannerOptions& options) : impl_(new Impl(options)) {}
RobotSolver::~RobotSolver() = default;

PlanOutcome RobotSolver::solve(const PlanRequest& request) { return impl_->solve(request); }

void RobotSolver::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &impl_->options);
}

std::string RobotSolver::checkDerivatives(const PlanRequest& rq, bool relaxed) {
  const ProblemBuilder builder(rq, impl_->options);
  const Links must = mustLinks(rq);
  const Links links =
      chooseLinks(rq, builder.geometry(), must, nullptr, warmStartMotion(rq, builder.warmStart()));
  if (!relaxed) {
    SpeedProblem problem = builder.withLinks(links);
    return IpoptRunner::checkDerivatives(*problem.evaluator, builder.warmStart());
  }
  // The branch-and-bound root: every binary free, strictly inside (0, 1).
  std::vector<Binary> binaries;
  std::vector<LinkCountRow> rows;
  MVPC_CHECK_MSG(relaxedBinaries(rq, builder.geometry(), must, &binaries, &rows).empty(),
                 "checkDerivatives: the request cannot keep n_conn");
  const Node root(binaries.size(), -1);
  SpeedProblem problem = builder.relaxation(must, binaries, rows, root);
  std::vector<double> start = builder.warmStart();
  start.resize(start.size() + binaries.size(), 0.6);
  return IpoptRunner::checkDerivatives(*problem.evaluator, start);
}

}  // namespace mvpc::planner
