#include "mvpc_testbed/planner/planner.h"

#include <HSLLoader.h>
#include <dlfcn.h>
#include <unistd.h>
#include <Eigen/Geometry>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "speed_profile_nlp.h"

namespace mvpc::planner {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// d_safe enforced at `subsamples` instants per step so that it also holds between them
// (DESIGN.md 4.13*): two robots moving (s_i + s_j) dt / subsamples relative to each other
// between checked instants pass no closer than sqrt(D^2 - (that / 2)^2).
double effectiveSafeDistance(double d_safe, double s_max_a, double s_max_b, double dt,
                             int subsamples) {
  const double half_chord = 0.5 * (s_max_a + s_max_b) * dt / subsamples;
  return std::sqrt(d_safe * d_safe + half_chord * half_chord);
}

// Per-step connectivity choices: ids of the robots counted on at step k (index k-1).
using Links = std::vector<std::vector<int>>;

}  // namespace

std::vector<ConflictZone> conflictZones(const scenario::Robot& robot, const scenario::Robot& other,
                                        double distance) {
  std::vector<ConflictZone> zones;
  const double step = 0.02;
  const auto samples = [step](const path::SplinePath& p) {
    std::vector<Eigen::Vector2d> pts;
    const int n = std::max(1, static_cast<int>(std::ceil(p.length() / step)));
    for (int k = 0; k <= n; ++k) pts.push_back(p.position(p.length() * k / n));
    return pts;
  };
  const std::vector<Eigen::Vector2d> mine = samples(robot.path), theirs = samples(other.path);
  // Paths whose sampled bounding boxes stay `distance` apart have no zone.
  const auto box = [](const std::vector<Eigen::Vector2d>& pts) {
    Eigen::AlignedBox2d b;
    for (const Eigen::Vector2d& p : pts) b.extend(p);
    return b;
  };
  if (box(mine).exteriorDistance(box(theirs)) >= distance) return zones;
  const auto nearest = [](const Eigen::Vector2d& q, const std::vector<Eigen::Vector2d>& pts,
                          double* best) {
    int arg = 0;
    *best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double d = (pts[k] - q).squaredNorm();
      if (d < *best) {
        *best = d;
        arg = static_cast<int>(k);
      }
    }
    *best = std::sqrt(*best);
    return arg;
  };
  // The other's path stretch near this one: where it ends, the other has passed.
  double other_until = -1.0;
  for (std::size_t k = 0; k < theirs.size(); ++k) {
    double d = 0.0;
    nearest(theirs[k], mine, &d);
    if (d < distance) other_until = other.path.length() * k / (theirs.size() - 1);
  }
  if (other_until < 0.0) return zones;
  const double mine_step = robot.path.length() / (mine.size() - 1);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    double d = 0.0;
    nearest(mine[k], theirs, &d);
    if (d >= distance) continue;
    const double u = mine_step * k;
    if (!zones.empty() && u - zones.back().to <= 1.5 * mine_step) {
      zones.back().to = u;
    } else {
      zones.push_back({other.id, u, u, other_until + step});
    }
  }
  // Widen by a sample each side: the true boundary lies between samples.
  for (ConflictZone& z : zones) {
    z.from = std::max(0.0, z.from - mine_step);
    z.to = std::min(robot.path.length(), z.to + mine_step);
  }
  return zones;
}

namespace {

// ---- linear solver for Ipopt's KKT systems ---------------------------------------------
// Debian's Ipopt 3.11 has only MUMPS built in, but loads HSL solvers at run time through
// its HSL loader (HSLLoader.h; 3.11 has no "hsllib" option, LSL_loadHSL takes the path).
// Our dense solver (src/planner/dense_kkt) provides MA27's entry points from
// libmvpc_dense_kkt.so next to libmvpc_planner.so (devel and install space alike). Loaded
// once per process; if that fails, MUMPS, with one warning.
bool denseKktLoaded() {
  static const bool loaded = [] {
    static const char anchor = 0;
    Dl_info self{};
    std::string why = "cannot locate libmvpc_planner.so";
    if (dladdr(&anchor, &self) != 0 && self.dli_fname != nullptr) {
      const std::string planner_lib = self.dli_fname;
      const std::string lib =
          planner_lib.substr(0, planner_lib.rfind('/') + 1) + "libmvpc_dense_kkt.so";
      char message[512] = "";
      if (LSL_loadHSL(lib.c_str(), message, sizeof message) != 0) {
        why = message;
      } else if (!LSL_isMA27available()) {
        why = lib + " has no MA27 entry points";
      } else {
        return true;
      }
    }
    std::fprintf(stderr, "mvpc planner: dense KKT solver not available (%s); using MUMPS\n",
                 why.c_str());
    return false;
  }();
  return loaded;
}

// Dense factorisation costs ~dim^3 / 3 flops, MUMPS a set-up cost that dominates small
// systems. Per Ipopt iteration on the same NLPs (bench_planner N = 10, H = 20, both solvers
// on each): dense faster up to ~300 rows (n + 2 m), even at 300-350, MUMPS faster beyond.
// (N = 5 and 50 at H = 10 stay below 200.)
constexpr int kDenseKktMaxDimension = 300;

void copyTimeBudgets(const PlannerOptions& from, PlannerOptions* to) {
  for (const scenario::SettingField<PlannerOptions>& f : timeBudgetFields())
    f.set(*to, f.get(from));
}

}  // namespace

std::vector<scenario::SettingField<PlannerOptions>> timeBudgetFields() {
  using scenario::settingField;
  using O = PlannerOptions;
  return {
      settingField<O>(
          "max_cpu_time", 1e-3, 60.0, [](auto& o) -> auto& { return o.max_cpu_time; }),
      settingField<O>(
          "robot_time_budget", 1e-3, 60.0, [](auto& o) -> auto& { return o.robot_time_budget; }),
      // x dt; above 1 the plans would go out after they take effect.
      settingField<O>(
          "round_time_budget", 0.1, 1.0, [](auto& o) -> auto& { return o.round_time_budget; }),
  };
}

