#include "mvpc_testbed/eval/measured_run.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mvpc_testbed/check/check.h"

namespace mvpc::eval {

bool PositionTrack::add(double t, const Eigen::Vector2d& p) {
  if (!std::isfinite(t) || !p.allFinite() || (!times_.empty() && t <= times_.back())) return false;
  times_.push_back(t);
  points_.push_back(p);
  return true;
}

Eigen::Vector2d PositionTrack::at(double t) const {
  MVPC_CHECK(!times_.empty());
  if (t <= times_.front()) return points_.front();
  if (t >= times_.back()) return points_.back();
  const size_t i = std::upper_bound(times_.begin(), times_.end(), t) - times_.begin();
  const double f = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  return (1.0 - f) * points_[i - 1] + f * points_[i];
}

MeasuredAudit auditTracks(const scenario::Scenario& scenario,
                          const std::map<int, PositionTrack>& tracks, double epoch, double from,
                          double to, double sample_period, double connectivity_tolerance,
                          const std::map<int, double>& left_at) {
  MVPC_CHECK(sample_period > 0.0);
  MeasuredAudit result;
  result.min_pair_distance = std::numeric_limits<double>::infinity();
  const std::vector<int> ids = scenario.robotIds();
  const auto positionsAt = [&](double t) {
    std::vector<Eigen::Vector2d> p;
    for (int id : ids) p.push_back(tracks.at(id).at(t));
    return p;
  };
  const long samples = static_cast<long>(std::floor((to - from) / sample_period));
  for (long n = 0; n <= samples; ++n) {
    const double t = from + n * sample_period;
    const auto p = positionsAt(t);
    for (size_t a = 0; a < ids.size(); ++a) {
      for (size_t b = a + 1; b < ids.size(); ++b) {
        const double d = (p[a] - p[b]).norm();
        if (d < result.min_pair_distance) {
          result.min_pair_distance = d;
          result.closest_a = ids[a];
          result.closest_b = ids[b];
          result.closest_time = t;
        }
      }
    }
  }
  const double dt = scenario.planner.dt;
  const double range = scenario.planner.eta_d + connectivity_tolerance;
  for (long k = static_cast<long>(std::ceil((from - epoch) / dt)); epoch + k * dt <= to; ++k) {
    const double t = epoch + k * dt;
    const auto p = positionsAt(t);
    std::vector<char> in(ids.size());
    for (size_t a = 0; a < ids.size(); ++a) {
      const auto left = left_at.find(ids[a]);
      in[a] = left == left_at.end() || t < left->second;
    }
    const int in_fleet = static_cast<int>(std::count(in.begin(), in.end(), 1));
    ++result.step_instants;
    for (size_t a = 0; a < ids.size(); ++a) {
      if (!in[a]) continue;
      int neighbours = 0;
      for (size_t b = 0; b < ids.size(); ++b)
        neighbours += b != a && in[b] && (p[a] - p[b]).norm() <= range;
      // A fleet of fewer robots than n_conn + 1 can only ask for all of them.
      const int needed = std::min<int>(scenario.planner.n_conn, in_fleet - 1);
      result.connectivity_violations += neighbours < needed;
    }
  }
  return result;
}

double rmsError(const std::vector<TimedPoint>& reference, const PositionTrack& actual) {
  if (actual.empty()) return -1.0;
  double sum = 0.0;
  long n = 0;
  for (const TimedPoint& r : reference) {
    if (r.t < actual.front() || r.t > actual.back()) continue;
    sum += (r.p - actual.at(r.t)).squaredNorm();
    ++n;
  }
  return n == 0 ? -1.0 : std::sqrt(sum / n);
}

}  // namespace mvpc::eval
