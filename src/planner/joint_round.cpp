#include "mvpc_testbed/planner/joint_round.h"

#include <algorithm>
#include <tuple>
#include <utility>

#include "mvpc_testbed/planner/branch_and_bound.h"
#include "mvpc_testbed/planner/link_choice.h"
#include "mvpc_testbed/planner/solve_parts.h"

namespace mvpc::planner {
namespace {

// What branch-and-bound decides: the binaries (one per pair and step) and count rows over
// them, with the links fixed in every node and those a relaxation starts from.
struct JointChoice {
  Links must;
  std::vector<Binary> binaries;
  std::vector<LinkCountRow> rows;
  Links start_links;
};

// Branch-and-bound's NLPs: the joint relaxations and fixed-link problems, by Ipopt within
// the round's budget.
class JointOracle : public RelaxationOracle {
 public:
  JointOracle(NlpAttempts& attempts, const JointSetup& setup, const JointChoice& choice)
      : attempts_(attempts), setup_(setup), choice_(choice) {}

  bool timeLeft() const override { return !attempts_.deadline().passed(); }
  bool relax(const Node& node, const std::vector<double>& warm, NlpResult* out) override {
    const JointChoice& c = choice_;
    std::unique_ptr<JointProblem> problem = setup_.relaxation(c.must, c.binaries, c.rows, node);
    return attempts_.run(*problem, relaxationStart(warm, c.binaries, node, c.start_links), out);
  }
  bool fixLinks(const Links& links, const std::vector<double>& warm, NlpResult* out) override {
    // Rounding lists a pair's link once per end that counted it.
    std::unique_ptr<JointProblem> problem = setup_.withLinks(JointSetup::distinct(links));
    return attempts_.run(*problem, warm, out);
  }