std::optional<scenario::SettingProblem> checkTimeBudgets(const PlannerOptions& options, double dt) {
  if (auto problem = scenario::checkBounds(timeBudgetFields(), options)) return problem;
  // A round comes every dt: neither one NLP nor one robot may take longer.
  const auto within_step = [dt](const char* name, double value) {
    return value <= dt
               ? std::nullopt
               : std::optional<scenario::SettingProblem>(scenario::SettingProblem{
                     name, value,
                     "s must be at most the scenario's dt = " + scenario::formatNumber(dt) + " s"});
  };
  if (auto problem = within_step("max_cpu_time", options.max_cpu_time)) return problem;
  return within_step("robot_time_budget", options.robot_time_budget);
}

struct RobotSolver::Impl {
  explicit Impl(const PlannerOptions& o) : options(o), app(IpoptApplicationFactory()) {
    Ipopt::OptionsList& opt = *app->Options();
    // linear_solver is chosen per NLP (runNlp). The dense solver, behind MA27's interface,
    // needs no scaling (MC19 is not there: Ipopt would ask for it with MA27), sizes its
    // workspaces exactly and pivots by a fixed rule (no pivot tolerance to raise).
    opt.SetStringValue("linear_system_scaling", "none");
    opt.SetNumericValue("ma27_la_init_factor", 1.0);
    opt.SetNumericValue("ma27_liw_init_factor", 1.0);
    opt.SetNumericValue("ma27_pivtol", 1e-8);
    opt.SetNumericValue("ma27_pivtolmax", 1e-8);
    opt.SetIntegerValue("print_level", 0);
    opt.SetStringValue("sb", "yes");  // no banner
    opt.SetNumericValue("tol", options.tolerance);
    opt.SetNumericValue("acceptable_tol", 1e-4);
    opt.SetIntegerValue("max_iter", options.max_iterations);
    opt.SetStringValue("mu_strategy", "adaptive");
    // Skip the least-squares multiplier estimate (one more factorisation per solve).
    opt.SetNumericValue("constr_mult_init_max", 0.0);
    opt.SetStringValue("hessian_approximation", "exact");
    opt.SetStringValue("fixed_variable_treatment", "make_parameter");
    // Warm starts come from the previous plan, which is feasible or nearly so: keep the
    // start close to it instead of pushing it deep into the interior.
    opt.SetNumericValue("bound_push", 1e-4);
    opt.SetNumericValue("bound_frac", 1e-4);
    opt.SetNumericValue("mu_init", 1e-2);
    opt.SetStringValue("honor_original_bounds", "yes");
    // Every option is set here: no ipopt.opt from the working directory may change them.
    const Ipopt::ApplicationReturnStatus status = app->Initialize("");
    assert(status == Ipopt::Solve_Succeeded);
    (void)status;
  }

  // ---- problem construction -------------------------------------------------------

  struct Geometry {
    // Arc-length reach: largest possible u(k) - u(0) (accelerating flat out).
    std::vector<double> reach;
    // Neighbour positions at every sample (neighbour-major: [n * samples + sample]).
    std::vector<Eigen::Vector2d> targets;
    Eigen::Vector2d here;
    int samples_per_step = 1;
    // Arc lengths the robot can be at, at step k: [slowest[k-1], fastest[k-1]].
    std::vector<double> slowest, fastest;
  };

  void buildGeometry(const PlanRequest& rq) {
    const int h = rq.settings->horizon, m = options.safety_subsamples;
    const double dt = rq.settings->dt;
    geo.samples_per_step = m;
    geo.reach.resize(h);
    geo.slowest.resize(h);
    geo.fastest.resize(h);
    const scenario::Limits& l = rq.robot->limits;
    double s = rq.start.s, u = 0.0, s_brake = rq.start.s, u_brake = 0.0;
    const double u_end = rq.robot->loop ? kInfinity : rq.robot->path.length();
    for (int k = 0; k < h; ++k) {
      const double next = std::min(l.s_max, s + l.a_max * dt);
      u += 0.5 * (s + next) * dt;
      s = next;
      geo.reach[k] = u;
      const double slower = std::max(0.0, s_brake + l.a_min * dt);
      u_brake += 0.5 * (s_brake + slower) * dt;
      s_brake = slower;
      geo.slowest[k] = std::min(u_end, rq.start.u + u_brake);
      geo.fastest[k] = std::min(u_end, rq.start.u + u);
    }
    geo.here = rq.robot->path.position(rq.start.u);
    geo.targets.resize(rq.others.size() * h * m);
    for (std::size_t n = 0; n < rq.others.size(); ++n) {
      const Neighbour& nb = rq.others[n];
      for (int k = 1; k <= h; ++k) {
        for (int j = 1; j <= m; ++j) {
          double u_j = 0.0, s_j = 0.0;
          nb.plan->stateAt((k - 1 + static_cast<double>(j) / m) * dt, &u_j, &s_j);
          geo.targets[(n * h + (k - 1)) * m + (j - 1)] = nb.robot->path.position(u_j);
        }
      }
    }
  }

  const Eigen::Vector2d& target(std::size_t n, int k, int j) const {
    const int h = static_cast<int>(geo.reach.size());
    return geo.targets[(n * h + (k - 1)) * geo.samples_per_step + (j - 1)];
  }
  const Eigen::Vector2d& instantTarget(std::size_t n, int k) const {
    return target(n, k, geo.samples_per_step);
  }
  // Can neighbour n possibly be within `range` of this robot at step k? (Conservative:
  // arc length bounds displacement. For the safety rows, which must miss nothing.)
  bool withinReach(std::size_t n, int k, double range) const {
    return (instantTarget(n, k) - geo.here).norm() <= range + geo.reach[k - 1] + 1e-9;
  }
  // Is neighbour n within eta_d of some point the robot can be at, at step k? (Sampled
  // along the reachable stretch of path. For link candidates: a link the robot cannot
  // really make only turns a solvable problem into an infeasible one.)
  bool linkable(const PlanRequest& rq, std::size_t n, int k) const {
    const double eta = rq.settings->eta_d;
    if (!withinReach(n, k, eta)) return false;
    const double lo = geo.slowest[k - 1], hi = geo.fastest[k - 1];
    const int samples = std::max(2, static_cast<int>(std::ceil((hi - lo) / 0.05)));
    for (int i = 0; i <= samples; ++i) {
      const double u = lo + (hi - lo) * i / samples;
      if ((rq.robot->path.position(u) - instantTarget(n, k)).norm() <= eta) return true;
    }
    return false;
  }

