#include "mvpc_testbed/eval/reference.h"

#include <Cbc_C_Interface.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/eval/lower_bound.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"

namespace mvpc::eval {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kCbcInfinity = std::numeric_limits<double>::max();  // COIN_DBL_MAX
// m (and m/s): variable bounds derived from the dynamics are loosened by this much, so
// that the rounding of their sums never cuts a motion that meets them exactly.
constexpr double kBoundSlack = 1e-7;

// A MILP gathered column by column and row by row, then handed to Cbc in one piece.
class Milp {
 public:
  int column(double lb, double ub, double objective, bool integer) {
    MVPC_CHECK_MSG(lb <= ub, "column bounds " + std::to_string(lb) + " > " + std::to_string(ub));
    lb_.push_back(lb);
    ub_.push_back(ub);
    objective_.push_back(objective);
    integer_.push_back(integer);
    return static_cast<int>(lb_.size()) - 1;
  }
  int binary(bool fixed_to_zero = false, bool fixed_to_one = false) {
    return column(fixed_to_one ? 1.0 : 0.0, fixed_to_zero ? 0.0 : 1.0, 0.0, true);
  }
  // lo <= sum coefficient * column <= hi.
  void row(const std::vector<std::pair<int, double>>& terms, double lo, double hi) {
    const int r = static_cast<int>(row_lo_.size());
    for (const auto& [c, v] : terms) entries_.push_back({c, r, v});
    row_lo_.push_back(lo);
    row_hi_.push_back(hi);
  }
  void setObjective(int c, double v) { objective_[c] = v; }

  int columns() const { return static_cast<int>(lb_.size()); }
  int rows() const { return static_cast<int>(row_lo_.size()); }
  int binaries() const {
    return static_cast<int>(std::count(integer_.begin(), integer_.end(), true));
  }

  struct Result {
    bool infeasible = false, optimal = false;
    double best_bound = -kInfinity;
    double incumbent = kInfinity;  // inf: none found
    std::vector<double> solution;  // the incumbent's column values, when found
  };
  Result solve(double time_limit) const {
    // Compressed sparse columns.
    std::vector<Entry> sorted = entries_;
    std::sort(sorted.begin(), sorted.end(),
              [](const Entry& a, const Entry& b) { return a.col < b.col; });
    std::vector<CoinBigIndex> start(lb_.size() + 1, 0);
    std::vector<int> index;
    std::vector<double> value;
    for (const Entry& e : sorted) {
      ++start[e.col + 1];
      index.push_back(e.row);
      value.push_back(e.value);
    }
    for (std::size_t c = 0; c < lb_.size(); ++c) start[c + 1] += start[c];
    const auto cbcInfinity = [](std::vector<double> v) {
      for (double& x : v) {
        if (std::isinf(x)) x = x > 0 ? kCbcInfinity : -kCbcInfinity;
      }
      return v;
    };
    const std::vector<double> row_lo = cbcInfinity(row_lo_), row_hi = cbcInfinity(row_hi_);
    Cbc_Model* model = Cbc_newModel();
    Cbc_loadProblem(model, columns(), rows(), start.data(), index.data(), value.data(), lb_.data(),
                    ub_.data(), objective_.data(), row_lo.data(), row_hi.data());
    for (int c = 0; c < columns(); ++c) {
      if (integer_[c]) Cbc_setInteger(model, c);
    }
    Cbc_setLogLevel(model, 0);
    Cbc_setParameter(model, "log", "0");
    Cbc_setParameter(model, "timeMode", "elapsed");
    Cbc_setParameter(model, "preprocess", "off");
    Cbc_setParameter(model, "seconds", std::to_string(time_limit).c_str());
    Cbc_solve(model);
    Result result;
    result.infeasible = Cbc_isProvenInfeasible(model) != 0;
    result.optimal = Cbc_isProvenOptimal(model) != 0;
    result.best_bound = Cbc_getBestPossibleObjValue(model);
    if (const double* best = Cbc_bestSolution(model)) {
      result.incumbent = Cbc_getObjValue(model);
      result.solution.assign(best, best + columns());
    }
    Cbc_deleteModel(model);
    return result;
  }

