#include "mvpc_testbed/path/spline_path.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvpc::path {
namespace {

// Five-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 5> kGaussNodes = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                               0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kGaussWeights = {0.2369268850561891, 0.4786286704993665,
                                                 0.5688888888888889, 0.4786286704993665,
                                                 0.2369268850561891};

// The chordal curve c(t) = (x(t), y(t)) with its arc-length function, tabulated per
// segment so that t(u) inverts to machine precision.
class ChordalCurve {
 public:
  ChordalCurve(const std::vector<Eigen::Vector2d>& points, bool closed) {
    std::vector<double> t(points.size()), xs(points.size()), ys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      t[i] = i == 0 ? 0.0 : t[i - 1] + (points[i] - points[i - 1]).norm();
      xs[i] = points[i].x();
      ys[i] = points[i].y();
    }
    const SplineEnd end = closed ? SplineEnd::kPeriodic : SplineEnd::kNotAKnot;
    x_ = CubicSpline(t, xs, end);
    y_ = CubicSpline(t, ys, end);
    // Cumulative arc length on a fine grid in t: kPanels panels per segment.
    grid_t_.push_back(0.0);
    grid_u_.push_back(0.0);
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      for (int p = 1; p <= kPanels; ++p) {
        const double t1 = t[i] + (t[i + 1] - t[i]) * p / kPanels;
        grid_u_.push_back(grid_u_.back() + arcLength(grid_t_.back(), t1));
        grid_t_.push_back(t1);
      }
    }
    knot_t_ = std::move(t);
  }

  double length() const { return grid_u_.back(); }
  Eigen::Vector2d point(double t) const { return {x_.value(t), y_.value(t)}; }
  Eigen::Vector2d velocity(double t) const { return {x_.derivative(t), y_.derivative(t)}; }
  double knotArcLength(std::size_t i) const { return grid_u_[i * kPanels]; }

  // Largest |curvature| on segment i (sampled; for choosing the sample spacing).
  double maxCurvature(std::size_t i) const {
    double worst = 0.0;
    for (int k = 0; k <= 64; ++k) {
      const double t = knot_t_[i] + (knot_t_[i + 1] - knot_t_[i]) * k / 64.0;
      const Eigen::Vector2d d1(x_.derivative(t), y_.derivative(t));
      const Eigen::Vector2d d2(x_.secondDerivative(t), y_.secondDerivative(t));
      const double speed = d1.norm();
      worst =
          std::max(worst, std::abs(d1.x() * d2.y() - d1.y() * d2.x()) / (speed * speed * speed));
    }
    return worst;
  }
  std::size_t knotCount() const { return knot_t_.size(); }

  // Parameter t at arc length u (Newton inside the bracketing grid panel).
  double parameterAt(double u) const {
    if (u <= 0.0) return 0.0;
    if (u >= length()) return grid_t_.back();
    const auto it = std::upper_bound(grid_u_.begin(), grid_u_.end(), u);
    const std::size_t k = static_cast<std::size_t>(it - grid_u_.begin()) - 1;
    const double t_lo = grid_t_[k], t_hi = grid_t_[k + 1];
    const double u_lo = grid_u_[k], u_hi = grid_u_[k + 1];
    double t = t_lo + (t_hi - t_lo) * (u - u_lo) / (u_hi - u_lo);
    for (int iter = 0; iter < 20; ++iter) {
      const double residual = u_lo + arcLength(t_lo, t) - u;
      const double speed = velocity(t).norm();
      if (speed <= 0.0) break;
      const double step = residual / speed;
      t = std::clamp(t - step, t_lo, t_hi);
      if (std::abs(residual) < 1e-13) break;
    }
    return t;
  }

 private:
  static constexpr int kPanels = 32;

  double arcLength(double a, double b) const {
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    double sum = 0.0;
    for (std::size_t q = 0; q < kGaussNodes.size(); ++q) {
      sum += kGaussWeights[q] * velocity(mid + half * kGaussNodes[q]).norm();
    }
    return sum * half;
  }

  CubicSpline x_, y_;
  std::vector<double> knot_t_;
  std::vector<double> grid_t_, grid_u_;
};