  // The parts of the spec that do not depend on the connectivity choices.
  void buildBase(const PlanRequest& rq) {
    const scenario::Robot& r = *rq.robot;
    const int h = rq.settings->horizon, m = options.safety_subsamples;
    const double dt = rq.settings->dt;
    spec = NlpSpec();
    spec.path = &r.path;
    spec.cap = rq.cap != nullptr && rq.cap->binds() ? rq.cap : nullptr;
    spec.horizon = h;
    spec.dt = dt;
    spec.start_u = rq.start.u;
    spec.start_s = rq.start.s;
    spec.s_max = r.limits.s_max;
    spec.a_min = r.limits.a_min;
    spec.a_max = r.limits.a_max;
    spec.u_max = r.loop ? kInfinity : r.path.length();
    spec.end_at_rest = options.end_at_rest;
    // u(k) = u(k-1) + dt (s(k-1) + s(k)) / 2; sub-instant f of step k:
    // u = u(k-1) + dt (s(k-1) (f - f^2 / 2) + s(k) f^2 / 2).
    AffineArc previous{rq.start.u, {}};
    for (int k = 1; k <= h; ++k) {
      for (int j = 1; j <= m; ++j) {
        const double f = static_cast<double>(j) / m;
        AffineArc a = previous;
        a.w.resize(k, 0.0);
        const double w_prev = dt * (f - 0.5 * f * f), w_here = dt * 0.5 * f * f;
        if (k == 1) {
          a.c0 += w_prev * rq.start.s;
        } else {
          a.w[k - 2] += w_prev;
        }
        a.w[k - 1] += w_here;
        spec.samples.push_back(a);
        if (j == m) {
          spec.step_arcs.push_back(a);
          previous = a;
        }
      }
    }
    // Safety against every neighbour that can come close.
    distance_index.assign(rq.others.size() * h, -1);
    for (std::size_t n = 0; n < rq.others.size(); ++n) {
      const double d_eff = effectiveSafeDistance(rq.settings->d_safe, r.limits.s_max,
                                                 rq.others[n].robot->limits.s_max, dt, m);
      for (int k = 1; k <= h; ++k) {
        if (!withinReach(n, k, d_eff)) continue;
        for (int j = 1; j <= m; ++j) {
          DistanceConstraint c;
          c.sample = (k - 1) * m + (j - 1);
          c.target = target(n, k, j);
          c.lo = d_eff * d_eff;
          if (j == m) distance_index[n * h + (k - 1)] = static_cast<int>(spec.distances.size());
          spec.distances.push_back(c);
        }
      }
    }
    base_distances = spec.distances.size();
    // Warm start: own previous plan shifted (always feasible for the robot's own limits).
    spec.start.assign(h, 0.0);
    if (rq.previous != nullptr && rq.previous->horizon() == h) {
      for (int k = 0; k < h; ++k)
        spec.start[k] = std::clamp(rq.previous->speeds[k], 0.0, spec.s_max);
    }
  }

  // Adds |p(k) - q_n(k)| <= eta for every chosen link (merged with the safety row).
  void addLinks(const PlanRequest& rq, const Links& links) {
    const int h = rq.settings->horizon, m = options.safety_subsamples;
    const double eta2 = rq.settings->eta_d * rq.settings->eta_d;
    for (int k = 1; k <= h; ++k) {
      for (int id : links[k - 1]) {
        const std::size_t n = neighbourIndex(rq, id);
        const int existing = distance_index[n * h + (k - 1)];
        if (existing >= 0) {
          spec.distances[existing].hi = eta2;
        } else {
          DistanceConstraint c;
          c.sample = (k - 1) * m + (m - 1);
          c.target = instantTarget(n, k);
          c.hi = eta2;
          spec.distances.push_back(c);
        }
      }
    }
  }

  // Restores the spec to its state after buildBase.
  void clearLinks() {
    spec.terminal_lo = -kInfinity;
    spec.terminal_hi = kInfinity;
    spec.distances.resize(base_distances);
    for (DistanceConstraint& c : spec.distances) c.hi = kInfinity;
    spec.cardinalities.clear();
    spec.c_lo.clear();
    spec.c_hi.clear();
    spec.start.resize(spec.horizon);
  }

  static std::size_t neighbourIndex(const PlanRequest& rq, int id) {
    for (std::size_t n = 0; n < rq.others.size(); ++n) {
      if (rq.others[n].robot->id == id) return n;
    }
    assert(false && "link to a robot that is not a neighbour");
    return 0;
  }

  // ---- connectivity choices -------------------------------------------------------

  // Links the earlier robots' new plans rely on (they must be kept, and they count).
  Links mustLinks(const PlanRequest& rq) const {
    const int h = rq.settings->horizon;
    Links must(h);
    for (const Neighbour& nb : rq.others) {
      for (int k = 0; k < h && k < static_cast<int>(nb.counts_on_me.size()); ++k) {
        if (nb.counts_on_me[k]) must[k].push_back(nb.robot->id);
      }
    }
    return must;
  }

