#include "mvpc_testbed/planner/joint_problem.h"

#include <algorithm>

#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

// ---- the setup shared by one round's NLPs ------------------------------------------------

JointSetup::JointSetup(const std::vector<JointRobot>& robots,
                       const scenario::PlannerSettings& settings, const PlannerOptions& options)
    : robots_(&robots), settings_(&settings), options_(&options) {
  const int n = this->robots(), m = settings.safety_subsamples;
  MVPC_CHECK(n >= 1);
  // The problems keep pointers into these: no reallocation after.
  profiles_.reserve(n);
  requests_.reserve(n);
  geometry_.reserve(n);
  for (const JointRobot& jr : robots) {
    // A fixed robot rests where it is (its speed bounds are 0).
    const RobotState start{jr.start.u, jr.fixed ? 0.0 : jr.start.s};
    profiles_.emplace_back(jr.robot->path, settings.horizon, settings.dt, start.u, start.s, m);
    PlanRequest alone;
    alone.robot = jr.robot;
    alone.cap = jr.cap;
    alone.settings = &settings;
    alone.start = start;
    requests_.push_back(alone);
    geometry_.emplace_back(requests_.back(), m);
  }
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      pairs_.push_back({a, b,
                        scenario::enforcedSafeDistance(settings, robots[a].robot->limits,
                                                       robots[b].robot->limits)});
    }
  }
}

int JointSetup::pairOf(int a, int b) const {
  MVPC_CHECK(a != b && a >= 0 && b >= 0 && a < robots() && b < robots());
  if (a > b) std::swap(a, b);
  // Pairs are listed a-major: (0, 1), (0, 2), ..., (1, 2), ...
  return a * robots() - a * (a + 1) / 2 + (b - a - 1);
}

double JointSetup::reach(int r, int k) const {
  return robot(r).fixed ? 0.0 : geometry_[r].reach(k);
}

double JointSetup::startDistance(int pair) const {
  return (geometry_[pairs_[pair].a].here() - geometry_[pairs_[pair].b].here()).norm();
}

bool JointSetup::withinReach(int pair, int k, double range) const {
  return startDistance(pair) <= range + reach(pairs_[pair].a, k) + reach(pairs_[pair].b, k) + 1e-9;
}

double JointSetup::bigM(int pair, int k) const {
  return startDistance(pair) + reach(pairs_[pair].a, k) + reach(pairs_[pair].b, k);
}

std::unique_ptr<JointProblem> JointSetup::withLinks(const Links& links) const {
  return std::make_unique<JointProblem>(*this, links, std::vector<Binary>(), std::vector<double>(),
                                        std::vector<double>(), std::vector<LinkCountRow>());
}

std::unique_ptr<JointProblem> JointSetup::relaxation(const Links& must,
                                                     const std::vector<Binary>& binaries,
                                                     const std::vector<LinkCountRow>& rows,
                                                     const Node& node) const {
  MVPC_CHECK(node.size() == binaries.size());
  std::vector<double> lo(binaries.size(), 0.0), hi(binaries.size(), 1.0);
  for (std::size_t b = 0; b < binaries.size(); ++b) {
    if (node[b] >= 0) lo[b] = hi[b] = node[b];
  }
  return std::make_unique<JointProblem>(*this, must, binaries, std::move(lo), std::move(hi), rows);
}