 private:
  NlpAttempts& attempts_;
  const JointSetup& setup_;
  const JointChoice& choice_;
};

// The links the plans in force declare, as pairs: jointly feasible with those plans.
Links linksInForce(const JointSetup& setup, const std::vector<const RobotPlan*>& in_force) {
  Links links(setup.horizon());
  for (int r = 0; r < setup.robots(); ++r) {
    const RobotPlan& plan = *in_force[r];
    for (int k = 1; k <= setup.horizon() && k <= static_cast<int>(plan.links.size()); ++k) {
      for (int id : plan.links[k - 1]) {
        for (int j = 0; j < setup.robots(); ++j) {
          if (j != r && setup.robot(j).robot->id == id) links[k - 1].push_back(setup.pairOf(r, j));
        }
      }
    }
  }
  return JointSetup::distinct(std::move(links));
}

// Links that let the robots make progress: at each step, every robot topped up to n_conn
// with the robots nearest it in their free motions (flat out along their paths, at rest
// at the end; a fixed robot where it rests), within eta_d there, the links in force
// first. A link counts for both ends, so later robots may need fewer.
Links linksNearFreeMotion(const JointSetup& setup, const Links& in_force) {
  const int n = setup.robots(), h = setup.horizon(), n_conn = setup.settings().n_conn;
  const double eta = setup.settings().eta_d;
  std::vector<std::vector<Eigen::Vector2d>> at(n);
  for (int r = 0; r < n; ++r) {
    if (setup.robot(r).fixed) {
      at[r].assign(h, setup.robot(r).robot->path.position(setup.robot(r).start.u));
    } else {
      at[r] = freeMotion(setup.request(r), setup.options().end_at_rest).points;
    }
  }
  Links links(h);
  for (int k = 1; k <= h; ++k) {
    std::vector<int>& chosen = links[k - 1];
    const std::vector<int>& kept = in_force[k - 1];
    for (int r = 0; r < n; ++r) {
      const auto has = [&chosen, &setup, r](int j) {
        return std::find(chosen.begin(), chosen.end(), setup.pairOf(r, j)) != chosen.end();
      };
      int count = 0;
      std::vector<std::tuple<bool, double, int>> candidates;  // (not kept, distance, robot)
      for (int j = 0; j < n; ++j) {
        if (j == r) continue;
        if (has(j)) {
          ++count;
          continue;
        }
        const double d = (at[r][k - 1] - at[j][k - 1]).norm();
        const int p = setup.pairOf(r, j);
        if (d <= eta)
          candidates.emplace_back(std::find(kept.begin(), kept.end(), p) == kept.end(), d, j);
      }
      std::sort(candidates.begin(), candidates.end());
      for (std::size_t c = 0; c < candidates.size() && count < n_conn; ++c, ++count)
        chosen.push_back(setup.pairOf(r, std::get<2>(candidates[c])));
    }
  }
  return JointSetup::distinct(std::move(links));
}

// Every robot has n_conn links at every step: a choice short of it would let a robot
// drive out of range there (the fast path solves only full choices).
bool full(const JointSetup& setup, const Links& links) {
  for (const std::vector<int>& at : links) {
    std::vector<int> count(setup.robots(), 0);
    for (int p : at) {
      ++count[setup.pairs()[p].a];
      ++count[setup.pairs()[p].b];
    }
    if (std::any_of(count.begin(), count.end(),
                    [&setup](int c) { return c < setup.settings().n_conn; }))
      return false;
  }
  return true;
}

}  // namespace

std::vector<PlanOutcome> solveJointRound(IpoptRunner& runner, const PlannerOptions& options,
                                         const scenario::PlannerSettings& settings, long step,
                                         const std::vector<JointRobot>& robots,
                                         const std::vector<const RobotPlan*>& in_force,
                                         const Deadline& deadline) {
  const Deadline::Clock::time_point t0 = Deadline::Clock::now();
  MVPC_CHECK(robots.size() == in_force.size() && !robots.empty());
  const int n = static_cast<int>(robots.size()), h = settings.horizon;
  const JointSetup setup(robots, settings, options);
  SolveStats stats;
  // max_cpu_time bounds one robot's NLP; the joint NLP stands for every robot's at once,
  // so only the round's deadline bounds it.
  PlannerOptions nlp_options = options;
  nlp_options.max_cpu_time = kNoTimeLimit;
  NlpAttempts nlp(runner, nlp_options, deadline, &stats);
  // The plans in force are a feasible point with their own links (the invariant).
  std::vector<double> warm(setup.speeds(), 0.0);
  for (int r = 0; r < n; ++r) {
    if (robots[r].fixed || in_force[r]->horizon() != h) continue;
    for (int k = 0; k < h; ++k)
      warm[r * h + k] = std::clamp(in_force[r]->speeds[k], 0.0, robots[r].robot->limits.s_max);
  }
  // Fast path: links near the robots' free motions; else those in force, from which the
  // plans in force are a feasible start; branch-and-bound only when both fail.
  const Links kept = linksInForce(setup, in_force);
  const Links nearest = linksNearFreeMotion(setup, kept);
  NlpResult best;
  Links links = nearest;
  SolvePath path = SolvePath::kNearestLinks;
  // Whether Ipopt failed from the plans in force with their own links, a feasible start:
  // branch-and-bound's relaxations would start from the same point (and take up to a
  // minute a round at N = 8, deterministic), so the plans in force are kept then.
  bool start_feasible = false;
  const auto attempt = [&](const Links& choice) {
    if (!full(setup, choice)) return false;
    std::unique_ptr<JointProblem> problem = setup.withLinks(choice);
    if (nlp.run(*problem, warm, &best)) return true;
    start_feasible |=
        choice == kept && problem->maxViolation(warm) <= options.feasibility_tolerance;
    return false;
  };
  bool found = attempt(nearest);
  if (!found && nearest != kept) {
    links = kept;
    path = SolvePath::kFixedLinks;
    found = attempt(kept);
  }
  if (!found && !start_feasible && settings.n_conn > 0) {
    JointChoice choice;
    choice.must.assign(h, {});
    choice.start_links = kept;
    const std::string shortfall = setup.linkBinaries(choice.must, &choice.binaries, &choice.rows);
    if (!shortfall.empty()) {
      stats.failure = "connectivity: " + shortfall;
    } else if (!choice.binaries.empty()) {
      JointOracle oracle(nlp, setup, choice);
      BranchAndBoundResult bb =
          branchAndBound(setup.speeds(), choice.must, choice.binaries, choice.rows, warm,
                         options.max_bb_nodes, options.bb_gap, oracle);
      stats.bb_nodes = bb.nodes;
      stats.bb_relaxation = bb.relaxation_bound;
      if (bb.found) {
        best = std::move(bb.best);
        links = JointSetup::distinct(std::move(bb.links));
        path = SolvePath::kBranchAndBound;
        found = true;
        stats.bb_incumbent = best.objective;
      }
    }
  }
  std::vector<PlanOutcome> outcomes;
  for (int r = 0; r < n; ++r) {
    const JointRobot& jr = robots[r];
    PlanOutcome outcome;
    if (!found) {
      // Every robot keeps its plan in force: jointly feasible by the invariant.
      outcome.plan = *in_force[r];
      if (!jr.fixed) {
        outcome.plan.fallback = true;
        outcome.plan.solve_path = SolvePath::kFallback;
      }
    } else {
      const RobotState start{jr.start.u, jr.fixed ? 0.0 : jr.start.s};
      outcome.plan = speedPlan(*jr.robot, step, settings.dt, start, best.x.data() + r * h, h,
                               options.end_at_rest, jr.fixed ? jr.held : path);
      outcome.plan.links.assign(h, {});
      for (int k = 1; k <= h; ++k) {
        for (int p : links[k - 1]) {
          const RobotPair& pair = setup.pairs()[p];
          if (pair.a == r || pair.b == r)
            outcome.plan.links[k - 1].push_back(robots[pair.a == r ? pair.b : pair.a].robot->id);
        }
      }
    }
    outcome.stats = stats;
    outcomes.push_back(std::move(outcome));
  }
  const double wall_ms = millisecondsSince(t0);
  for (PlanOutcome& o : outcomes) o.stats.wall_ms = wall_ms;
  return outcomes;
}

}  // namespace mvpc::planner
