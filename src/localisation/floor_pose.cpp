#include "mvpc_testbed/localisation/floor_pose.h"

#include <cmath>

namespace mvpc::localisation {
namespace {

Eigen::Matrix2d rotation(double yaw) { return Eigen::Rotation2Dd(yaw).toRotationMatrix(); }

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

std::array<Eigen::Vector2d, 4> tagCornersInTagFrame(double size) {
  const double h = 0.5 * size;
  return {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h), Eigen::Vector2d(h, h),
          Eigen::Vector2d(-h, h)};
}

std::array<Eigen::Vector3d, 4> tagCorners(const scenario::TagMount& mount,
                                          const path::PlanarPose& parent) {
  const Eigen::Vector2d tag_centre = Eigen::Vector2d(parent.x, parent.y) +
                                     rotation(parent.yaw) * Eigen::Vector2d(mount.x, mount.y);
  const Eigen::Matrix2d tag_rotation = rotation(parent.yaw + mount.yaw);
  const std::array<Eigen::Vector2d, 4> local = tagCornersInTagFrame(mount.size);
  std::array<Eigen::Vector3d, 4> corners;
  for (int i = 0; i < 4; ++i) {
    corners[i] << tag_centre + tag_rotation * local[i], mount.height;
  }
  return corners;
}

std::optional<FloorPose> robotPoseFromTag(const CameraModel& camera, const TagDetection& detection,
                                          const scenario::TagMount& mount) {
  std::array<Eigen::Vector2d, 4> floor;  // the corners' rays on the tag's plane
  for (int i = 0; i < 4; ++i) {
    const std::optional<Eigen::Vector3d> p =
        camera.intersectPlane(detection.corners[i], mount.height);
    if (!p) return std::nullopt;
    floor[i] = p->head<2>();
  }
  const std::array<Eigen::Vector2d, 4> layout = tagCornersInTagFrame(mount.size);

  // Closed-form rigid 2-D fit (Procrustes): layout[i] centred at 0, so the translation is
  // the mean of the floor points and the rotation angle is that of sum(layout x floor).
  const Eigen::Vector2d centroid = (floor[0] + floor[1] + floor[2] + floor[3]) / 4.0;
  double dot = 0.0, cross = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d p = floor[i] - centroid;
    dot += layout[i].dot(p);
    cross += layout[i].x() * p.y() - layout[i].y() * p.x();
  }
  const double tag_yaw = std::atan2(cross, dot);
  const Eigen::Matrix2d tag_rotation = rotation(tag_yaw);
  double squared = 0.0;
  for (int i = 0; i < 4; ++i) {
    squared += (centroid + tag_rotation * layout[i] - floor[i]).squaredNorm();
  }

  FloorPose pose;
  pose.tag = {centroid.x(), centroid.y(), tag_yaw};
  pose.residual_rms = std::sqrt(squared / 4.0);

  // One pixel covers distance / f across the ray and distance / (f cos(incidence)) along the
  // plane: the footprint's linear size is the square root of their product.
  const Eigen::Matrix3d& K = camera.intrinsics().camera_matrix;
  const double focal = 0.5 * (K(0, 0) + K(1, 1));
  const Eigen::Vector3d ray =
      Eigen::Vector3d(centroid.x(), centroid.y(), mount.height) - camera.centre();
  const double cos_incidence = std::abs(ray.z()) / ray.norm();
  pose.expected_sigma = ray.norm() / (focal * std::sqrt(cos_incidence));

  // base_link = tag pose composed with the inverse of the mount.
  const double base_yaw = wrapAngle(tag_yaw - mount.yaw);
  const Eigen::Vector2d base = centroid - rotation(base_yaw) * Eigen::Vector2d(mount.x, mount.y);
  pose.base_link = {base.x(), base.y(), base_yaw};
  return pose;
}

}  // namespace mvpc::localisation