std::string JointSetup::linkBinaries(const Links& must, std::vector<Binary>* binaries,
                                     std::vector<LinkCountRow>* rows) const {
  binaries->clear();
  rows->clear();
  const int n = robots(), n_conn = settings_->n_conn;
  for (int k = 1; k <= horizon(); ++k) {
    const std::vector<int>& fixed = must[k - 1];
    // What each robot still needs at step k beyond the links fixed.
    std::vector<int> need(n, n_conn);
    for (int p : fixed) {
      --need[pairs_[p].a];
      --need[pairs_[p].b];
    }
    std::vector<std::vector<int>> incident(n);
    for (int p = 0; p < static_cast<int>(pairs_.size()); ++p) {
      const RobotPair& pair = pairs_[p];
      if ((need[pair.a] <= 0 && need[pair.b] <= 0) ||
          std::find(fixed.begin(), fixed.end(), p) != fixed.end() ||
          !withinReach(p, k, settings_->eta_d))
        continue;
      incident[pair.a].push_back(static_cast<int>(binaries->size()));
      incident[pair.b].push_back(static_cast<int>(binaries->size()));
      binaries->push_back({k, static_cast<std::size_t>(p), p});
    }
    for (int r = 0; r < n; ++r) {
      if (need[r] <= 0) continue;
      if (static_cast<int>(incident[r].size()) < need[r]) {
        return "at step " + std::to_string(k) + " robot " + std::to_string(robot(r).robot->id) +
               " can be in range of only " +
               std::to_string(incident[r].size() + (n_conn - need[r])) + " robots";
      }
      rows->push_back({incident[r], static_cast<double>(need[r])});
    }
  }
  return "";
}

Links JointSetup::distinct(Links links) {
  for (std::vector<int>& at : links) {
    std::sort(at.begin(), at.end());
    at.erase(std::unique(at.begin(), at.end()), at.end());
  }
  return links;
}

// ---- one NLP -------------------------------------------------------------------------------

