// Audits of a run from measured (or simulated true) positions over time, the way a lab
// checks a real run: positions interpolated between samples, minimum pairwise distance
// against d_safe, neighbours within eta_d at the step instants, tracking error.
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

// One robot's positions over time, linearly interpolated between samples.
class PositionTrack {
 public:
  // False (and ignored) unless t is later than the last sample and p is finite.
  bool add(double t, const Eigen::Vector2d& p);
  bool empty() const { return times_.empty(); }
  double front() const { return times_.front(); }
  double back() const { return times_.back(); }
  // Clamped to the first and last samples outside [front(), back()]. Not empty.
  Eigen::Vector2d at(double t) const;

 private:
  std::vector<double> times_;
  std::vector<Eigen::Vector2d> points_;
};

struct MeasuredAudit {
  double min_pair_distance = 0.0;  // m, over every sample
  int closest_a = -1, closest_b = -1;
  double closest_time = 0.0;  // s
  // (robot, step instant) pairs with fewer than n_conn others within eta_d + tolerance.
  int connectivity_violations = 0;
  int step_instants = 0;
};

// Pairwise distances every `sample_period` over [from, to]; connectivity at the step
// instants epoch + k dt within [from, to]. Every robot of the scenario needs a track.
// A robot in `left_at` (id -> s) left the fleet then (it dropped out): from that instant on
// it is no one's neighbour and needs none; it still counts for the distances (it is still
// there).
MeasuredAudit auditTracks(const scenario::Scenario& scenario,
                          const std::map<int, PositionTrack>& tracks, double epoch, double from,
                          double to, double sample_period, double connectivity_tolerance,
                          const std::map<int, double>& left_at = {});

// Root mean square of |reference(t) - actual.at(t)| over the reference samples in
// [actual.front(), actual.back()]; -1 when none lies there.
struct TimedPoint {
  double t = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
};
double rmsError(const std::vector<TimedPoint>& reference, const PositionTrack& actual);

}  // namespace mvpc::eval
