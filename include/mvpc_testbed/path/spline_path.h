// A robot's fixed path: a planar C2 piecewise-cubic curve ps(u) through waypoints,
// parameterised by arc length u in [0, U].
//
// Construction: a chordal cubic spline through the waypoints (not-a-knot ends, or
// periodic for a closed path), then numerical re-parameterisation by arc length: the
// chordal curve is sampled at exact arc-length spacing (every waypoint is a sample, so
// the curve's third-derivative jumps sit on knots) and interpolated again, refining the
// spacing until | |dps/du| - 1 | <= kUnitSpeedTolerance on a check grid in every piece.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "mvpc_testbed/path/cubic_spline.h"

namespace mvpc::path {

struct PathSample {
  Eigen::Vector2d position;  // ps(u)
  Eigen::Vector2d first;     // dps/du (unit tangent)
  Eigen::Vector2d second;    // d2ps/du2 (normal times signed curvature)
};

class SplinePath {
 public:
  // | |dps/du| - 1 | on the construction's check grid.
  static constexpr double kUnitSpeedTolerance = 2e-7;
  // Paths that turn tighter than a 2 cm radius anywhere are refused: no wheeled robot
  // follows them, and they come from a near-cusp of the spline through bad waypoints.
  static constexpr double kMaxCurvature = 50.0;

  SplinePath() = default;

  // waypoints: >= 2 finite points, consecutive ones distinct. closed: the path is a loop
  // and the last waypoint must equal the first (within 1e-6 m); u then wraps modulo U.
  // Throws std::invalid_argument with a message saying what is wrong.
  SplinePath(const std::vector<Eigen::Vector2d>& waypoints, bool closed);

  double length() const { return length_; }
  bool closed() const { return closed_; }
  const std::vector<Eigen::Vector2d>& waypoints() const { return waypoints_; }
  // Arc length of each waypoint along the path.
  const std::vector<double>& waypointArcLengths() const { return waypoint_u_; }

  // u outside [0, U]: wrapped on a closed path; on an open one the end is continued
  // along its tangent (zero curvature), so a small overshoot gives a sane point.
  PathSample sample(double u) const;
  Eigen::Vector2d position(double u) const { return sample(u).position; }
  Eigen::Vector2d tangent(double u) const { return sample(u).first; }
  double heading(double u) const;
  // Signed curvature (left turn positive).
  double curvature(double u) const;

  // Arc length of the point of the path nearest `point`, searched only within
  // [hint - window, hint + window] (wrapping on a closed path). The window is what
  // makes a self-crossing path project onto the right branch.
  double project(const Eigen::Vector2d& point, double hint, double window) const;
  // Nearest point over the whole path.
  double project(const Eigen::Vector2d& point) const;

  // Wraps u into [0, U) on a closed path; identity on an open one.
  double wrap(double u) const;

  // Knots of the arc-length interpolant (for inspection, tests and benchmarks).
  std::size_t knotCount() const { return x_.knots().size(); }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  std::vector<double> waypoint_u_;
  bool closed_ = false;
  double length_ = 0.0;
  CubicSpline x_, y_;  // x(u), y(u)
};

}  // namespace mvpc::path