JointProblem::JointProblem(const JointSetup& setup, const Links& fixed,
                           const std::vector<Binary>& binaries, std::vector<double> binary_lo,
                           std::vector<double> binary_hi, const std::vector<LinkCountRow>& rows)
    : setup_(&setup),
      count_point_(setup.profile(0)),
      binary_lo_(std::move(binary_lo)),
      binary_hi_(std::move(binary_hi)) {
  const int n = setup.robots(), h = setup.horizon(), m = setup.settings().safety_subsamples;
  const double eta = setup.settings().eta_d;
  MVPC_CHECK(binary_lo_.size() == binaries.size() && binary_hi_.size() == binaries.size());
  MVPC_CHECK(static_cast<int>(fixed.size()) == h);
  // Each robot's own NLP over its columns: the per-robot families, unchanged.
  for (int r = 0; r < n; ++r) {
    const JointRobot& jr = setup.robot(r);
    const scenario::Limits& limits = jr.robot->limits;
    const double goal_u = jr.robot->loop ? kInfinity : jr.robot->path.length();
    VariableBounds bounds;
    bounds.s_max = jr.fixed ? 0.0 : limits.s_max;
    bounds.turn_cap = !jr.fixed && jr.cap != nullptr && jr.cap->binds() ? jr.cap : nullptr;
    bounds.end_at_rest = setup.options().end_at_rest;
    auto own = std::make_unique<ProblemEvaluator>(setup.profile(r), bounds, goal_u);
    if (!jr.fixed) {
      own->add(std::make_unique<AccelerationSet>(h, limits.a_min, limits.a_max));
      if (goal_u < kInfinity) {
        own->add(std::make_unique<GoalProgressSet>(h, goal_u));
        own->add(std::make_unique<RestingGapSet>(h, goal_u));  // u(H) <= U
      }
      if (bounds.turn_cap != nullptr)
        own->add(std::make_unique<TurnRateCapSet>(h, *bounds.turn_cap));
    }
    robot_row_begin_.push_back(rows_);
    robot_jacobian_begin_.push_back(jacobian_nonzeros_);
    rows_ += own->rows();
    jacobian_nonzeros_ += own->jacobianNonZeros();
    robots_.push_back(std::move(own));
  }
  // Pair rows: safety at every checked sample where the two can come that close (a fixed
  // link at a step bounds the same row from above), a fixed link alone where they cannot,
  // and a big-M row per relaxed binary. Two fixed robots have nothing to decide.
  const auto both_fixed = [&setup](int p) {
    return setup.robot(setup.pairs()[p].a).fixed && setup.robot(setup.pairs()[p].b).fixed;
  };
  const int pairs = static_cast<int>(setup.pairs().size());
  for (int p = 0; p < pairs; ++p) {
    if (both_fixed(p)) continue;
    const double d = setup.pairs()[p].safe_distance;
    for (int k = 1; k <= h; ++k) {
      const std::vector<int>& at = fixed[k - 1];
      const bool linked = std::find(at.begin(), at.end(), p) != at.end();
      const double hi = linked ? eta * eta : kInfinity;
      if (setup.withinReach(p, k, d)) {
        for (int j = 1; j <= m; ++j)
          pair_rows_.push_back(
              {p, setup.profile(0).sampleOf(k, j), d * d, j == m ? hi : kInfinity});
      } else if (linked) {
        pair_rows_.push_back({p, setup.profile(0).instantSample(k), -kInfinity, hi});
      }
    }
  }
  for (std::size_t b = 0; b < binaries.size(); ++b) {
    const int p = binaries[b].id, k = binaries[b].k;
    MVPC_CHECK(p >= 0 && p < pairs);
    pair_rows_.push_back({p, setup.profile(0).instantSample(k), -kInfinity, 0.0,
                          static_cast<int>(b), setup.bigM(p, k), eta});
  }
  std::vector<char> coupled(pairs, 0);
  pair_row_begin_ = rows_;
  pair_jacobian_begin_ = jacobian_nonzeros_;
  for (const PairRow& row : pair_rows_) {
    const RobotPair& pair = setup.pairs()[row.pair];
    jacobian_nonzeros_ += static_cast<int>(setup.profile(pair.a).sampleArc(row.sample).w.size() +
                                           setup.profile(pair.b).sampleArc(row.sample).w.size()) +
                          (row.binary >= 0 ? 1 : 0);
    coupled[row.pair] = 1;
  }
  rows_ += static_cast<int>(pair_rows_.size());
  // Count rows over the binaries (LinkCountSet reads them through count_point_).
  for (const LinkCountRow& row : rows) count_.add(row.binaries, row.rhs);
  MVPC_CHECK(count_.binariesRead() <= this->binaries());
  count_row_begin_ = rows_;
  count_jacobian_begin_ = jacobian_nonzeros_;
  JacobianPattern counted(count_.rows(), h + this->binaries(), nullptr, nullptr);
  count_.jacobianPattern(setup.profile(0), counted);
  rows_ += count_.rows();
  jacobian_nonzeros_ += counted.count();
  // Hessian: each robot's speeds (dense lower triangle), a full block between the speeds
  // of every pair with rows (their distance reads both), the binaries' diagonal.
  hessian_nonzeros_ = n * HessianAccumulator::entries(h, 0);
  cross_block_.assign(pairs, -1);
  for (int p = 0; p < pairs; ++p) {
    if (!coupled[p]) continue;
    cross_block_[p] = hessian_nonzeros_;
    hessian_nonzeros_ += h * h;
  }
  binary_diagonal_ = hessian_nonzeros_;
  hessian_nonzeros_ += this->binaries();
}

int JointProblem::speedBlock(int r) const {
  return r * HessianAccumulator::entries(setup_->horizon(), 0);
}

void JointProblem::bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  const int h = setup_->horizon();
  for (int r = 0; r < setup_->robots(); ++r) {
    robots_[r]->bounds(x_lo + r * h, x_hi + r * h, g_lo + robot_row_begin_[r],
                       g_hi + robot_row_begin_[r]);
  }
  std::copy(binary_lo_.begin(), binary_lo_.end(), x_lo + setup_->speeds());
  std::copy(binary_hi_.begin(), binary_hi_.end(), x_hi + setup_->speeds());
  for (std::size_t i = 0; i < pair_rows_.size(); ++i) {
    g_lo[pair_row_begin_ + i] = pair_rows_[i].lo;
    g_hi[pair_row_begin_ + i] = pair_rows_[i].hi;
  }
  count_.bounds(setup_->profile(0), g_lo + count_row_begin_, g_hi + count_row_begin_);
}

