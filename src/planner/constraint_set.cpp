#include "mvpc_testbed/planner/constraint_set.h"

namespace mvpc::planner {

SpeedProfile::SpeedProfile(const path::SplinePath& path, int horizon, double dt, double start_u,
                           double start_s, int samples_per_step)
    : path_(&path),
      horizon_(horizon),
      samples_per_step_(samples_per_step),
      dt_(dt),
      start_u_(start_u),
      start_s_(start_s) {
  MVPC_CHECK(horizon >= 1 && samples_per_step >= 1);
  // u(k) = u(k-1) + dt (s(k-1) + s(k)) / 2; at the fraction f of step k:
  // u = u(k-1) + dt (s(k-1) (f - f^2 / 2) + s(k) f^2 / 2).
  const int m = samples_per_step;
  AffineArc previous{start_u, {}};
  for (int k = 1; k <= horizon; ++k) {
    for (int j = 1; j <= m; ++j) {
      const double f = static_cast<double>(j) / m;
      AffineArc a = previous;
      a.w.resize(k, 0.0);
      const double w_prev = dt * (f - 0.5 * f * f), w_here = dt * 0.5 * f * f;
      if (k == 1) {
        a.c0 += w_prev * start_s;
      } else {
        a.w[k - 2] += w_prev;
      }
      a.w[k - 1] += w_here;
      samples_.push_back(a);
      if (j == m) previous = a;
    }
  }
}

ProfilePoint::ProfilePoint(const SpeedProfile& profile)
    : profile_(&profile), sample_u_(profile.sampleCount()), sample_path_(profile.sampleCount()) {}

void ProfilePoint::set(const double* x, const double* binaries) {
  rebind(x, binaries);
  for (int i = 0; i < profile_->sampleCount(); ++i) {
    sample_u_[i] = profile_->sampleArc(i).at(x);
    sample_path_[i] = profile_->path().sample(sample_u_[i]);
  }
}

double squaredDistance(const path::PathSample& p, const Eigen::Vector2d& q) {
  return (p.position - q).squaredNorm();
}

double squaredDistanceSlope(const path::PathSample& p, const Eigen::Vector2d& q) {
  return 2.0 * (p.position - q).dot(p.first);
}

double squaredDistanceCurvature(const path::PathSample& p, const Eigen::Vector2d& q) {
  return 2.0 * (p.first.squaredNorm() + (p.position - q).dot(p.second));
}

void addSquaredDistancePattern(const SpeedProfile& profile, int row, int sample,
                               JacobianPattern& out, int first_column) {
  for (std::size_t m = 0; m < profile.sampleArc(sample).w.size(); ++m)
    out.add(row, first_column + static_cast<int>(m));
}

void addSquaredDistanceJacobian(const ProfilePoint& at, int sample, const Eigen::Vector2d& q,
                                JacobianValues& out) {
  const double slope = squaredDistanceSlope(at.sample(sample), q);
  for (double w : at.profile().sampleArc(sample).w) out.add(slope * w);
}

void addSquaredDistanceHessian(const ProfilePoint& at, int sample, const Eigen::Vector2d& q,
                               double weight, HessianAccumulator& out) {
  out.addOuter(at.profile().sampleArc(sample).w,
               weight * squaredDistanceCurvature(at.sample(sample), q));
}

}  // namespace mvpc::planner