  // Tops each step's must-links up to n_conn: first with `preferred` (previous choices)
  // that can be in range, then with the nearest candidates to the warm start's position.
  Links chooseLinks(const PlanRequest& rq, const Links& must, const Links* preferred,
                    const RobotPlan& guess) const {
    const int h = rq.settings->horizon, need = rq.settings->n_conn;
    const double eta = rq.settings->eta_d;
    Links links = must;
    for (int k = 1; k <= h; ++k) {
      std::vector<int>& chosen = links[k - 1];
      const auto has = [&chosen](int id) {
        return std::find(chosen.begin(), chosen.end(), id) != chosen.end();
      };
      const auto near_guess = [&](std::size_t n) {
        return (instantTarget(n, k) - guess.points[k - 1]).norm();
      };
      if (preferred != nullptr && k - 1 < static_cast<int>(preferred->size())) {
        // Keep a previous choice only where it does not hold the robot back.
        for (int id : (*preferred)[k - 1]) {
          if (static_cast<int>(chosen.size()) >= need) break;
          for (std::size_t n = 0; n < rq.others.size(); ++n) {
            if (rq.others[n].robot->id == id && !has(id) && near_guess(n) <= eta)
              chosen.push_back(id);
          }
        }
      }
      std::vector<std::pair<double, int>> by_distance;
      for (std::size_t n = 0; n < rq.others.size(); ++n) {
        const int id = rq.others[n].robot->id;
        if (has(id) || !withinReach(n, k, eta)) continue;
        by_distance.emplace_back(near_guess(n), id);
      }
      std::sort(by_distance.begin(), by_distance.end());
      for (const auto& [d, id] : by_distance) {
        if (static_cast<int>(chosen.size()) >= need) break;
        chosen.push_back(id);
      }
    }
    return links;
  }

  // The motion the robot would make with nobody else around: flat out, at rest at the end
  // of the horizon and at its goal. Links chosen near it let the robot make progress.
  RobotPlan freeMotion(const PlanRequest& rq) const {
    const scenario::Limits& l = rq.robot->limits;
    const int h = rq.settings->horizon;
    const double dt = rq.settings->dt;
    RobotPlan free;
    free.dt = dt;
    free.start_u = rq.start.u;
    free.start_s = rq.start.s;
    free.speeds.resize(h);
    double s = rq.start.s;
    for (int k = 0; k < h; ++k) free.speeds[k] = s = std::min(l.s_max, s + l.a_max * dt);
    if (options.end_at_rest) {
      double next = 0.0;
      for (int k = h - 1; k >= 0; --k) {
        free.speeds[k] = next = std::min(free.speeds[k], k == h - 1 ? 0.0 : next - l.a_min * dt);
      }
    }
    integrate(rq.robot->path, &free);
    if (!rq.robot->loop) {
      for (int k = 0; k < h; ++k) {
        free.points[k] =
            rq.robot->path.position(std::min(free.arc_lengths[k], rq.robot->path.length()));
      }
    }
    return free;
  }

  RobotPlan warmStartMotion(const PlanRequest& rq) const {
    RobotPlan guess;
    guess.dt = rq.settings->dt;
    guess.start_u = rq.start.u;
    guess.start_s = rq.start.s;
    guess.speeds.assign(spec.start.begin(), spec.start.begin() + rq.settings->horizon);
    integrate(rq.robot->path, &guess);
    return guess;
  }

  // ---- solving --------------------------------------------------------------------

  // Ipopt's KKT system: a row per variable and per constraint, one more per inequality
  // (its slack); n + 2 m bounds it.
  const char* linearSolverFor(SpeedProfileNlp& nlp) const {
    if (options.linear_solver != LinearSolver::kDense || !denseKktLoaded()) return "mumps";
    Ipopt::Index n = 0, m = 0, nnz_jac = 0, nnz_hess = 0;
    Ipopt::TNLP::IndexStyleEnum style = Ipopt::TNLP::C_STYLE;
    nlp.get_nlp_info(n, m, nnz_jac, nnz_hess, style);
    return n + 2 * m <= kDenseKktMaxDimension ? "ma27" : "mumps";
  }

