// A robot's pose on the floor from one tag detection: the undistorted rays of the tag's
// four corners meet the floor-parallel plane at the tag's height; the tag's centre and
// heading are fitted to those four points (least squares, a rigid 2-D fit to the tag's
// known corner layout), then the tag's mounting pose on the robot is undone. No
// monocular 3-D tag pose, so no pose-flip ambiguity when the tag faces the camera.
#pragma once

#include <array>
#include <optional>

#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/localisation/tag_detector.h"
#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::localisation {

// The tag's own frame (shared by this fit and the simulator's renderer): seen from above,
// printed face up, the tag's x axis points from the left to the right column of its
// bitmap (AprilTag's family image, row 0 at the top) and its y axis from the bottom row
// to the top row; z up. TagMount::yaw is the angle of this x axis from base_link's x.
struct FloorPose {
  path::PlanarPose base_link;  // arena frame
  path::PlanarPose tag;        // the tag's centre and x axis on its plane
  double residual_rms = 0.0;   // m, fitted vs intersected corners
  // Expected position standard deviation (m) of this view, from the floor footprint of
  // one pixel at the tag: distance / (f sqrt(cos(incidence))), f the mean focal length
  // (the square root of the footprint's area). The weight for fusing several cameras.
  double expected_sigma = 0.0;
};

// The tag's corners in its own frame (m, z = 0), in TagDetection's corner order.
// AprilTag's det->p[i] = H(tcx, tcy) with (tcx, tcy) = (-1, 1), (1, 1), (1, -1), (-1, -1);
// its homography frame has x along the bitmap's columns (left -> right) and y along its
// rows (top -> bottom: quad_decode samples bit (bit_x, bit_y) at tag (x, y) increasing
// with both), so tcy = +1 is the bitmap's bottom row. In the tag frame above (y from the
// bottom row to the top) that makes, with h = size / 2:
//   corners[0] = (-h, -h) bottom left     corners[1] = ( h, -h) bottom right
//   corners[2] = ( h,  h) top right       corners[3] = (-h,  h) top left
// (counter-clockwise seen from above; test_floor_pose checks it with the real detector on
// the library's bitmap).
std::array<Eigen::Vector2d, 4> tagCornersInTagFrame(double size);

// The corners of a tag mounted at `mount` on a parent (a robot's base_link, or the arena
// itself for a reference tag) whose pose in the arena is `parent`: arena points at
// z = mount.height, in TagDetection's corner order.
std::array<Eigen::Vector3d, 4> tagCorners(const scenario::TagMount& mount,
                                          const path::PlanarPose& parent = path::PlanarPose());

// The four corners' rays meet the plane z = mount.height; a closed-form rigid 2-D fit
// (Procrustes) of tagCornersInTagFrame(mount.size) to those points gives the tag's pose;
// base_link is that pose composed with the inverse of the mount (x, y, yaw). Headings in
// [-pi, pi]. nullopt when a corner's ray misses the plane.
std::optional<FloorPose> robotPoseFromTag(const CameraModel& camera, const TagDetection& detection,
                                          const scenario::TagMount& mount);

}  // namespace mvpc::localisation