 private:
  struct Entry {
    int col, row;
    double value;
  };
  std::vector<double> lb_, ub_, objective_, row_lo_, row_hi_;
  std::vector<bool> integer_;
  std::vector<Entry> entries_;
};

// A blocked point (a, b) of a pair's diagram: robot i at u_i = a and robot j at u_j = b
// would be closer than d_safe.
struct BlockedPoint {
  double a = 0.0, b = 0.0;
};

// Blocked points of one connected blocked region, which the pair passes wholly on one side:
// `i_first` are on its lower-right frontier (what i first must clear), `j_first` on its
// upper-left one.
struct Region {
  std::vector<BlockedPoint> i_first, j_first;
  scenario::Precedence forced = scenario::Precedence::either;
};

// Cell index range [from, to] of an obstacle's arc-length range.
std::pair<int, int> cellRange(double from, double to, double cell) {
  return {static_cast<int>(std::lround(from / cell)), static_cast<int>(std::lround(to / cell)) - 1};
}

// Points of a frontier (in order along it) about `spacing` apart (in a or b), at most
// `count` of them, evenly spread over the list.
std::vector<BlockedPoint> sample(const std::vector<BlockedPoint>& frontier, int count,
                                 double spacing) {
  std::vector<BlockedPoint> points;
  for (const BlockedPoint& p : frontier) {
    if (points.empty() ||
        std::max(std::abs(p.a - points.back().a), std::abs(p.b - points.back().b)) >= spacing) {
      points.push_back(p);
    }
  }
  if (static_cast<int>(points.size()) <= count) return points;
  std::vector<BlockedPoint> out;
  for (int m = 0; m < count; ++m) {
    out.push_back(points[static_cast<std::size_t>((m + 0.5) * points.size() / count)]);
  }
  return out;
}

// The pair's regions. Each obstacle's blocked cells lie in its bounding box; where the
// boxes of two obstacles overlap, cells of the box may belong to the other one, so every
// sampled point of both becomes a region of its own (a point alone is connected).
std::vector<Region> pairRegions(const scenario::DiagramGrid& grid,
                                const scenario::PairDiagram& diagram,
                                const ReferenceSettings& settings) {
  struct Box {
    int a0, a1, b0, b1;
  };
  std::vector<Box> boxes;
  for (const scenario::Obstacle& o : diagram.obstacles) {
    const auto [a0, a1] = cellRange(o.i_from, o.i_to, grid.cell_i);
    const auto [b0, b1] = cellRange(o.j_from, o.j_to, grid.cell_j);
    boxes.push_back({a0, a1, b0, b1});
  }
  std::vector<Region> regions;
  for (std::size_t n = 0; n < boxes.size(); ++n) {
    const Box& box = boxes[n];
    bool overlapped = false;
    for (std::size_t m = 0; m < boxes.size(); ++m) {
      const Box& other = boxes[m];
      overlapped |= m != n && box.a0 <= other.a1 && other.a0 <= box.a1 && box.b0 <= other.b1 &&
                    other.b0 <= box.b1;
    }
    // Per row a of the box: its lowest and highest blocked cell. The lower-right corner of
    // the lowest, ((a + 1) h_i, b h_j), is a point of a blocked (closed) cell; Pareto-extreme
    // ones (largest a for their b) make the i-first frontier; likewise the upper-left
    // corners (a h_i, (b + 1) h_j) of the highest cells the j-first one.
    std::vector<BlockedPoint> lower_right, upper_left;
    int lowest_so_far = std::numeric_limits<int>::max();
    for (int a = box.a1; a >= box.a0; --a) {  // right to left: keep a point lower than all
      if (a >= static_cast<int>(grid.rows.size())) continue;
      for (const scenario::BlockedRun& r : grid.rows[a]) {
        const int lo = std::max(r.from, box.b0);
        if (lo <= std::min(r.to, box.b1)) {
          if (lo < lowest_so_far) {
            lowest_so_far = lo;
            lower_right.push_back({(a + 1) * grid.cell_i, lo * grid.cell_j});
          }
          break;  // runs by increasing b: the first one in the box is the lowest
        }
      }
    }
    int highest_so_far = -1;
    for (int a = box.a0; a <= box.a1; ++a) {  // left to right: keep a point higher than all
      if (a >= static_cast<int>(grid.rows.size())) continue;
      int hi = -1;
      for (const scenario::BlockedRun& r : grid.rows[a]) {
        if (std::max(r.from, box.b0) <= std::min(r.to, box.b1)) hi = std::min(r.to, box.b1);
      }
      if (hi > highest_so_far) {
        highest_so_far = hi;
        upper_left.push_back({a * grid.cell_i, (hi + 1) * grid.cell_j});
      }
    }
    Region region;
    region.i_first = sample(lower_right, settings.frontier_points, settings.frontier_spacing);
    region.j_first = sample(upper_left, settings.frontier_points, settings.frontier_spacing);
    if (!overlapped) {
      region.forced = diagram.obstacles[n].forced;
      regions.push_back(region);
      continue;
    }
    for (const std::vector<BlockedPoint>* side : {&region.i_first, &region.j_first}) {
      for (const BlockedPoint& p : *side) regions.push_back(Region{{p}, {p}});
    }
  }
  return regions;
}

// Trapezoidal distance over the step instants of a speed sequence.
double trapezoid(const std::vector<double>& speeds, double dt) {
  double d = 0.0;
  for (std::size_t m = 1; m < speeds.size(); ++m) d += 0.5 * (speeds[m - 1] + speeds[m]) * dt;
  return d;
}

// One robot's columns and the bounds its own dynamics put on them.
struct RobotColumns {
  std::vector<int> u, s;
  std::vector<double> u_lo, u_hi;
  std::map<double, std::vector<int>> z;  // threshold -> z(k) = [u(k) >= threshold], k = 0..T
};

// Most distance in k steps from start speed s0 (no end condition), and in m steps ending
// at speed <= tolerance from any start speed: envelopes as in lower_bound.h.
double farthestFrom(double s0, const scenario::Limits& l, double dt, long k) {
  std::vector<double> e;
  for (long m = 0; m <= k; ++m) e.push_back(std::min(s0 + l.a_max * dt * m, l.s_max));
  return trapezoid(e, dt);
}
double farthestToRest(const scenario::Limits& l, double dt, double tolerance, long m) {
  std::vector<double> e;
  for (long n = 0; n <= m; ++n) {
    e.push_back(std::min(l.s_max, tolerance - l.a_min * dt * static_cast<double>(m - n)));
  }
  return trapezoid(e, dt);
}

}  // namespace

