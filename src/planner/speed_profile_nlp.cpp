#include "speed_profile_nlp.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace mvpc::planner {

using Ipopt::Index;
using Ipopt::Number;

SpeedProfileNlp::SpeedProfileNlp(const NlpSpec& spec) : spec_(spec) {
  const int h = spec_.horizon;
  nc_ = static_cast<int>(spec_.c_lo.size());
  n_ = h + nc_;
  progress_rows_ = spec_.u_max < kInfinity ? h : 0;
  cap_rows_ = spec_.cap != nullptr ? h - 1 : 0;
  progress_begin_ = h;
  cap_begin_ = progress_begin_ + progress_rows_;
  distance_begin_ = cap_begin_ + cap_rows_;
  cardinality_begin_ = distance_begin_ + static_cast<int>(spec_.distances.size());
  m_ = cardinality_begin_ + static_cast<int>(spec_.cardinalities.size());

  nnz_jac_ = 2 * h - 1;
  for (int k = 0; k < progress_rows_; ++k)
    nnz_jac_ += static_cast<int>(spec_.step_arcs[k].w.size());
  for (int i = 1; i <= cap_rows_; ++i)
    nnz_jac_ += static_cast<int>(spec_.step_arcs[i - 1].w.size()) + 1;
  for (const DistanceConstraint& d : spec_.distances) {
    nnz_jac_ += static_cast<int>(spec_.samples[d.sample].w.size()) + (d.relaxed >= 0 ? 1 : 0);
  }
  for (const CardinalityConstraint& c : spec_.cardinalities)
    nnz_jac_ += static_cast<int>(c.indices.size());
  nnz_hess_ = h * (h + 1) / 2 + nc_;

  sample_eval_.resize(spec_.samples.size());
  step_u_.resize(h);
  objective_gradient_.assign(h, 0.0);
  for (const AffineArc& a : spec_.step_arcs) {
    for (std::size_t m = 0; m < a.w.size(); ++m) objective_gradient_[m] -= a.w[m];
  }
}

double SpeedProfileNlp::arc(const AffineArc& a, const double* x) const {
  double u = a.c0;
  for (std::size_t m = 0; m < a.w.size(); ++m) u += a.w[m] * x[m];
  return u;
}

void SpeedProfileNlp::updateSamples(const double* x) {
  for (std::size_t i = 0; i < spec_.samples.size(); ++i) {
    sample_eval_[i] = spec_.path->sample(arc(spec_.samples[i], x));
  }
  for (int k = 0; k < spec_.horizon; ++k) step_u_[k] = arc(spec_.step_arcs[k], x);
}

bool SpeedProfileNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                                   IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = nnz_jac_;
  nnz_h_lag = nnz_hess_;
  index_style = C_STYLE;
  return true;
}

bool SpeedProfileNlp::get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                                      Number* g_u) {
  const int h = spec_.horizon;
  for (int i = 0; i < h; ++i) {
    x_l[i] = 0.0;
    x_u[i] = spec_.s_max;
  }
  if (spec_.cap != nullptr) {
    // s(1) <= v_turn(u(0)): u(0) is known, so this one is a bound.
    x_u[0] = std::min(x_u[0], std::max(0.0, spec_.cap->value(spec_.start_u)));
  }
  if (spec_.end_at_rest) x_u[h - 1] = 0.0;
  for (int c = 0; c < nc_; ++c) {
    x_l[h + c] = spec_.c_lo[c];
    x_u[h + c] = spec_.c_hi[c];
  }
  const double dv_lo = spec_.a_min * spec_.dt, dv_hi = spec_.a_max * spec_.dt;
  g_l[accelRow(0)] = spec_.start_s + dv_lo;
  g_u[accelRow(0)] = spec_.start_s + dv_hi;
  for (int k = 1; k < h; ++k) {
    g_l[accelRow(k)] = dv_lo;
    g_u[accelRow(k)] = dv_hi;
  }
  for (int k = 0; k < progress_rows_; ++k) {
    g_l[progressRow(k)] = -kInfinity;
    g_u[progressRow(k)] = spec_.u_max - spec_.step_arcs[k].c0;
  }
  if (progress_rows_ > 0) {
    const int last = progress_rows_ - 1;
    const double c0 = spec_.step_arcs[last].c0;
    if (spec_.terminal_lo > -kInfinity) g_l[progressRow(last)] = spec_.terminal_lo - c0;
    g_u[progressRow(last)] = std::min(spec_.u_max, spec_.terminal_hi) - c0;
  }
  for (int i = 1; i <= cap_rows_; ++i) {
    g_l[capRow(i)] = -kInfinity;
    g_u[capRow(i)] = 0.0;
  }
  for (std::size_t i = 0; i < spec_.distances.size(); ++i) {
    const DistanceConstraint& d = spec_.distances[i];
    g_l[distanceRow(static_cast<int>(i))] = d.relaxed >= 0 ? -kInfinity : d.lo;
    g_u[distanceRow(static_cast<int>(i))] = d.relaxed >= 0 ? 0.0 : d.hi;
  }
  for (std::size_t i = 0; i < spec_.cardinalities.size(); ++i) {
    g_l[cardinalityRow(static_cast<int>(i))] = spec_.cardinalities[i].rhs;
    g_u[cardinalityRow(static_cast<int>(i))] = kInfinity;
  }
  return true;
}

