#include "mvpc_testbed/planner/request_geometry.h"

#include <algorithm>
#include <cmath>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/planner/constraint_set.h"

namespace mvpc::planner {

std::size_t neighbourIndex(const PlanRequest& request, int id) {
  std::size_t n = 0;
  while (n < request.others.size() && request.others[n].robot->id != id) ++n;
  MVPC_CHECK_MSG(n < request.others.size(),
                 "link to robot " + std::to_string(id) + ", which is not a neighbour");
  return n;
}

RequestGeometry::RequestGeometry(const PlanRequest& rq, int samples_per_step)
    : request_(&rq), samples_per_step_(samples_per_step) {
  const int h = rq.settings->horizon, m = samples_per_step;
  const double dt = rq.settings->dt;
  reach_.resize(h);
  slowest_.resize(h);
  fastest_.resize(h);
  const scenario::Limits& l = rq.robot->limits;
  double s = rq.start.s, u = 0.0, s_brake = rq.start.s, u_brake = 0.0;
  const double u_end = rq.robot->loop ? kInfinity : rq.robot->path.length();
  for (int k = 0; k < h; ++k) {
    const double next = std::min(l.s_max, s + l.a_max * dt);
    u += 0.5 * (s + next) * dt;
    s = next;
    reach_[k] = u;
    const double slower = std::max(0.0, s_brake + l.a_min * dt);
    u_brake += 0.5 * (s_brake + slower) * dt;
    s_brake = slower;
    slowest_[k] = std::min(u_end, rq.start.u + u_brake);
    fastest_[k] = std::min(u_end, rq.start.u + u);
  }
  here_ = rq.robot->path.position(rq.start.u);
  targets_.resize(rq.others.size() * h * m);
  for (std::size_t n = 0; n < rq.others.size(); ++n) {
    const Neighbour& nb = rq.others[n];
    for (int k = 1; k <= h; ++k) {
      for (int j = 1; j <= m; ++j) {
        double u_j = 0.0, s_j = 0.0;
        nb.plan->stateAt((k - 1 + static_cast<double>(j) / m) * dt, &u_j, &s_j);
        targets_[(n * h + (k - 1)) * m + (j - 1)] = nb.robot->path.position(u_j);
      }
    }
  }
}

bool RequestGeometry::withinReach(std::size_t n, int k, double range) const {
  return (instantTarget(n, k) - here_).norm() <= range + reach_[k - 1] + 1e-9;
}

bool RequestGeometry::linkable(std::size_t n, int k) const {
  const double eta = request_->settings->eta_d;
  if (!withinReach(n, k, eta)) return false;
  const double lo = slowest_[k - 1], hi = fastest_[k - 1];
  const int samples = std::max(2, static_cast<int>(std::ceil((hi - lo) / 0.05)));
  for (int i = 0; i <= samples; ++i) {
    const double u = lo + (hi - lo) * i / samples;
    if ((request_->robot->path.position(u) - instantTarget(n, k)).norm() <= eta + kLinkSlack)
      return true;
  }
  return false;
}

}  // namespace mvpc::planner