  // max_iterations < 0: the options' limit.
  bool runNlp(Clock::time_point deadline, SolveStats* stats, NlpResult* out,
              int max_iterations = -1) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 1e-3) {
      stats->failure = "robot time budget used up";
      return false;
    }
    app->Options()->SetNumericValue("max_cpu_time", std::min(options.max_cpu_time, left));
    app->Options()->SetIntegerValue("max_iter",
                                    max_iterations < 0 ? options.max_iterations : max_iterations);
    Ipopt::SmartPtr<SpeedProfileNlp> nlp = new SpeedProfileNlp(spec);
    app->Options()->SetStringValue("linear_solver", linearSolverFor(*nlp));
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(GetRawPtr(nlp));
    ++stats->nlp_solves;
    Ipopt::SmartPtr<Ipopt::SolveStatistics> solve_stats = app->Statistics();
    const int iterations = IsValid(solve_stats) ? solve_stats->IterationCount() : 0;
    stats->ipopt_iterations += iterations;
    *out = nlp->result();
    out->iterations = iterations;
    if (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level) {
      stats->failure = out->status.empty() ? "ipopt failed" : out->status;
      return false;
    }
    // Own check: never trust a returned point without re-evaluating the constraints.
    const double violation = nlp->maxViolation(out->x);
    if (violation > options.feasibility_tolerance) {
      std::ostringstream why;
      why << "returned point violates a constraint by " << violation;
      stats->failure = why.str();
      return false;
    }
    return true;
  }

  // Intervals of u where the plan may come to rest, best (farthest) first: the gaps
  // between the active conflict zones ahead, within reach. Unrestricted only when the
  // robot's own shifted previous plan does not rest in a gap either (no previous plan, or
  // one caught inside a zone): otherwise failing every gap means keeping that plan (4.18),
  // which never parks the robot where it blocks another.
  std::vector<std::pair<double, double>> restingGaps(const PlanRequest& rq) const {
    std::vector<std::pair<double, double>> gaps;
    if (rq.zones == nullptr || rq.robot->loop) {
      gaps.emplace_back(-kInfinity, kInfinity);
      return gaps;
    }
    std::vector<std::pair<double, double>> blocked;
    for (const ConflictZone& z : *rq.zones) {
      for (const Neighbour& nb : rq.others) {
        if (nb.robot->id == z.other && nb.plan->start_u < z.other_until)
          blocked.emplace_back(z.from, z.to);
      }
    }
    std::sort(blocked.begin(), blocked.end());
    const double lo = rq.start.u, hi = rq.start.u + geo.reach.back();
    double free_from = -kInfinity;
    std::vector<std::pair<double, double>> ahead;
    for (const auto& [from, to] : blocked) {
      if (from > free_from) ahead.emplace_back(free_from, from);
      free_from = std::max(free_from, to);
    }
    ahead.emplace_back(free_from, kInfinity);
    // Ipopt meets the terminal bounds only to within its tolerance: allow for that.
    constexpr double kSlack = 1e-5;
    for (auto it = ahead.rbegin(); it != ahead.rend(); ++it) {
      if (it->second < lo - kSlack || it->first > hi) continue;  // out of reach
      gaps.push_back(*it);
    }
    const auto legal = [&ahead](double u) {
      return std::any_of(ahead.begin(), ahead.end(), [u](const auto& g) {
        return u >= g.first - kSlack && u <= g.second + kSlack;
      });
    };
    if (rq.previous == nullptr || !legal(rq.previous->arc_lengths.back())) {
      gaps.emplace_back(-kInfinity, kInfinity);
    }
    return gaps;
  }

  bool solveWithLinks(const PlanRequest& rq, const Links& links, Clock::time_point deadline,
                      SolveStats* stats, NlpResult* out) {
    clearLinks();
    addLinks(rq, links);
    const std::vector<double> warm = spec.start;
    const std::vector<std::pair<double, double>> gaps = restingGaps(rq);
    for (std::size_t g = 0; g < gaps.size(); ++g) {
      spec.terminal_lo = gaps[g].first;
      spec.terminal_hi = gaps[g].second;
      spec.start = warm;
      // A farther gap that is reachable converges in a handful of iterations from the
      // warm start; proving one unreachable can take a hundred. Cap the exploratory ones.
      const bool last = g + 1 == gaps.size();
      if (runNlp(deadline, stats, out, last ? -1 : options.exploratory_iterations)) return true;
    }
    return false;
  }

  // The binaries C_j(k) of the steps whose must-links do not reach n_conn, one per
  // robot that can be in range then, with the cardinality rows (4.15) over them.
  struct Binary {
    int k;
    std::size_t n;
  };
  void relaxedBinaries(const PlanRequest& rq, const Links& must, std::vector<Binary>* binaries,
                       std::vector<CardinalityConstraint>* rows) const {
    const int h = rq.settings->horizon;
    for (int k = 1; k <= h; ++k) {
      const int need = rq.settings->n_conn - static_cast<int>(must[k - 1].size());
      if (need <= 0) continue;
      CardinalityConstraint row;
      row.rhs = need;
      for (std::size_t n = 0; n < rq.others.size(); ++n) {
        const int id = rq.others[n].robot->id;
        if (std::find(must[k - 1].begin(), must[k - 1].end(), id) != must[k - 1].end()) continue;
        if (!linkable(rq, n, k)) continue;
        row.indices.push_back(static_cast<int>(binaries->size()));
        binaries->push_back({k, n});
      }
      // Fewer robots can be in range than n_conn: keep as many as can be (the shortfall
      // is unavoidable, and refusing to plan would strand the robot where it is).
      row.rhs = std::min<double>(need, row.indices.size());
      if (row.rhs > 0) rows->push_back(row);
    }
  }

  // The relaxation at a node: node[b] = 0 or 1 fixes binary b, -1 leaves it in [0, 1]
  // (starting at the heuristic choice, so from a point the fixed-link NLP would accept).
  void setRelaxedNode(const PlanRequest& rq, const Links& must, const std::vector<Binary>& binaries,
                      const std::vector<CardinalityConstraint>& rows,
                      const std::vector<signed char>& node, const Links& heuristic) {
    const int m = options.safety_subsamples;
    clearLinks();
    addLinks(rq, must);
    spec.cardinalities = rows;
    spec.c_lo.assign(binaries.size(), 0.0);
    spec.c_hi.assign(binaries.size(), 1.0);
    for (std::size_t b = 0; b < binaries.size(); ++b) {
      if (node[b] >= 0) spec.c_lo[b] = spec.c_hi[b] = node[b];
      const Binary& bin = binaries[b];
      DistanceConstraint c;
      c.sample = (bin.k - 1) * m + (m - 1);
      c.target = instantTarget(bin.n, bin.k);
      c.relaxed = static_cast<int>(b);
      c.eta = rq.settings->eta_d;
      c.big_m = (c.target - geo.here).norm() + geo.reach[bin.k - 1];  // |p - q| <= this
      spec.distances.push_back(c);
      const auto& pick = heuristic[bin.k - 1];
      const bool picked =
          std::find(pick.begin(), pick.end(), rq.others[bin.n].robot->id) != pick.end();
      spec.start.push_back(node[b] >= 0 ? node[b] : picked ? 1.0 : 0.0);
    }
  }

  // NLP-based branch-and-bound over relaxed C_j(k) (4.14-4.16) for the steps whose
  // must-links do not already reach n_conn. Depth-first, C = 1 branch first, pruned by
  // the incumbent's objective. Returns the best integral choice found.
  bool branchAndBound(const PlanRequest& rq, const Links& must, Clock::time_point deadline,
                      SolveStats* stats, Links* best_links, NlpResult* best) {
    const int h = rq.settings->horizon;
    std::vector<Binary> binaries;
    std::vector<CardinalityConstraint> rows;
    relaxedBinaries(rq, must, &binaries, &rows);
    if (binaries.empty()) {  // the must-links already give n_conn everywhere
      *best_links = must;
      return solveWithLinks(rq, must, deadline, stats, best);
    }

    const Links heuristic = chooseLinks(rq, must, nullptr, freeMotion(rq));
    std::vector<std::vector<signed char>> stack = {std::vector<signed char>(binaries.size(), -1)};
    bool found = false;
    while (!stack.empty() && stats->bb_nodes < options.max_bb_nodes && Clock::now() < deadline) {
      const std::vector<signed char> node = stack.back();
      stack.pop_back();
      ++stats->bb_nodes;
      setRelaxedNode(rq, must, binaries, rows, node, heuristic);
      NlpResult relaxed;
      if (!runNlp(deadline, stats, &relaxed)) continue;                    // infeasible: prune
      if (found && relaxed.objective >= best->objective - 1e-9) continue;  // bound: prune
      int branch = -1;
      double most = 1e-6;
      for (std::size_t b = 0; b < binaries.size(); ++b) {
        const double c = relaxed.x[h + b];
        const double frac = std::min(c, 1.0 - c);
        if (frac > most) {
          most = frac;
          branch = static_cast<int>(b);
        }
      }
      // Round (per step, the largest C up to the cardinality; exact when integral) and
      // polish with those choices fixed, so every incumbent is exactly feasible. An
      // interior-point relaxation leaves binaries the objective does not care about near
      // the middle of [0, 1]; rounding at every node finds incumbents early and lets the
      // bound prune the rest.
      Links links = must;
      for (const CardinalityConstraint& row : rows) {
        std::vector<std::pair<double, int>> by_value;
        for (int b : row.indices) by_value.emplace_back(-relaxed.x[h + b], b);
        std::sort(by_value.begin(), by_value.end());
        for (std::size_t i = 0; i < by_value.size(); ++i) {
          const int b = by_value[i].second;
          if (static_cast<double>(i) >= row.rhs && relaxed.x[h + b] < 0.5) break;
          links[binaries[b].k - 1].push_back(rq.others[binaries[b].n].robot->id);
        }
      }
      spec.start.assign(relaxed.x.begin(), relaxed.x.begin() + h);
      NlpResult polished;
      if (solveWithLinks(rq, links, deadline, stats, &polished) &&
          (!found || polished.objective < best->objective)) {
        *best = polished;
        *best_links = links;
        found = true;
      }
      if (branch < 0 || (found && relaxed.objective >= best->objective - options.bb_gap)) continue;
      std::vector<signed char> zero = node, one = node;
      zero[branch] = 0;
      one[branch] = 1;
      stack.push_back(zero);
      stack.push_back(one);  // explored first
    }
    return found;
  }

  RobotPlan makePlan(const PlanRequest& rq, const NlpResult& result, const Links& links,
                     SolvePath solve_path) const {
    RobotPlan plan;
    plan.robot_id = rq.robot->id;
    plan.step = rq.step;
    plan.dt = rq.settings->dt;
    plan.start_u = rq.start.u;
    plan.start_s = rq.start.s;
    plan.speeds.assign(result.x.begin(), result.x.begin() + rq.settings->horizon);
    for (double& s : plan.speeds) s = std::clamp(s, 0.0, rq.robot->limits.s_max);
    if (options.end_at_rest) plan.speeds.back() = 0.0;
    plan.links = links;
    for (auto& l : plan.links) std::sort(l.begin(), l.end());
    plan.fallback = false;
    plan.solve_path = solve_path;
    integrate(rq.robot->path, &plan);
    if (!rq.robot->loop) {
      // Ipopt stops within its tolerance of u <= U; never report a point past the goal.
      for (double& u : plan.arc_lengths) u = std::min(u, rq.robot->path.length());
    }
    return plan;
  }

  PlanOutcome solve(const PlanRequest& rq) {
    const Clock::time_point t0 = Clock::now();
    const double budget = rq.time_budget >= 0.0
                              ? std::min(rq.time_budget, options.robot_time_budget)
                              : options.robot_time_budget;
    const Clock::time_point deadline =
        t0 + std::chrono::microseconds(static_cast<long>(budget * 1e6));
    SolveStats stats;
    SolvePath path = SolvePath::kFixedLinks;
    buildGeometry(rq);
    buildBase(rq);
    const Links must = mustLinks(rq);
    NlpResult result;
    Links links;
    bool ok = false;
    if (rq.settings->n_conn == 0) {
      links = must;
      ok = solveWithLinks(rq, links, deadline, &stats, &result);
    } else if (options.fast_path) {
      links = chooseLinks(rq, must, rq.previous != nullptr ? &rq.previous->links : nullptr,
                          freeMotion(rq));
      ok = solveWithLinks(rq, links, deadline, &stats, &result);
      if (!ok) {
        const Links nearest = chooseLinks(rq, must, nullptr, warmStartMotion(rq));
        if (nearest != links) {
          links = nearest;
          ok = solveWithLinks(rq, links, deadline, &stats, &result);
          path = SolvePath::kNearestLinks;
        }
      }
    }
    if (!ok && rq.settings->n_conn > 0) {
      ok = branchAndBound(rq, must, deadline, &stats, &links, &result);
      path = SolvePath::kBranchAndBound;
    }
    if (ok) {
      stats.wall_ms = msSince(t0);
      return {makePlan(rq, result, links, path), stats};
    }
    RobotPlan fallback = rq.previous != nullptr
                             ? *rq.previous
                             : plan::restingPlan(rq.robot->path, rq.robot->id, rq.step,
                                                 rq.settings->dt, rq.settings->horizon, rq.start.u,
                                                 rq.start.s, rq.robot->limits.a_min);
    fallback.fallback = true;
    fallback.solve_path = SolvePath::kFallback;
    stats.wall_ms = msSince(t0);
    return {fallback, stats};
  }

  PlannerOptions options;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Geometry geo;
  NlpSpec spec;
  std::size_t base_distances = 0;
  std::vector<int> distance_index;  // [n * H + k - 1] -> safety row at instant k, or -1
};