bool SpeedProfileNlp::get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index,
                                         bool, Number*) {
  assert(static_cast<int>(spec_.start.size()) == n);
  (void)n;
  std::copy(spec_.start.begin(), spec_.start.end(), x);
  return true;
}

// Ipopt's new_x == false means "same x as the last call to any eval": every eval keeps
// the sample cache current, or a later eval_g(new_x = false) would read a stale one.
bool SpeedProfileNlp::eval_f(Index, const Number* x, bool new_x, Number& obj_value) {
  if (new_x) updateSamples(x);
  // sum_k (U - u(k)); the constant U H does not change the minimiser but keeps the
  // reported value the seed's "distance to goal".
  double f = 0.0;
  const double goal = spec_.u_max < kInfinity ? spec_.u_max : 0.0;
  for (int k = 0; k < spec_.horizon; ++k) f += goal - arc(spec_.step_arcs[k], x);
  obj_value = f;
  return true;
}

bool SpeedProfileNlp::eval_grad_f(Index, const Number* x, bool new_x, Number* grad_f) {
  if (new_x) updateSamples(x);
  for (int i = 0; i < n_; ++i) grad_f[i] = i < spec_.horizon ? objective_gradient_[i] : 0.0;
  return true;
}

void SpeedProfileNlp::evalConstraints(const double* x, double* g) {
  const int h = spec_.horizon;
  g[accelRow(0)] = x[0];
  for (int k = 1; k < h; ++k) g[accelRow(k)] = x[k] - x[k - 1];
  for (int k = 0; k < progress_rows_; ++k) g[progressRow(k)] = step_u_[k] - spec_.step_arcs[k].c0;
  for (int i = 1; i <= cap_rows_; ++i) g[capRow(i)] = x[i] - spec_.cap->value(step_u_[i - 1]);
  for (std::size_t i = 0; i < spec_.distances.size(); ++i) {
    const DistanceConstraint& d = spec_.distances[i];
    const double d2 = (sample_eval_[d.sample].position - d.target).squaredNorm();
    if (d.relaxed >= 0) {
      const double radius = d.big_m * (1.0 - x[h + d.relaxed]) + d.eta;
      g[distanceRow(static_cast<int>(i))] = d2 - radius * radius;
    } else {
      g[distanceRow(static_cast<int>(i))] = d2;
    }
  }
  for (std::size_t i = 0; i < spec_.cardinalities.size(); ++i) {
    double sum = 0.0;
    for (int c : spec_.cardinalities[i].indices) sum += x[h + c];
    g[cardinalityRow(static_cast<int>(i))] = sum;
  }
}

bool SpeedProfileNlp::eval_g(Index, const Number* x, bool new_x, Index, Number* g) {
  if (new_x) updateSamples(x);
  evalConstraints(x, g);
  return true;
}

bool SpeedProfileNlp::eval_jac_g(Index, const Number* x, bool new_x, Index, Index, Index* iRow,
                                 Index* jCol, Number* values) {
  const int h = spec_.horizon;
  if (values == nullptr) {
    int e = 0;
    const auto put = [&](int r, int c) {
      iRow[e] = r;
      jCol[e] = c;
      ++e;
    };
    put(accelRow(0), 0);
    for (int k = 1; k < h; ++k) {
      put(accelRow(k), k - 1);
      put(accelRow(k), k);
    }
    for (int k = 0; k < progress_rows_; ++k) {
      for (std::size_t m = 0; m < spec_.step_arcs[k].w.size(); ++m)
        put(progressRow(k), static_cast<int>(m));
    }
    for (int i = 1; i <= cap_rows_; ++i) {
      for (std::size_t m = 0; m < spec_.step_arcs[i - 1].w.size(); ++m)
        put(capRow(i), static_cast<int>(m));
      put(capRow(i), i);
    }
    for (std::size_t i = 0; i < spec_.distances.size(); ++i) {
      const DistanceConstraint& d = spec_.distances[i];
      for (std::size_t m = 0; m < spec_.samples[d.sample].w.size(); ++m) {
        put(distanceRow(static_cast<int>(i)), static_cast<int>(m));
      }
      if (d.relaxed >= 0) put(distanceRow(static_cast<int>(i)), h + d.relaxed);
    }
    for (std::size_t i = 0; i < spec_.cardinalities.size(); ++i) {
      for (int c : spec_.cardinalities[i].indices) put(cardinalityRow(static_cast<int>(i)), h + c);
    }
    assert(e == nnz_jac_);
    return true;
  }
  if (new_x) updateSamples(x);
  int e = 0;
  values[e++] = 1.0;
  for (int k = 1; k < h; ++k) {
    values[e++] = -1.0;
    values[e++] = 1.0;
  }
  for (int k = 0; k < progress_rows_; ++k) {
    for (double w : spec_.step_arcs[k].w) values[e++] = w;
  }
  for (int i = 1; i <= cap_rows_; ++i) {
    double v = 0.0, dv = 0.0, ddv = 0.0;
    spec_.cap->evaluate(step_u_[i - 1], &v, &dv, &ddv);
    for (double w : spec_.step_arcs[i - 1].w) values[e++] = -dv * w;
    values[e++] = 1.0;
  }
  for (const DistanceConstraint& d : spec_.distances) {
    const path::PathSample& p = sample_eval_[d.sample];
    const double along = 2.0 * (p.position - d.target).dot(p.first);
    for (double w : spec_.samples[d.sample].w) values[e++] = along * w;
    if (d.relaxed >= 0) {
      const double radius = d.big_m * (1.0 - x[h + d.relaxed]) + d.eta;
      values[e++] = 2.0 * d.big_m * radius;
    }
  }
  for (const CardinalityConstraint& c : spec_.cardinalities) {
    for (std::size_t j = 0; j < c.indices.size(); ++j) values[e++] = 1.0;
  }
  assert(e == nnz_jac_);
  return true;
}