namespace {

// Pairs of robots (scenario indices, i < j) with the regions of their d_safe diagram.
struct PairRegions {
  std::size_t i, j;
  std::vector<Region> regions;
};

std::vector<PairRegions> allPairRegions(const scenario::Scenario& sc,
                                        const ReferenceSettings& settings) {
  std::vector<scenario::PathCells> cells;
  for (const scenario::Robot& r : sc.robots) cells.push_back(scenario::pathCells(r.path));
  const double blocked_below = sc.planner.d_safe - settings.safety_tolerance;
  std::vector<PairRegions> pairs;
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    for (std::size_t j = i + 1; j < sc.robots.size(); ++j) {
      const scenario::DiagramGrid grid = scenario::diagramGrid(cells[i], cells[j], blocked_below);
      const scenario::PairDiagram diagram =
          scenario::analyseDiagram(grid, sc.robots[i].id, sc.robots[j].id, blocked_below);
      pairs.push_back({i, j, pairRegions(grid, diagram, settings)});
    }
  }
  return pairs;
}

// The MILP over the robots `subset` (scenario indices) and the pairs among them: dropping
// the other robots and every constraint on them is one more relaxation, so its bound
// bounds the whole fleet's completion too. w(k) is fixed to 1 below `at_least` steps
// (a bound already known for this subset or a smaller one).
ReferenceLowerBound solveRelaxation(const scenario::Scenario& sc,
                                    const std::vector<std::size_t>& subset,
                                    const std::vector<PairRegions>& all_pairs, long T,
                                    long at_least, double time_limit,
                                    const ReferenceSettings& settings) {
  const double dt = sc.planner.dt, tol = settings.arrival_tolerance;
  ReferenceLowerBound out;
  out.horizon_steps = T;
  out.solo_steps = at_least;
  const auto beyondHorizon = [&] {  // no motion completes within T steps
    out.steps = T + 1;
    out.proven = true;
    return out;
  };
  if (at_least > T) return beyondHorizon();
  Milp milp;
  std::map<std::size_t, RobotColumns> robots;

  // Motion: u(k), s(k), the trapezoidal step and the acceleration bounds.
  for (const std::size_t i : subset) {
    const scenario::Robot& r = sc.robots[i];
    const scenario::Limits& l = r.limits;
    const double U = r.path.length();
    RobotColumns& c = robots[i];
    for (long k = 0; k <= T; ++k) {
      // Bounds every motion that has arrived by T meets (so they leave the optimum alone).
      const double u_hi = std::min(U, farthestFrom(r.start_speed, l, dt, k) + kBoundSlack);
      const double u_lo =
          k == 0 ? 0.0 : std::max(0.0, U - tol - farthestToRest(l, dt, tol, T - k) - kBoundSlack);
      const double s_hi = k == 0 ? r.start_speed
                                 : std::min({l.s_max, r.start_speed + l.a_max * dt * k,
                                             tol - l.a_min * dt * static_cast<double>(T - k)}) +
                                       kBoundSlack;
      const double s_lo = k == 0 ? r.start_speed : std::max(0.0, r.start_speed + l.a_min * dt * k);
      if (u_lo > u_hi || s_lo > s_hi) return beyondHorizon();  // this robot cannot arrive
      c.u_lo.push_back(u_lo);
      c.u_hi.push_back(u_hi);
      c.u.push_back(milp.column(u_lo, k == 0 ? 0.0 : u_hi, 0.0, false));
      c.s.push_back(milp.column(s_lo, s_hi, 0.0, false));
      if (k == 0) continue;
      milp.row({{c.u[k], 1.0}, {c.u[k - 1], -1.0}, {c.s[k - 1], -0.5 * dt}, {c.s[k], -0.5 * dt}},
               0.0, 0.0);
      milp.row({{c.s[k], 1.0}, {c.s[k - 1], -1.0}}, l.a_min * dt, l.a_max * dt);
    }
  }

  // Completion: w(k) = 1 while some robot has not arrived; sum w = completion in steps.
  std::vector<int> w;
  for (long k = 0; k <= T; ++k) {
    w.push_back(milp.binary(k == T, k < at_least));
    milp.setObjective(w.back(), 1.0);
    if (k > 0) milp.row({{w[k], 1.0}, {w[k - 1], -1.0}}, -kInfinity, 0.0);
    for (const std::size_t i : subset) {
      const scenario::Robot& r = sc.robots[i];
      const double U = r.path.length();
      milp.row({{robots[i].u[k], 1.0}, {w[k], U - tol}}, U - tol, kInfinity);
      milp.row({{robots[i].s[k], 1.0}, {w[k], -(r.limits.s_max - tol)}}, -kInfinity, tol);
    }
  }

  // Pair safety: the regions of the pairs within the subset.
  std::vector<const PairRegions*> pairs;
  for (const PairRegions& pair : all_pairs) {
    if (robots.count(pair.i) == 0 || robots.count(pair.j) == 0 || pair.regions.empty()) continue;
    pairs.push_back(&pair);
    for (const Region& region : pair.regions) {
      for (const auto* side : {&region.i_first, &region.j_first}) {
        for (const BlockedPoint& p : *side) {
          robots[pair.i].z.try_emplace(p.a);
          robots[pair.j].z.try_emplace(p.b);
        }
      }
    }
  }
  // Threshold binaries, fixed where the robot's own bounds decide them, non-decreasing in
  // k and non-increasing in the threshold.
  for (const std::size_t i : subset) {
    RobotColumns& c = robots[i];
    const double U = sc.robots[i].path.length();
    const std::vector<int>* previous = nullptr;
    for (auto& [theta, z] : c.z) {
      for (long k = 0; k <= T; ++k) {
        const bool surely_past = theta <= 0.0 || theta < c.u_lo[k];
        const bool surely_short = theta > c.u_hi[k];
        z.push_back(milp.binary(surely_short && !surely_past, surely_past));
        milp.row({{c.u[k], 1.0}, {z[k], -theta}}, 0.0, kInfinity);           // z=1: u >= theta
        milp.row({{c.u[k], 1.0}, {z[k], -(U - theta)}}, -kInfinity, theta);  // z=0: u <= theta
        if (k > 0) milp.row({{z[k - 1], 1.0}, {z[k], -1.0}}, -kInfinity, 0.0);
        if (previous) milp.row({{z[k], 1.0}, {(*previous)[k], -1.0}}, -kInfinity, 0.0);
      }
      previous = &z;
    }
  }
  // Order binaries o = 1: i first. i first: z_j,b(k) <= z_i,a(k) at i-first points;
  // j first: z_i,a(k) <= z_j,b(k) at j-first points.
  for (const PairRegions* pair : pairs) {
    RobotColumns &ci = robots[pair->i], &cj = robots[pair->j];
    for (const Region& region : pair->regions) {
      ++out.regions;
      const int o = milp.binary(region.forced == scenario::Precedence::j_first,
                                region.forced == scenario::Precedence::i_first);
      for (long k = 0; k <= T; ++k) {
        for (const BlockedPoint& p : region.i_first) {
          milp.row({{cj.z[p.b][k], 1.0}, {ci.z[p.a][k], -1.0}, {o, 1.0}}, -kInfinity, 1.0);
        }
        for (const BlockedPoint& p : region.j_first) {
          milp.row({{ci.z[p.a][k], 1.0}, {cj.z[p.b][k], -1.0}, {o, -1.0}}, -kInfinity, 0.0);
        }
      }
    }
  }

  out.binaries = milp.binaries();
  out.columns = milp.columns();
  out.rows = milp.rows();
  const Milp::Result result = milp.solve(time_limit);
  if (result.infeasible) return beyondHorizon();
  out.proven = result.optimal;
  // The objective takes integer values: a bound b allows no completion below ceil(b).
  // 1e-4 of slack for Cbc's tolerances (a bound may err low, never high).
  const double bound = std::isfinite(result.best_bound) ? result.best_bound : 0.0;
  out.steps = std::max(at_least, static_cast<long>(std::ceil(bound - 1e-4)));
  if (std::isfinite(result.incumbent)) {
    out.incumbent_steps = std::lround(result.incumbent);
    for (const std::size_t i : subset) {
      ExecutedTrajectory motion;
      motion.robot_id = sc.robots[i].id;
      for (long k = 0; k <= out.incumbent_steps && k <= T; ++k) {
        motion.u.push_back(result.solution[robots[i].u[k]]);
        motion.s.push_back(result.solution[robots[i].s[k]]);
      }
      out.incumbent.push_back(motion);
    }
  }
  return out;
}

}  // namespace

