// A calibrated camera in the arena: pixels (OpenCV / ROS convention) <-> rays and points
// in the arena frame, with plumb_bob distortion.
#pragma once

#include <optional>

#include "mvpc_testbed/localisation/calibration.h"

namespace mvpc::localisation {

class CameraModel {
 public:
  // Throws std::invalid_argument unless fx, fy > 0, skew 0 and 0 or 5 distortion
  // coefficients.
  CameraModel(const CameraIntrinsics& intrinsics, const CameraExtrinsics& extrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraExtrinsics& extrinsics() const { return extrinsics_; }

  // Undistorted normalised image coordinates (x/z, y/z in the optical frame) of a pixel:
  // the inverse of projectOptical, by Newton's method to a residual below 1e-12 (about
  // 5e-10 px); NaN where it does not converge (far outside the calibrated image, where the
  // distortion polynomial folds over).
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;
  // Distorted pixel of a point in the optical frame (z > 0).
  Eigen::Vector2d projectOptical(const Eigen::Vector3d& point_optical) const;
  // Pixel of an arena point; nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point_arena) const;
  // Where the pixel's ray meets the plane z = height (arena frame); nullopt if it does not
  // (parallel, or behind the camera).
  std::optional<Eigen::Vector3d> intersectPlane(const Eigen::Vector2d& pixel, double height) const;
  // Optical centre in the arena frame.
  Eigen::Vector3d centre() const { return extrinsics_.arena_from_optical.translation(); }

 private:
  CameraIntrinsics intrinsics_;
  CameraExtrinsics extrinsics_;
};

}  // namespace mvpc::localisation
