// Where a robot and its neighbours can be over one request's horizon: how far the robot
// can get, the neighbours' planned points at every sample instant, and whether a
// neighbour can come within a range. Computed once per solve; the problem builder and the
// link choice read it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mvpc_testbed/planner/plan_request.h"

namespace mvpc::planner {

class RequestGeometry {
 public:
  // `request` must outlive the geometry.
  RequestGeometry(const PlanRequest& request, int samples_per_step);

  int horizon() const { return static_cast<int>(reach_.size()); }
  // Largest possible u(k) - u(0) (accelerating flat out), k = 1..H.
  double reach(int k) const { return reach_[k - 1]; }
  const Eigen::Vector2d& here() const { return here_; }  // the robot at its start
  // Neighbour n's planned point at sub-instant j (1..m) of step k, and at instant k.
  const Eigen::Vector2d& target(std::size_t n, int k, int j) const {
    return targets_[(n * horizon() + (k - 1)) * samples_per_step_ + (j - 1)];
  }
  const Eigen::Vector2d& instantTarget(std::size_t n, int k) const {
    return target(n, k, samples_per_step_);
  }
  // Can neighbour n possibly be within `range` of this robot at step k? (Conservative:
  // arc length bounds displacement. For the safety rows, which must miss nothing.)
  bool withinReach(std::size_t n, int k, double range) const;
  // Is neighbour n within eta_d of some point the robot can be at, at step k? (Sampled
  // along the reachable stretch of path. For link candidates: a link the robot cannot
  // really make only turns a solvable problem into an infeasible one.)
  bool linkable(std::size_t n, int k) const;

 private:
  const PlanRequest* request_;
  int samples_per_step_;
  std::vector<double> reach_;
  std::vector<Eigen::Vector2d> targets_;  // neighbour-major: [(n H + k - 1) m + j - 1]
  Eigen::Vector2d here_;
  // Arc lengths the robot can be at, at step k: [slowest_[k-1], fastest_[k-1]].
  std::vector<double> slowest_, fastest_;
};

}  // namespace mvpc::planner