bool SpeedProfileNlp::eval_h(Index, const Number* x, bool new_x, Number, Index,
                             const Number* lambda, bool, Index, Index* iRow, Index* jCol,
                             Number* values) {
  const int h = spec_.horizon;
  const auto lower = [](int r, int c) { return r * (r + 1) / 2 + c; };
  if (values == nullptr) {
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c <= r; ++c) {
        iRow[lower(r, c)] = r;
        jCol[lower(r, c)] = c;
      }
    }
    for (int c = 0; c < nc_; ++c) {
      iRow[h * (h + 1) / 2 + c] = h + c;
      jCol[h * (h + 1) / 2 + c] = h + c;
    }
    return true;
  }
  if (new_x) updateSamples(x);
  std::fill(values, values + nnz_hess_, 0.0);
  // The objective and the linear rows have no curvature. Each nonlinear row adds
  // lambda * g''(u) w w^T for its arc u = c0 + w . s.
  const auto add_outer = [&](const std::vector<double>& w, double scale) {
    for (std::size_t r = 0; r < w.size(); ++r) {
      const double wr = scale * w[r];
      for (std::size_t c = 0; c <= r; ++c)
        values[lower(static_cast<int>(r), static_cast<int>(c))] += wr * w[c];
    }
  };
  for (int i = 1; i <= cap_rows_; ++i) {
    double v = 0.0, dv = 0.0, ddv = 0.0;
    spec_.cap->evaluate(step_u_[i - 1], &v, &dv, &ddv);
    add_outer(spec_.step_arcs[i - 1].w, -lambda[capRow(i)] * ddv);
  }
  for (std::size_t i = 0; i < spec_.distances.size(); ++i) {
    const DistanceConstraint& d = spec_.distances[i];
    const double l = lambda[distanceRow(static_cast<int>(i))];
    if (l == 0.0) continue;
    const path::PathSample& p = sample_eval_[d.sample];
    const double curvature = 2.0 * (p.first.squaredNorm() + (p.position - d.target).dot(p.second));
    add_outer(spec_.samples[d.sample].w, l * curvature);
    if (d.relaxed >= 0) values[h * (h + 1) / 2 + d.relaxed] += -l * 2.0 * d.big_m * d.big_m;
  }
  return true;
}

void SpeedProfileNlp::finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                                        const Number*, const Number*, Index, const Number*,
                                        const Number*, Number obj_value, const Ipopt::IpoptData*,
                                        Ipopt::IpoptCalculatedQuantities*) {
  result_.x.assign(x, x + n);
  result_.objective = obj_value;
  result_.solved = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  switch (status) {
    case Ipopt::SUCCESS:
      result_.status = "solved";
      break;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      result_.status = "acceptable";
      break;
    case Ipopt::LOCAL_INFEASIBILITY:
      result_.status = "locally infeasible";
      break;
    case Ipopt::MAXITER_EXCEEDED:
      result_.status = "iteration limit";
      break;
    case Ipopt::CPUTIME_EXCEEDED:
      result_.status = "time budget exceeded";
      break;
    case Ipopt::RESTORATION_FAILURE:
      result_.status = "restoration failed";
      break;
    default:
      result_.status = "ipopt status " + std::to_string(static_cast<int>(status));
      break;
  }
}

double SpeedProfileNlp::maxViolation(const std::vector<double>& x) {
  std::vector<double> xl(n_), xu(n_), gl(m_), gu(m_), g(m_);
  get_bounds_info(n_, xl.data(), xu.data(), m_, gl.data(), gu.data());
  updateSamples(x.data());
  evalConstraints(x.data(), g.data());
  double worst = 0.0;
  for (int i = 0; i < n_; ++i) worst = std::max({worst, xl[i] - x[i], x[i] - xu[i]});
  for (int i = 0; i < m_; ++i) worst = std::max({worst, gl[i] - g[i], g[i] - gu[i]});
  return worst;
}

}  // namespace mvpc::planner
