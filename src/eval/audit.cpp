#include "mvpc_testbed/eval/audit.h"

#include <cmath>
#include <limits>

#include "mvpc_testbed/check/check.h"

namespace mvpc::eval {

double arcLengthWithinStep(double u0, double s0, double s1, double dt, double tau) {
  return u0 + s0 * tau + 0.5 * (s1 - s0) / dt * tau * tau;
}

AuditResult audit(const scenario::Scenario& sc, const std::vector<ExecutedTrajectory>& runs,
                  const AuditSettings& settings) {
  MVPC_CHECK(runs.size() == sc.robots.size());
  AuditResult result;
  result.min_pair_distance = std::numeric_limits<double>::infinity();
  const std::size_t n = runs.size();
  const std::size_t instants = n > 0 ? runs.front().u.size() : 0;
  const double dt = sc.planner.dt;
  std::vector<const scenario::Robot*> robots;
  for (const ExecutedTrajectory& r : runs) {
    MVPC_CHECK(r.u.size() == instants && r.s.size() == instants);
    robots.push_back(&sc.robot(r.robot_id));
  }
  // Positions at every sub-sample: [robot][k * m + j], j = 0..m-1, plus the last instant.
  const int m = settings.subsamples;
  const std::size_t samples = instants == 0 ? 0 : (instants - 1) * m + 1;
  std::vector<std::vector<Eigen::Vector2d>> pos(n, std::vector<Eigen::Vector2d>(samples));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k + 1 < instants; ++k) {
      for (int j = 0; j < m; ++j) {
        const double u =
            arcLengthWithinStep(runs[i].u[k], runs[i].s[k], runs[i].s[k + 1], dt, dt * j / m);
        pos[i][k * m + j] = robots[i]->path.position(u);
      }
    }
    if (samples > 0) pos[i][samples - 1] = robots[i]->path.position(runs[i].u.back());
  }
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const std::size_t steps = instants > 1 ? instants - 1 : instants;
      for (std::size_t k = 0; k < steps; ++k) {
        bool violated = false;
        const std::size_t last = std::min(samples - 1, (k + 1) * m);
        for (std::size_t q = k * m; q <= last; ++q) {
          const double d = (pos[a][q] - pos[b][q]).norm();
          if (d < result.min_pair_distance) {
            result.min_pair_distance = d;
            result.closest_a = runs[a].robot_id;
            result.closest_b = runs[b].robot_id;
            result.closest_time = dt * static_cast<double>(q) / m;
          }
          violated |= d < sc.planner.d_safe - settings.tolerance;
        }
        if (violated) ++result.safety_violations;
      }
    }
  }
  for (std::size_t k = 0; k < instants; ++k) {
    for (std::size_t a = 0; a < n; ++a) {
      int neighbours = 0;
      for (std::size_t b = 0; b < n; ++b) {
        if (a != b &&
            (pos[a][k * m] - pos[b][k * m]).norm() <= sc.planner.eta_d + settings.tolerance) {
          ++neighbours;
        }
      }
      if (neighbours < sc.planner.n_conn) ++result.connectivity_violations;
    }
  }
  bool all = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (robots[i]->loop) {
      all = false;
      continue;
    }
    const double goal = robots[i]->path.length();
    bool arrived = false;
    for (std::size_t k = 0; k < instants && !arrived; ++k) {
      if (runs[i].u[k] >= goal - settings.arrival_tolerance &&
          runs[i].s[k] <= settings.arrival_tolerance) {
        result.arrival_time[runs[i].robot_id] = k * dt;
        result.completion_time = std::max(result.completion_time, k * dt);
        arrived = true;
      }
    }
    all &= arrived;
  }
  if (!all) result.completion_time = -1.0;
  return result;
}

}  // namespace mvpc::eval