void JointProblem::setPoint(const double* x) {
  x_ = x;
  for (int r = 0; r < setup_->robots(); ++r) robots_[r]->setPoint(x + r * setup_->horizon());
  count_point_.rebind(x, x + setup_->speeds());
}

void JointProblem::samePoint(const double* x) {
  x_ = x;
  for (int r = 0; r < setup_->robots(); ++r) robots_[r]->samePoint(x + r * setup_->horizon());
  count_point_.rebind(x, x + setup_->speeds());
}

double JointProblem::objective() const {
  double f = 0.0;
  for (const auto& own : robots_) f += own->objective();
  return f;
}

void JointProblem::objectiveGradient(double* grad) const {
  std::fill(grad, grad + variables(), 0.0);
  for (int r = 0; r < setup_->robots(); ++r)
    robots_[r]->objectiveGradient(grad + r * setup_->horizon());
}

double JointProblem::pairValue(const PairRow& row) const {
  const RobotPair& pair = setup_->pairs()[row.pair];
  const double d2 = squaredDistance(robots_[pair.a]->point().sample(row.sample),
                                    robots_[pair.b]->point().sample(row.sample).position);
  if (row.binary < 0) return d2;
  const double radius = bigMRadius(row.big_m, row.eta, count_point_.binary(row.binary));
  return d2 - radius * radius;
}

void JointProblem::constraints(double* g) const {
  for (int r = 0; r < setup_->robots(); ++r) robots_[r]->constraints(g + robot_row_begin_[r]);
  for (std::size_t i = 0; i < pair_rows_.size(); ++i)
    g[pair_row_begin_ + i] = pairValue(pair_rows_[i]);
  count_.values(count_point_, g + count_row_begin_);
}

void JointProblem::jacobianPattern(int* row, int* column) const {
  const int h = setup_->horizon();
  for (int r = 0; r < setup_->robots(); ++r) {
    const int begin = robot_jacobian_begin_[r];
    robots_[r]->jacobianPattern(row + begin, column + begin);
    for (int e = begin; e < begin + robots_[r]->jacobianNonZeros(); ++e) {
      row[e] += robot_row_begin_[r];
      column[e] += r * h;
    }
  }
  JacobianPattern pairs(static_cast<int>(pair_rows_.size()), variables(),
                        row + pair_jacobian_begin_, column + pair_jacobian_begin_);
  for (std::size_t i = 0; i < pair_rows_.size(); ++i) {
    const PairRow& pr = pair_rows_[i];
    const RobotPair& pair = setup_->pairs()[pr.pair];
    const int local = static_cast<int>(i);
    addSquaredDistancePattern(setup_->profile(pair.a), local, pr.sample, pairs, pair.a * h);
    addSquaredDistancePattern(setup_->profile(pair.b), local, pr.sample, pairs, pair.b * h);
    if (pr.binary >= 0) pairs.add(local, setup_->speeds() + pr.binary);
  }
  for (int e = pair_jacobian_begin_; e < count_jacobian_begin_; ++e) row[e] += pair_row_begin_;
  // The count set lists binary b at column H + b (one robot's layout): here it is N H + b.
  JacobianPattern counts(count_.rows(), h + binaries(), row + count_jacobian_begin_,
                         column + count_jacobian_begin_);
  count_.jacobianPattern(setup_->profile(0), counts);
  for (int e = count_jacobian_begin_; e < jacobian_nonzeros_; ++e) {
    row[e] += count_row_begin_;
    column[e] += setup_->speeds() - h;
  }
}