RobotSolver::RobotSolver(const PlannerOptions& options) : impl_(new Impl(options)) {}
RobotSolver::~RobotSolver() = default;

PlanOutcome RobotSolver::solve(const PlanRequest& request) { return impl_->solve(request); }

void RobotSolver::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &impl_->options);
}

std::string RobotSolver::checkDerivatives(const PlanRequest& rq, bool relaxed) {
  Impl& im = *impl_;
  im.buildGeometry(rq);
  im.buildBase(rq);
  const Links must = im.mustLinks(rq);
  const Links links = im.chooseLinks(rq, must, nullptr, im.warmStartMotion(rq));
  im.clearLinks();
  im.addLinks(rq, links);
  if (relaxed) {  // the branch-and-bound root: every binary free
    std::vector<Impl::Binary> binaries;
    std::vector<CardinalityConstraint> rows;
    im.relaxedBinaries(rq, must, &binaries, &rows);
    im.setRelaxedNode(rq, must, binaries, rows, std::vector<signed char>(binaries.size(), -1),
                      links);
    for (std::size_t b = 0; b < binaries.size(); ++b) im.spec.start[rq.settings->horizon + b] = 0.6;
  }
  // A fresh application so the checker's options do not leak into real solves.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const std::string log = "/tmp/mvpc_derivative_check_" + std::to_string(::getpid()) + ".txt";
  app->Options()->SetStringValue("derivative_test", "second-order");
  app->Options()->SetNumericValue("derivative_test_tol", 1e-5);
  app->Options()->SetNumericValue("derivative_test_perturbation", 1e-7);
  app->Options()->SetIntegerValue("max_iter", 0);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("output_file", log);
  app->Options()->SetIntegerValue("file_print_level", 4);
  app->Options()->SetStringValue("sb", "yes");
  app->Initialize("");
  Ipopt::SmartPtr<SpeedProfileNlp> nlp = new SpeedProfileNlp(im.spec);
  app->OptimizeTNLP(GetRawPtr(nlp));
  app = nullptr;  // closes the output file
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::remove(log.c_str());
  return text.str();
}

