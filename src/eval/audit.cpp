#include "mvpc_testbed/eval/audit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvpc_testbed/check/check.h"

namespace mvpc::eval {

double arcLengthWithinStep(double u0, double s0, double s1, double dt, double tau) {
  return u0 + s0 * tau + 0.5 * (s1 - s0) / dt * tau * tau;
}

namespace {

// Keeps the sample of largest ratio.
void keepWorst(LimitPeak* peak, double value, double limit, int robot, double time) {
  const LimitPeak candidate{value, limit, robot, time};
  if (peak->robot < 0 || candidate.ratio() > peak->ratio()) *peak = candidate;
}

// One robot's limits over its steps, at the sub-samples q = k m .. (k + 1) m of step k
// (u, s: every sub-sample, the instants at q = k m).
void auditLimits(const scenario::Robot& robot, const std::vector<double>& u,
                 const std::vector<double>& s, int m, double dt, const AuditSettings& settings,
                 AuditResult* result) {
  const scenario::Limits& limits = robot.limits;
  const bool open = !robot.loop;
  const double goal = robot.path.length();
  const std::size_t steps = (u.size() - 1) / m;
  for (std::size_t q = 0; q < u.size(); ++q) result->min_speed = std::min(result->min_speed, s[q]);
  for (std::size_t k = 0; k < steps; ++k) {
    const double a = (s[(k + 1) * m] - s[k * m]) / dt;
    keepWorst(&result->peak_acceleration, std::abs(a), a >= 0.0 ? limits.a_max : -limits.a_min,
              robot.id, k * dt);
    if (a > limits.a_max + settings.acceleration_tolerance ||
        a < limits.a_min - settings.acceleration_tolerance) {
      ++result->acceleration_violations;
    }
    bool speed = false, turn = false, overrun = false;
    for (std::size_t q = k * m; q <= (k + 1) * m; ++q) {
      const double t = dt * static_cast<double>(q) / m;
      keepWorst(&result->peak_speed, s[q], limits.s_max, robot.id, t);
      speed |= s[q] < -settings.speed_tolerance || s[q] > limits.s_max + settings.speed_tolerance;
      const double omega = std::abs(s[q] * robot.path.curvature(u[q]));
      keepWorst(&result->peak_turn_rate, omega, limits.omega_max, robot.id, t);
      turn |= omega > limits.omega_max + settings.turn_rate_tolerance;
      if (open) {
        keepWorst(&result->peak_progress, u[q], goal, robot.id, t);
        overrun |= u[q] > goal + settings.overrun_tolerance;
      }
    }
    result->speed_violations += speed;
    result->turn_rate_violations += turn;
    result->goal_overrun_violations += overrun;
  }
}

}  // namespace

AuditResult audit(const scenario::Scenario& sc, const std::vector<ExecutedTrajectory>& runs,
                  const AuditSettings& settings) {
  MVPC_CHECK(runs.size() == sc.robots.size());
  MVPC_CHECK(settings.subsamples >= 1);
  AuditResult result;
  result.min_pair_distance = std::numeric_limits<double>::infinity();
  result.min_speed = std::numeric_limits<double>::infinity();
  const std::size_t n = runs.size();
  const std::size_t instants = n > 0 ? runs.front().u.size() : 0;
  const double dt = sc.planner.dt;
  std::vector<const scenario::Robot*> robots;
  for (const ExecutedTrajectory& r : runs) {
    MVPC_CHECK(r.u.size() == instants && r.s.size() == instants);
    robots.push_back(&sc.robot(r.robot_id));
  }
  // Arc length, speed and position at every sub-sample: [robot][k * m + j], j = 0..m-1,
  // plus the last instant.
  const int m = settings.subsamples;
  const std::size_t samples = instants == 0 ? 0 : (instants - 1) * m + 1;
  std::vector<std::vector<double>> us(n, std::vector<double>(samples)),
      ss(n, std::vector<double>(samples));
  std::vector<std::vector<Eigen::Vector2d>> pos(n, std::vector<Eigen::Vector2d>(samples));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k + 1 < instants; ++k) {
      const double s0 = runs[i].s[k], s1 = runs[i].s[k + 1];
      for (int j = 0; j < m; ++j) {
        const double tau = dt * j / m;
        us[i][k * m + j] = arcLengthWithinStep(runs[i].u[k], s0, s1, dt, tau);
        ss[i][k * m + j] = s0 + (s1 - s0) * j / m;
      }
    }
    if (samples > 0) {
      us[i][samples - 1] = runs[i].u.back();
      ss[i][samples - 1] = runs[i].s.back();
    }
    for (std::size_t q = 0; q < samples; ++q) pos[i][q] = robots[i]->path.position(us[i][q]);
    if (samples > 0) auditLimits(*robots[i], us[i], ss[i], m, dt, settings, &result);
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
  result.all_arrived = true;
  bool any_goal = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (robots[i]->loop) continue;
    any_goal = true;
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
    result.all_arrived &= arrived;
  }
  if (!result.all_arrived || !any_goal) result.completion_time = -1.0;
  return result;
}

}  // namespace mvpc::eval
