// The joint round's MINLP (issue 16): every robot's speeds over the horizon in one NLP,
// with exactly the constraint families of the per-robot problems (DESIGN.md "The problem,
// exactly"), but between robots both ends variable. Variables
//
//   x = [s_0(1..H), s_1(1..H), ..., s_{N-1}(1..H), C(0..B-1)]
//
// robot r's speeds at columns r H .. r H + H - 1, then the relaxed link binaries C_ab(k),
// one per pair and step, shared by both ends (a link binds both).
//
// - Per robot: its own ProblemEvaluator over its columns, with the per-robot sets of
//   constraint_sets.h unchanged — speed bounds, s(1) <= v_turn(u(0)), terminal rest,
//   acceleration (4.11), goal progress u(k) <= U (4.7; u(H) as the resting gap's goal
//   bound), both turn-rate rows (TurnRateCapSet, 4.3); and its objective, the summed
//   distance to goal (4.4): the joint objective is the robots' sum.
// - Per pair and checked sample: |p_a - p_b|^2 >= D_ab^2, D_ab =
//   scenario::enforcedSafeDistance (4.13*), <= eta_d^2 at a step whose link is fixed;
//   per pair and step with a relaxed binary |p_a - p_b|^2 <= (M (1 - C) + eta_d)^2 (4.17).
// - Per robot and step: sum_j C_rj(k) >= n_conn less the fixed links (4.15), the
//   per-robot LinkCountSet read through the binaries' columns.
// Robots at their goals or frozen are variables fixed at rest (speed bounds 0): they
// still count for safety and connectivity.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mvpc_testbed/planner/constraint_sets.h"
#include "mvpc_testbed/planner/links.h"
#include "mvpc_testbed/planner/nlp_problem.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/planner/planner_options.h"
#include "mvpc_testbed/planner/problem_evaluator.h"
#include "mvpc_testbed/planner/request_geometry.h"

namespace mvpc::planner {

// One robot of the joint problem.
struct JointRobot {
  const scenario::Robot* robot = nullptr;
  const TurnRateCap* cap = nullptr;  // null: no turn-rate rows
  RobotState start;
  bool fixed = false;  // held at rest at start.u (at its goal, frozen): no motion to decide
  SolvePath held = SolvePath::kAtGoal;  // why, when fixed: kAtGoal or kFrozen
};

// Robots a < b (indices into the problem's robots) and the distance they must keep.
struct RobotPair {
  int a = 0, b = 0;
  double safe_distance = 0.0;
};

// Joint links: links[k-1] lists the pairs (indices into JointSetup::pairs) linked at step
// k; Binary::id is a pair index too, so branch_and_bound.h searches joint links as it
// searches one robot's.
class JointProblem;

// What every NLP of one joint round shares: the robots' profiles and reach, the pairs.
// Built once per round; each NLP (links fixed, or a branch-and-bound node) is a fresh
// JointProblem over it.
class JointSetup {
 public:
  // `robots`, `settings` and `options` must outlive the setup and every problem built.
  // settings.eta_d is the range links are planned within (scenario::plannedRange).
  JointSetup(const std::vector<JointRobot>& robots, const scenario::PlannerSettings& settings,
             const PlannerOptions& options);
  JointSetup(const JointSetup&) = delete;
  JointSetup& operator=(const JointSetup&) = delete;

  int robots() const { return static_cast<int>(robots_->size()); }
  const JointRobot& robot(int r) const { return (*robots_)[r]; }
  int horizon() const { return settings_->horizon; }
  int speeds() const { return robots() * horizon(); }  // columns before the binaries
  const scenario::PlannerSettings& settings() const { return *settings_; }
  const PlannerOptions& options() const { return *options_; }
  const SpeedProfile& profile(int r) const { return profiles_[r]; }
  const std::vector<RobotPair>& pairs() const { return pairs_; }
  // Robot r alone (no neighbours): for what link_choice.h computes of one robot.
  const PlanRequest& request(int r) const { return requests_[r]; }
  int pairOf(int a, int b) const;  // robot indices, either order

  // Can the pair's robots be within `range` of each other at step k? (Conservative: arc
  // length bounds displacement.)
  bool withinReach(int pair, int k, double range) const;
  // A bound of their distance at step k wherever they can be: the big-M of 4.17.
  double bigM(int pair, int k) const;

