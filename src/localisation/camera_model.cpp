#include "mvpc_testbed/localisation/camera_model.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mvpc::localisation {
namespace {

struct PlumbBob {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

PlumbBob coefficients(const std::vector<double>& d) {
  if (d.empty()) return PlumbBob{};
  return PlumbBob{d[0], d[1], d[2], d[3], d[4]};
}

// Distorted normalised coordinates of undistorted ones (OpenCV's plumb_bob model), and
// the Jacobian d(distorted)/d(undistorted) when asked.
Eigen::Vector2d distort(const PlumbBob& c, const Eigen::Vector2d& u,
                        Eigen::Matrix2d* jacobian = nullptr) {
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const Eigen::Vector2d d(x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x),
                          y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y);
  if (jacobian) {
    const double dradial_dr2 = c.k1 + r2 * (2.0 * c.k2 + 3.0 * c.k3 * r2);
    const double cross = 2.0 * x * y * dradial_dr2 + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
    (*jacobian) << radial + 2.0 * x * x * dradial_dr2 + 2.0 * c.p1 * y + 6.0 * c.p2 * x, cross,
        cross, radial + 2.0 * y * y * dradial_dr2 + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
  }
  return d;
}

}  // namespace

CameraModel::CameraModel(const CameraIntrinsics& intrinsics, const CameraExtrinsics& extrinsics)
    : intrinsics_(intrinsics), extrinsics_(extrinsics) {
  const Eigen::Matrix3d& K = intrinsics_.camera_matrix;
  if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) {
    throw std::invalid_argument("CameraModel: fx and fy must be > 0");
  }
  if (K(0, 1) != 0.0) throw std::invalid_argument("CameraModel: skew must be 0");
  if (!intrinsics_.distortion.empty() && intrinsics_.distortion.size() != 5) {
    throw std::invalid_argument("CameraModel: plumb_bob needs 5 distortion coefficients, got " +
                                std::to_string(intrinsics_.distortion.size()));
  }
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& pixel) const {
  const Eigen::Matrix3d& K = intrinsics_.camera_matrix;
  const Eigen::Vector2d distorted((pixel.x() - K(0, 2)) / K(0, 0), (pixel.y() - K(1, 2)) / K(1, 1));
  const PlumbBob c = coefficients(intrinsics_.distortion);
  Eigen::Vector2d u = distorted;
  constexpr double kTolerance = 1e-12;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Matrix2d jacobian;
    const Eigen::Vector2d residual = distort(c, u, &jacobian) - distorted;
    if (residual.norm() < kTolerance) return u;
    if (!(std::abs(jacobian.determinant()) > 1e-9)) break;  // at a fold: no unique inverse
    u -= jacobian.inverse() * residual;
  }
  if ((distort(c, u) - distorted).norm() < kTolerance) return u;
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

Eigen::Vector2d CameraModel::projectOptical(const Eigen::Vector3d& point_optical) const {
  const Eigen::Matrix3d& K = intrinsics_.camera_matrix;
  const Eigen::Vector2d d =
      distort(coefficients(intrinsics_.distortion), point_optical.head<2>() / point_optical.z());
  return Eigen::Vector2d(K(0, 0) * d.x() + K(0, 2), K(1, 1) * d.y() + K(1, 2));
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& point_arena) const {
  const Eigen::Vector3d p = extrinsics_.arena_from_optical.inverse() * point_arena;
  if (!(p.z() > 0.0)) return std::nullopt;
  return projectOptical(p);
}

std::optional<Eigen::Vector3d> CameraModel::intersectPlane(const Eigen::Vector2d& pixel,
                                                           double height) const {
  const Eigen::Vector2d n = undistort(pixel);
  if (!n.allFinite()) return std::nullopt;
  const Eigen::Vector3d direction = extrinsics_.arena_from_optical.linear() * n.homogeneous();
  const Eigen::Vector3d c = centre();
  if (std::abs(direction.z()) < 1e-12) return std::nullopt;  // parallel to the plane
  const double t = (height - c.z()) / direction.z();
  if (!(t > 0.0)) return std::nullopt;  // the plane is behind the camera
  return Eigen::Vector3d(c + t * direction);
}

}  // namespace mvpc::localisation
