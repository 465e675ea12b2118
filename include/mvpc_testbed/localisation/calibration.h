// Camera calibration files: intrinsics in the ROS camera_calibration YAML format
// (plumb_bob distortion) and the camera's pose in the arena (written by calibrate_arena).
// Both kept in calibration/. Loading validates and throws CalibrationError naming the file
// and the field.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvpc_testbed/scenario/file_error.h"

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::localisation {

// Pixel convention: OpenCV / ROS, pixel centres at integer coordinates.
struct CameraIntrinsics {
  std::string camera_name;
  int width = 0, height = 0;                                    // px
  Eigen::Matrix3d camera_matrix = Eigen::Matrix3d::Identity();  // K
  std::vector<double> distortion;  // plumb_bob: k1 k2 p1 p2 k3 (all zero: none)
};

// calibration/<camera>_extrinsics.yaml:
//   camera_name: overhead
//   parent_frame: arena
//   child_frame: overhead_optical
//   translation: [x, y, z]            # m, optical centre in the arena frame
//   rotation: [qx, qy, qz, qw]        # unit quaternion: arena <- optical
//   reprojection_rms_px: 0.12         # from calibrate_arena
// The optical frame is REP-103's: x right, y down, z forward (out of the lens).
struct CameraExtrinsics {
  std::string camera_name;
  Eigen::Isometry3d arena_from_optical = Eigen::Isometry3d::Identity();
  double reprojection_rms_px = 0.0;
  std::string opticalFrame() const { return camera_name + "_optical"; }
};

class CalibrationError : public FileFieldError {
 public:
  using FileFieldError::FileFieldError;
};

// calibration/arena_tags.yaml (commented reference in that file): reference tags fixed in
// the arena, each placed like a robot's tag (scenario::TagMount: id, size, height, x, y,
// yaw, tag frame as in floor_pose.h) but with the arena frame as its parent.
struct ArenaTags {
  std::string family = "tag36h11";
  std::vector<scenario::TagMount> tags;  // ids unique, at least 2
  // nullptr when `id` is not a reference tag.
  const scenario::TagMount* find(int id) const;
};

// The ROS camera_calibration fields: image_width, image_height, camera_name, camera_matrix,
// distortion_model (plumb_bob only), distortion_coefficients (5), rectification_matrix and
// projection_matrix (both checked for shape only: they describe the rectified image,
// which the localiser never uses).
CameraIntrinsics loadIntrinsics(const std::string& file);
// The rotation quaternion must have unit norm within 1e-6 (then it is normalised exactly).
CameraExtrinsics loadExtrinsics(const std::string& file);
// Throws CalibrationError when the file cannot be written.
void saveExtrinsics(const std::string& file, const CameraExtrinsics& extrinsics);
ArenaTags loadArenaTags(const std::string& file);

}  // namespace mvpc::localisation