  // Every link of `links` fixed (|p_a - p_b| <= eta_d at that step).
  std::unique_ptr<JointProblem> withLinks(const Links& links) const;
  // A branch-and-bound node: `must` fixed, `binaries` relaxed or fixed by `node`, the
  // count rows over them.
  std::unique_ptr<JointProblem> relaxation(const Links& must, const std::vector<Binary>& binaries,
                                           const std::vector<LinkCountRow>& rows,
                                           const Node& node) const;
  // The binaries of every pair that can be linked at a step, except those `must` fixes,
  // and per robot and step a count row where `must` does not reach n_conn. Where a robot
  // can have fewer links than n_conn needs, returns why, else "".
  std::string linkBinaries(const Links& must, std::vector<Binary>* binaries,
                           std::vector<LinkCountRow>* rows) const;
  // links[k-1] without repeats, each pair once.
  static Links distinct(Links links);

 private:
  double reach(int r, int k) const;      // largest u(k) - u(0) of robot r (0 when fixed)
  double startDistance(int pair) const;  // between the pair's start points

  const std::vector<JointRobot>* robots_;
  const scenario::PlannerSettings* settings_;
  const PlannerOptions* options_;
  std::vector<SpeedProfile> profiles_;
  std::vector<PlanRequest> requests_;      // one per robot, alone: for its geometry
  std::vector<RequestGeometry> geometry_;  // its reach and start point
  std::vector<RobotPair> pairs_;
};

class JointProblem : public NlpProblem {
 public:
  // Every link of `fixed` fixed; `binaries` relaxed within [binary_lo, binary_hi], with
  // their big-M rows, and `rows` counting over them.
  JointProblem(const JointSetup& setup, const Links& fixed, const std::vector<Binary>& binaries,
               std::vector<double> binary_lo, std::vector<double> binary_hi,
               const std::vector<LinkCountRow>& rows);
  JointProblem(const JointProblem&) = delete;
  JointProblem& operator=(const JointProblem&) = delete;

  int variables() const override { return setup_->speeds() + binaries(); }
  int rows() const override { return rows_; }
  int jacobianNonZeros() const override { return jacobian_nonzeros_; }
  int hessianNonZeros() const override { return hessian_nonzeros_; }
  int binaries() const { return static_cast<int>(binary_lo_.size()); }
  // Robot r's own NLP: its bounds, rows and objective.
  const ProblemEvaluator& robotProblem(int r) const { return *robots_[r]; }

  void bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const override;
  void setPoint(const double* x) override;
  void samePoint(const double* x) override;
  double objective() const override;
  void objectiveGradient(double* grad) const override;
  void constraints(double* g) const override;
  void jacobianPattern(int* row, int* column) const override;
  void jacobianValues(double* values) const override;
  void hessianPattern(int* row, int* column) const override;
  void hessianValues(const double* lambda, double* values) const override;

 private:
  // lo <= |p_a - p_b|^2 - r^2 <= hi at a sample, r = bigMRadius(C) with a binary, else 0.
  struct PairRow {
    int pair = 0, sample = 0;
    double lo = 0.0, hi = 0.0;
    int binary = -1;
    double big_m = 0.0, eta = 0.0;
  };
  double pairValue(const PairRow& row) const;
  int speedBlock(int r) const;  // first Hessian entry of robot r's speeds

  const JointSetup* setup_;
  std::vector<std::unique_ptr<ProblemEvaluator>> robots_;
  std::vector<int> robot_row_begin_, robot_jacobian_begin_;
  std::vector<PairRow> pair_rows_;
  int pair_row_begin_ = 0, pair_jacobian_begin_ = 0;
  LinkCountSet count_;
  ProfilePoint count_point_;  // reads only the binaries (robot 0's profile, unused speeds)
  int count_row_begin_ = 0, count_jacobian_begin_ = 0;
  std::vector<double> binary_lo_, binary_hi_;
  std::vector<int> cross_block_;  // [pair]: first Hessian entry of its cross block, or -1
  int binary_diagonal_ = 0;       // first Hessian entry of the binaries' diagonal
  int rows_ = 0, jacobian_nonzeros_ = 0, hessian_nonzeros_ = 0;
  const double* x_ = nullptr;
};

}  // namespace mvpc::planner