// ---- the sequential round ---------------------------------------------------------

SequentialPlanner::SequentialPlanner(const scenario::Scenario& scenario,
                                     const PlannerOptions& options)
    : scenario_(scenario), options_(options), solver_(options) {
  // Right of way at crossings: a robot never rests in a zone of a robot ahead of it in
  // this fixed priority (the given decision order; robot ids when the order is random).
  // The first robot is then never blocked by a resting one, so it progresses; once it is
  // done the next one is first, and so on: no cycle of robots waiting for each other.
  const std::vector<int> priority =
      scenario_.planner.order.random ? scenario_.robotIds() : scenario_.planner.order.ids;
  const auto rank = [&priority](int id) {
    return std::find(priority.begin(), priority.end(), id) - priority.begin();
  };
  for (const scenario::Robot& r : scenario_.robots) {
    caps_.emplace(r.id, TurnRateCap(r.path, r.limits, scenario_.planner.dt));
    std::vector<ConflictZone>& zones = zones_[r.id];
    for (const scenario::Robot& other : scenario_.robots) {
      if (rank(other.id) >= rank(r.id)) continue;
      const double d =
          effectiveSafeDistance(scenario_.planner.d_safe, r.limits.s_max, other.limits.s_max,
                                scenario_.planner.dt, options_.safety_subsamples);
      for (const ConflictZone& z : conflictZones(r, other, d + 0.02)) zones.push_back(z);
    }
  }
}

bool SequentialPlanner::atGoal(int robot_id, const RobotState& state) const {
  const scenario::Robot& r = scenario_.robot(robot_id);
  return !r.loop && state.u >= r.path.length() - options_.arrival_tolerance &&
         state.s <= options_.arrival_tolerance;
}

RobotPlan SequentialPlanner::holdAtGoal(const scenario::Robot& robot, long step,
                                        const std::vector<Neighbour>& others) const {
  const scenario::PlannerSettings& settings = scenario_.planner;
  const int h = settings.horizon;
  RobotPlan hold = plan::restingPlan(robot.path, robot.id, step, settings.dt, h,
                                     robot.path.length(), 0.0, robot.limits.a_min);
  hold.fallback = false;
  // An arrived robot still needs n_conn neighbours. It counts on those that already count
  // on it, then on robots at rest at their goals, then on the nearest others whose plans
  // stay in range; the robots it counts on must then keep those links.
  const Eigen::Vector2d here = robot.path.position(robot.path.length());
  for (int k = 0; k < h; ++k) {
    std::vector<std::tuple<int, double, int>> ranked;  // (preference, distance, id)
    for (const Neighbour& nb : others) {
      const double d = (nb.plan->points[k] - here).norm();
      if (d > settings.eta_d) continue;
      const bool resting = nb.plan->solve_path == SolvePath::kAtGoal;
      ranked.emplace_back(nb.counts_on_me[k] ? 0 : resting ? 1 : 2, d, nb.robot->id);
    }
    std::sort(ranked.begin(), ranked.end());
    for (const auto& [preference, d, id] : ranked) {
      if (static_cast<int>(hold.links[k].size()) >= settings.n_conn && preference > 0) break;
      hold.links[k].push_back(id);
    }
    std::sort(hold.links[k].begin(), hold.links[k].end());
  }
  return hold;
}

std::vector<int> SequentialPlanner::decisionOrder(long step) const {
  const scenario::DecisionOrder& order = scenario_.planner.order;
  if (!order.random) return order.ids;
  std::vector<int> ids = scenario_.robotIds();
  std::mt19937 rng(order.seed * 1000003u + static_cast<unsigned>(step));
  std::shuffle(ids.begin(), ids.end(), rng);
  return ids;
}

std::map<int, RobotPlan> SequentialPlanner::shiftedPlans(
    long step, const std::map<int, RobotState>& start) const {
  const scenario::PlannerSettings& settings = scenario_.planner;
  std::map<int, RobotPlan> previous;
  for (const scenario::Robot& r : scenario_.robots) {
    const auto it = plans_.find(r.id);
    if (it != plans_.end() && it->second.step == step - 1) {
      previous.emplace(r.id, shifted(r.path, it->second));
    } else {
      const RobotState& s = start.at(r.id);
      previous.emplace(r.id, plan::restingPlan(r.path, r.id, step, settings.dt, settings.horizon,
                                               s.u, s.s, r.limits.a_min));
    }
  }
  return previous;
}