// Worst | |dps/du| - 1 | at interior check points of every piece between samples,
// reported per chordal segment so that refinement is local.
std::vector<double> unitSpeedError(const CubicSpline& x, const CubicSpline& y,
                                   const std::vector<std::size_t>& pieces) {
  std::vector<double> worst(pieces.size(), 0.0);
  const std::vector<double>& knots = x.knots();
  std::size_t knot = 0;
  for (std::size_t seg = 0; seg < pieces.size(); ++seg) {
    for (std::size_t j = 0; j < pieces[seg]; ++j, ++knot) {
      for (double f : {0.0, 0.25, 0.5, 0.75}) {
        const double u = knots[knot] + f * (knots[knot + 1] - knots[knot]);
        const double speed = std::hypot(x.derivative(u), y.derivative(u));
        worst[seg] = std::max(worst[seg], std::abs(speed - 1.0));
      }
    }
  }
  return worst;
}

}  // namespace

SplinePath::SplinePath(const std::vector<Eigen::Vector2d>& waypoints, bool closed)
    : waypoints_(waypoints), closed_(closed) {
  if (waypoints_.size() < 2) {
    throw std::invalid_argument("path needs at least 2 waypoints, got " +
                                std::to_string(waypoints_.size()));
  }
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (!waypoints_[i].allFinite()) {
      throw std::invalid_argument("waypoint " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && (waypoints_[i] - waypoints_[i - 1]).norm() < 1e-6) {
      throw std::invalid_argument("waypoints " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " coincide");
    }
  }
  if (closed_) {
    if (waypoints_.size() < 4) {
      throw std::invalid_argument(
          "closed path needs at least 3 distinct waypoints plus the "
          "closing one");
    }
    if ((waypoints_.front() - waypoints_.back()).norm() > 1e-6) {
      throw std::invalid_argument("closed path: last waypoint must equal the first");
    }
    waypoints_.back() = waypoints_.front();
  }

  const ChordalCurve curve(waypoints_, closed_);
  length_ = curve.length();
  const std::size_t segments = curve.knotCount() - 1;
  waypoint_u_.resize(curve.knotCount());
  for (std::size_t i = 0; i < curve.knotCount(); ++i) waypoint_u_[i] = curve.knotArcLength(i);

  // Initial spacing 2 cm, finer where the curve turns tightly (a tenth of the turn
  // radius); each chordal segment that fails the unit-speed check has it halved.
  std::vector<std::size_t> pieces(segments);
  for (std::size_t s = 0; s < segments; ++s) {
    const double kappa = curve.maxCurvature(s);
    if (kappa > kMaxCurvature) {
      throw std::invalid_argument("path turns with radius " + std::to_string(1.0 / kappa) +
                                  " m between waypoints " + std::to_string(s) + " and " +
                                  std::to_string(s + 1) + " (tighter than " +
                                  std::to_string(1.0 / kMaxCurvature) +
                                  " m: the spline nearly cusps; space the waypoints more evenly)");
    }
    const double spacing = std::min(0.02, 0.1 / std::max(kappa, 1e-9));
    const double seg_len = waypoint_u_[s + 1] - waypoint_u_[s];
    pieces[s] = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(seg_len / spacing)));
  }
  const Eigen::Vector2d start_tangent = curve.velocity(0.0).normalized();
  const Eigen::Vector2d end_tangent = curve.velocity(curve.parameterAt(length_)).normalized();
  for (int round = 0;; ++round) {
    std::vector<double> us, xs, ys;
    for (std::size_t s = 0; s < segments; ++s) {
      const double u0 = waypoint_u_[s], u1 = waypoint_u_[s + 1];
      for (std::size_t j = 0; j < pieces[s]; ++j) {
        const double u = u0 + (u1 - u0) * static_cast<double>(j) / pieces[s];
        const Eigen::Vector2d p = j == 0 ? waypoints_[s] : curve.point(curve.parameterAt(u));
        us.push_back(u);
        xs.push_back(p.x());
        ys.push_back(p.y());
      }
    }
    us.push_back(length_);
    xs.push_back(waypoints_.back().x());
    ys.push_back(waypoints_.back().y());
    if (closed_) {
      x_ = CubicSpline(us, xs, SplineEnd::kPeriodic);
      y_ = CubicSpline(us, ys, SplineEnd::kPeriodic);
    } else {
      x_ = CubicSpline(us, xs, SplineEnd::kClamped, start_tangent.x(), end_tangent.x());
      y_ = CubicSpline(us, ys, SplineEnd::kClamped, start_tangent.y(), end_tangent.y());
    }
    const std::vector<double> error = unitSpeedError(x_, y_, pieces);
    bool refined = false;
    for (std::size_t s = 0; s < segments; ++s) {
      if (error[s] > kUnitSpeedTolerance) {
        pieces[s] *= 2;
        refined = true;
      }
    }
    if (!refined) break;
    if (round == 6) {
      throw std::invalid_argument(
          "path cannot be re-parameterised by arc length (a waypoint spacing or turn too "
          "sharp for a cubic spline)");
    }
  }
}