ReferenceLowerBound referenceLowerBound(const scenario::Scenario& sc, long horizon_steps,
                                        const ReferenceSettings& settings) {
  MVPC_CHECK(horizon_steps >= 1 && settings.frontier_points >= 1 &&
             settings.frontier_spacing >= 0.0 && settings.time_limit > 0.0 &&
             settings.pair_time_limit > 0.0);
  for (const scenario::Robot& r : sc.robots) {
    if (r.loop) {
      throw std::invalid_argument("referenceLowerBound: robot " + std::to_string(r.id) +
                                  " is on a loop (no goal, no completion)");
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double dt = sc.planner.dt;
  long solo = 0;
  for (const scenario::Robot& r : sc.robots) {
    solo = std::max(solo, minimalSoloSteps(r.path.length(), r.start_speed, r.limits, dt,
                                           settings.arrival_tolerance));
  }
  const std::vector<PairRegions> pairs = allPairRegions(sc, settings);
  // Each interacting pair alone first (small, and often the binding part), then the fleet
  // with what they showed.
  long at_least = solo;
  for (const PairRegions& pair : pairs) {
    if (pair.regions.empty() || at_least > horizon_steps) continue;
    at_least = std::max(at_least, solveRelaxation(sc, {pair.i, pair.j}, pairs, horizon_steps,
                                                  at_least, settings.pair_time_limit, settings)
                                      .steps);
  }
  std::vector<std::size_t> everyone(sc.robots.size());
  for (std::size_t i = 0; i < everyone.size(); ++i) everyone[i] = i;
  ReferenceLowerBound out =
      solveRelaxation(sc, everyone, pairs, horizon_steps, at_least, settings.time_limit, settings);
  out.solo_steps = solo;
  out.pair_steps = at_least;
  out.time = out.steps * dt;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::optional<double> StoredReference::gap() const {
  if (!upper || *upper <= 0.0) return std::nullopt;
  return (*upper - lower) / *upper;
}

std::map<std::string, StoredReference> readReferences(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the references file");
  std::map<std::string, StoredReference> refs;
  try {
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (const nlohmann::json& e : doc.at("instances")) {
      StoredReference r;
      r.name = e.at("name").get<std::string>();
      r.robots = e.at("robots").get<int>();
      r.n_conn = e.at("n_conn").get<int>();
      r.lower = e.at("lower").get<double>();
      if (!e.at("upper").is_null()) r.upper = e.at("upper").get<double>();
      r.upper_source = e.at("upper_source").get<std::string>();
      r.proven = e.at("proven").get<bool>();
      r.lower_seconds = e.at("lower_seconds").get<double>();
      r.upper_seconds = e.at("upper_seconds").get<double>();
      r.horizon_steps = e.at("horizon_steps").get<long>();
      r.solo = e.at("solo").get<double>();
      refs[r.name] = r;
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": malformed references file: " + e.what());
  }
  return refs;
}

void writeReferences(const std::string& path, const std::map<std::string, StoredReference>& refs,
                     const ReferenceSettings& settings) {
  nlohmann::json doc;
  doc["about"] =
      "Certified full-mission references (eval/reference.h, docs/reference.md): lower = "
      "Cbc's best bound on the relaxation MILP (s), upper = an audited plan's completion (s). "
      "Written by suite_reference.";
  doc["settings"] = {{"time_limit_s", settings.time_limit},
                     {"pair_time_limit_s", settings.pair_time_limit},
                     {"frontier_points", settings.frontier_points},
                     {"frontier_spacing_m", settings.frontier_spacing},
                     {"arrival_tolerance", settings.arrival_tolerance},
                     {"safety_tolerance", settings.safety_tolerance}};
  doc["instances"] = nlohmann::json::array();
  for (const auto& [name, r] : refs) {
    nlohmann::json e = {{"name", name},
                        {"robots", r.robots},
                        {"n_conn", r.n_conn},
                        {"lower", r.lower},
                        {"upper", nullptr},
                        {"gap", nullptr},
                        {"upper_source", r.upper_source},
                        {"proven", r.proven},
                        {"lower_seconds", r.lower_seconds},
                        {"upper_seconds", r.upper_seconds},
                        {"horizon_steps", r.horizon_steps},
                        {"solo", r.solo}};
    if (r.upper) e["upper"] = *r.upper;
    if (r.gap()) e["gap"] = *r.gap();
    doc["instances"].push_back(e);
  }
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the references file");
  out << doc.dump(2) << "\n";
}

}  // namespace mvpc::eval