void JointProblem::jacobianValues(double* values) const {
  for (int r = 0; r < setup_->robots(); ++r)
    robots_[r]->jacobianValues(values + robot_jacobian_begin_[r]);
  // d|p_a - p_b|^2: each end as the distance of its own point to the other's.
  JacobianValues pairs(count_jacobian_begin_ - pair_jacobian_begin_, values + pair_jacobian_begin_);
  for (const PairRow& pr : pair_rows_) {
    const RobotPair& pair = setup_->pairs()[pr.pair];
    const ProfilePoint& at_a = robots_[pair.a]->point();
    const ProfilePoint& at_b = robots_[pair.b]->point();
    addSquaredDistanceJacobian(at_a, pr.sample, at_b.sample(pr.sample).position, pairs);
    addSquaredDistanceJacobian(at_b, pr.sample, at_a.sample(pr.sample).position, pairs);
    if (pr.binary >= 0)
      pairs.add(2.0 * pr.big_m * bigMRadius(pr.big_m, pr.eta, count_point_.binary(pr.binary)));
  }
  MVPC_CHECK(pairs.count() == count_jacobian_begin_ - pair_jacobian_begin_);
  JacobianValues counts(jacobian_nonzeros_ - count_jacobian_begin_, values + count_jacobian_begin_);
  count_.jacobianValues(count_point_, counts);
}

void JointProblem::hessianPattern(int* row, int* column) const {
  const int h = setup_->horizon();
  for (int r = 0; r < setup_->robots(); ++r) {
    const int begin = speedBlock(r);
    robots_[r]->hessianPattern(row + begin, column + begin);
    for (int e = begin; e < begin + robots_[r]->hessianNonZeros(); ++e) {
      row[e] += r * h;
      column[e] += r * h;
    }
  }
  // Cross block of pair (a, b), a < b: rows b's speeds, columns a's (lower triangle).
  for (std::size_t p = 0; p < cross_block_.size(); ++p) {
    if (cross_block_[p] < 0) continue;
    const RobotPair& pair = setup_->pairs()[p];
    for (int i = 0; i < h; ++i) {
      for (int j = 0; j < h; ++j) {
        row[cross_block_[p] + i * h + j] = pair.b * h + i;
        column[cross_block_[p] + i * h + j] = pair.a * h + j;
      }
    }
  }
  for (int b = 0; b < binaries(); ++b) {
    row[binary_diagonal_ + b] = setup_->speeds() + b;
    column[binary_diagonal_ + b] = setup_->speeds() + b;
  }
}

void JointProblem::hessianValues(const double* lambda, double* values) const {
  std::fill(values, values + hessianNonZeros(), 0.0);
  const int h = setup_->horizon();
  for (int r = 0; r < setup_->robots(); ++r)
    robots_[r]->hessianValues(lambda + robot_row_begin_[r], values + speedBlock(r));
  for (std::size_t i = 0; i < pair_rows_.size(); ++i) {
    const double l = lambda[pair_row_begin_ + i];
    if (l == 0.0) continue;
    const PairRow& pr = pair_rows_[i];
    const RobotPair& pair = setup_->pairs()[pr.pair];
    const ProfilePoint& at_a = robots_[pair.a]->point();
    const ProfilePoint& at_b = robots_[pair.b]->point();
    const path::PathSample& pa = at_a.sample(pr.sample);
    const path::PathSample& pb = at_b.sample(pr.sample);
    // Each end's own curvature, as the distance of its point to the other's ...
    HessianAccumulator block_a(h, values + speedBlock(pair.a));
    HessianAccumulator block_b(h, values + speedBlock(pair.b));
    addSquaredDistanceHessian(at_a, pr.sample, pb.position, l, block_a);
    addSquaredDistanceHessian(at_b, pr.sample, pa.position, l, block_b);
    // ... and the cross term d2/du_a du_b |p_a - p_b|^2 = -2 p_a' . p_b'.
    const double cross = -2.0 * l * pa.first.dot(pb.first);
    const std::vector<double>& wa = setup_->profile(pair.a).sampleArc(pr.sample).w;
    const std::vector<double>& wb = setup_->profile(pair.b).sampleArc(pr.sample).w;
    double* block = values + cross_block_[pr.pair];
    for (std::size_t i2 = 0; i2 < wb.size(); ++i2) {
      for (std::size_t j = 0; j < wa.size(); ++j) block[i2 * h + j] += cross * wb[i2] * wa[j];
    }
    if (pr.binary >= 0) values[binary_diagonal_ + pr.binary] += -2.0 * l * pr.big_m * pr.big_m;
  }
}

}  // namespace mvpc::planner