double SplinePath::wrap(double u) const {
  if (!closed_) return u;
  double w = std::fmod(u, length_);
  if (w < 0.0) w += length_;
  return w;
}

PathSample SplinePath::sample(double u) const {
  const double w = wrap(u);
  PathSample s;
  x_.evaluate(w, &s.position.x(), &s.first.x(), &s.second.x());
  y_.evaluate(w, &s.position.y(), &s.first.y(), &s.second.y());
  return s;
}

double SplinePath::heading(double u) const {
  const Eigen::Vector2d t = tangent(u);
  return std::atan2(t.y(), t.x());
}

double SplinePath::curvature(double u) const {
  const PathSample s = sample(u);
  const double speed = s.first.norm();
  return (s.first.x() * s.second.y() - s.first.y() * s.second.x()) / (speed * speed * speed);
}

double SplinePath::project(const Eigen::Vector2d& point, double hint, double window) const {
  double lo = hint - window, hi = hint + window;
  if (!closed_ || hi - lo >= length_) {
    if (closed_) {
      lo = hint - 0.5 * length_;
      hi = hint + 0.5 * length_;
    } else {
      lo = std::max(lo, 0.0);
      hi = std::min(hi, length_);
      if (lo > hi) lo = hi = std::clamp(hint, 0.0, length_);
    }
  }
  // Coarse scan (1 cm or finer), then Newton on g(u) = (ps(u) - q) . ps'(u) = 0 inside
  // the bracket around the best sample.
  const double span = hi - lo;
  const int steps = std::max(2, static_cast<int>(std::ceil(span / 0.01)));
  double best_u = lo, best_d2 = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double u = lo + span * k / steps;
    const double d2 = (position(u) - point).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_u = u;
    }
  }
  const double cell = span / steps;
  const double b_lo = std::max(lo, best_u - cell), b_hi = std::min(hi, best_u + cell);
  double u = best_u;
  for (int iter = 0; iter < 30; ++iter) {
    const PathSample s = sample(u);
    const Eigen::Vector2d r = s.position - point;
    const double g = r.dot(s.first);
    const double dg = s.first.squaredNorm() + r.dot(s.second);
    if (dg <= 1e-12) break;  // not locally convex here; keep the scan's answer
    const double next = std::clamp(u - g / dg, b_lo, b_hi);
    if (std::abs(next - u) < 1e-12) {
      u = next;
      break;
    }
    u = next;
  }
  if ((position(u) - point).squaredNorm() > best_d2) u = best_u;
  return wrap(u);
}

double SplinePath::project(const Eigen::Vector2d& point) const {
  return project(point, 0.5 * length_, length_);
}

}  // namespace mvpc::path
