// The per-robot continuous problem handed to Ipopt (internal to the planner module).
//
// Variables x = [s(1..H), C(0..nc-1)]: the speeds at the step instants and the relaxed
// connectivity binaries still free in a branch-and-bound node (nc = 0 on the fast path,
// where the choices are fixed). Every arc length the constraints use is affine in s:
// u = c0 + w . s (speed linear within a step), so only ps(u) is nonlinear.
#pragma once

#include <IpTNLP.hpp>
#include <limits>
#include <vector>

#include "mvpc_testbed/path/spline_path.h"
#include "mvpc_testbed/planner/turn_rate_cap.h"

namespace mvpc::planner {

constexpr double kInfinity = 1e20;  // Ipopt's default nlp_upper_bound_inf

// u = c0 + sum_m w[m] s(m+1).
struct AffineArc {
  double c0 = 0.0;
  std::vector<double> w;
};

// lo <= |ps(u(sample)) - target|^2 <= hi. With relaxed >= 0 the upper bound becomes
// (big_m (1 - C[relaxed]) + eta)^2 (4.14 as 4.17) and `hi` is ignored.
struct DistanceConstraint {
  int sample = 0;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double lo = -kInfinity;
  double hi = kInfinity;
  int relaxed = -1;
  double big_m = 0.0;
  double eta = 0.0;
};

// sum of C[indices] >= rhs (4.15).
struct CardinalityConstraint {
  std::vector<int> indices;
  double rhs = 0.0;
};

struct NlpSpec {
  const path::SplinePath* path = nullptr;
  const TurnRateCap* cap = nullptr;  // null: no turn-rate constraint
  int horizon = 0;
  double dt = 1.0;
  double start_u = 0.0;
  double start_s = 0.0;
  double s_max = 0.0;
  double a_min = 0.0, a_max = 0.0;
  double u_max = kInfinity;  // path length for an open path
  // Where the plan may come to rest: terminal_lo <= u(H) <= terminal_hi (open paths).
  double terminal_lo = -kInfinity, terminal_hi = kInfinity;
  bool end_at_rest = true;
  std::vector<AffineArc> step_arcs;  // u(k), k = 1..H (objective, progress, turn cap)
  std::vector<AffineArc> samples;    // positions the distance constraints use
  std::vector<DistanceConstraint> distances;
  std::vector<CardinalityConstraint> cardinalities;
  std::vector<double> c_lo, c_hi;  // bounds of the relaxed binaries
  std::vector<double> start;       // initial point, size H + nc
};

struct NlpResult {
  bool solved = false;
  int iterations = 0;
  double objective = 0.0;
  std::vector<double> x;
  std::string status;
};

class SpeedProfileNlp : public Ipopt::TNLP {
 public:
  explicit SpeedProfileNlp(const NlpSpec& spec);

  const NlpResult& result() const { return result_; }
  // Largest violation of any constraint or bound at x (own check, not Ipopt's).
  double maxViolation(const std::vector<double>& x);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  // Constraint rows, in order.
  int accelRow(int k) const { return k; }  // k = 0..H-1
  int progressRow(int k) const { return progress_begin_ + k; }
  int capRow(int k) const { return cap_begin_ + k - 1; }  // k = 1..H-1 (speed index)
  int distanceRow(int i) const { return distance_begin_ + i; }
  int cardinalityRow(int i) const { return cardinality_begin_ + i; }

  double arc(const AffineArc& a, const double* x) const;
  void updateSamples(const double* x);
  void evalConstraints(const double* x, double* g);

  const NlpSpec& spec_;
  int n_ = 0, m_ = 0, nc_ = 0;
  int progress_begin_ = 0, cap_begin_ = 0, distance_begin_ = 0, cardinality_begin_ = 0;
  int progress_rows_ = 0, cap_rows_ = 0;
  int nnz_jac_ = 0, nnz_hess_ = 0;
  // Per-sample evaluation cache for the current x.
  std::vector<path::PathSample> sample_eval_;
  std::vector<double> step_u_;
  std::vector<double> objective_gradient_;
  NlpResult result_;
};

}  // namespace mvpc::planner