PlanOutcome SequentialPlanner::planRobot(int id, long step, const RobotState& start,
                                         const std::map<int, RobotPlan>& fresh,
                                         const std::map<int, RobotPlan>& previous,
                                         double time_budget) {
  const scenario::PlannerSettings& settings = scenario_.planner;
  const int h = settings.horizon;
  const scenario::Robot& r = scenario_.robot(id);
  // Others as this robot sees them: new plans of robots before it, shifted previous
  // plans of robots after it. The links the new plans count on must be kept (DESIGN.md);
  // those of shifted plans are not binding — their robots choose again after this one.
  std::vector<Neighbour> others;
  for (const scenario::Robot& other : scenario_.robots) {
    if (other.id == id) continue;
    Neighbour nb;
    nb.robot = &other;
    const auto done = fresh.find(other.id);
    nb.plan = done != fresh.end() ? &done->second : &previous.at(other.id);
    nb.counts_on_me.assign(h, 0);
    const bool binding = done != fresh.end() && options_.keep_relied_links;
    for (int k = 0; binding && k < h && k < nb.plan->horizon(); ++k) {
      const auto& l = nb.plan->links[k];
      nb.counts_on_me[k] = std::find(l.begin(), l.end(), id) != l.end();
    }
    others.push_back(std::move(nb));
  }
  if (frozen(id)) {
    RobotPlan held =
        plan::restingPlan(r.path, id, step, settings.dt, h, start.u, 0.0, r.limits.a_min);
    held.fallback = false;
    held.solve_path = SolvePath::kFrozen;
    return {held, SolveStats()};
  }
  if (atGoal(id, start)) return {holdAtGoal(r, step, others), SolveStats()};
  PlanRequest rq;
  rq.robot = &r;
  rq.cap = &caps_.at(id);
  rq.settings = &settings;
  rq.step = step;
  rq.start = start;
  rq.zones = &zones_.at(id);
  rq.others = std::move(others);
  rq.time_budget = time_budget;
  const auto prev = plans_.find(id);
  rq.previous = prev != plans_.end() && prev->second.step == step - 1 ? &previous.at(id) : nullptr;
  PlanOutcome outcome = solver_.solve(rq);
  outcome.plan.step = step;
  return outcome;
}

void SequentialPlanner::setFrozen(int robot_id, bool frozen) {
  assert(scenario_.hasRobot(robot_id));
  if (frozen)
    frozen_.insert(robot_id);
  else
    frozen_.erase(robot_id);
}

void SequentialPlanner::recordPlan(const RobotPlan& plan, const SolveStats& stats) {
  assert(scenario_.hasRobot(plan.robot_id));
  plans_[plan.robot_id] = plan;
  stats_[plan.robot_id] = stats;
}

std::map<int, PlanOutcome> SequentialPlanner::solveRound(long step,
                                                         const std::map<int, RobotState>& start,
                                                         const std::vector<int>& order,
                                                         Clock::time_point deadline,
                                                         int* fallbacks) {
  const std::map<int, RobotPlan> previous = shiftedPlans(step, start);
  std::map<int, RobotPlan> fresh;
  std::map<int, PlanOutcome> outcomes;
  *fallbacks = 0;
  for (int id : order) {
    // What is left of the round's budget bounds this robot's solve; once it is spent the
    // robot keeps its shifted plan (the solver gives up at once).
    const double left =
        std::max(0.0, std::chrono::duration<double>(deadline - Clock::now()).count());
    PlanOutcome outcome = planRobot(id, step, start.at(id), fresh, previous, left);
    if (outcome.plan.fallback) ++*fallbacks;
    fresh.emplace(id, outcome.plan);
    outcomes.emplace(id, std::move(outcome));
  }
  return outcomes;
}

void SequentialPlanner::setTimeBudgets(const PlannerOptions& options) {
  copyTimeBudgets(options, &options_);
  solver_.setTimeBudgets(options_);
}

RoundReport SequentialPlanner::plan(long step, const std::map<int, RobotState>& start) {
  const Clock::time_point t0 = Clock::now();
  RoundReport report;
  report.step = step;
  report.order = decisionOrder(step);
  int fallbacks = 0;
  const Clock::time_point deadline =
      t0 + std::chrono::microseconds(
               static_cast<long>(options_.round_time_budget * scenario_.planner.dt * 1e6));
  std::map<int, PlanOutcome> round = solveRound(step, start, report.order, deadline, &fallbacks);
  // The decision order can make a later robot's problem infeasible (seed): retry once
  // with the robots that fell back moved to the front.
  if (fallbacks > 0 && options_.reorder_on_fallback && Clock::now() < deadline) {
    std::vector<int> reordered;
    for (int id : report.order) {
      const RobotPlan& plan = round.at(id).plan;
      if (plan.fallback && plan.solve_path == SolvePath::kFallback) reordered.push_back(id);
    }
    for (int id : report.order) {
      if (std::find(reordered.begin(), reordered.end(), id) == reordered.end())
        reordered.push_back(id);
    }
    if (reordered != report.order) {
      report.retried = true;
      int retry_fallbacks = 0;
      std::map<int, PlanOutcome> retry =
          solveRound(step, start, reordered, deadline, &retry_fallbacks);
      if (retry_fallbacks < fallbacks) {
        report.retry_helped = true;
        report.order = reordered;
        round = std::move(retry);
        fallbacks = retry_fallbacks;
      }
    }
  }
  report.fallbacks = fallbacks;
  plans_.clear();
  stats_.clear();
  for (auto& [id, outcome] : round) {
    plans_.emplace(id, std::move(outcome.plan));
    stats_.emplace(id, std::move(outcome.stats));
  }
  report.wall_ms = msSince(t0);
  return report;
}

}  // namespace mvpc::planner
