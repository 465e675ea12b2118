// Synthetic overhead camera: renders what a calibrated camera sees of the arena floor, the
// robots' bodies and their AprilTags (the AprilTag library's own family bitmaps), with
// optional lens distortion, blur and sensor noise, and returns the exact image position of
// every visible tag's corners as truth.
//
// Projection goes through OpenCV from the raw intrinsics and extrinsics (cv::projectPoints
// for points, cv::getPerspectiveTransform + cv::warpPerspective for the tag bitmaps,
// cv::undistortPoints for the distortion map), never through the localiser's CameraModel,
// so that a convention error on one side cannot cancel on the other. (Only the floor's
// texture, background, is looked up per pixel along its ray.) Pixel convention: OpenCV /
// ROS, pixel centres at integer coordinates.
//
// The floor and the fixed reference tags are static: rendered and formed into an image
// (distortion, blur) once at construction; a frame redraws only around the robots. The
// per-tag OpenCV calls are small: OpenCV's worker threads cost more than they save there
// when other processes share the cores (cv::setNumThreads(1) in the rendering process).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::sim {

struct RenderSettings {
  std::string family = "tag36h11";  // AprilTag family of every tag drawn
  // Floor: a grey level times an illumination factor falling off linearly with the
  // distance from the brightest point (down to 0.2), plus a fixed value-noise texture.
  double floor_level = 150.0;                 // grey level (0..255) at the brightest point
  double illumination_falloff = 0.08;         // fraction lost per metre from the brightest point
  Eigen::Vector2d brightest_point{1.5, 3.0};  // m, arena frame (off centre: a window)
  double texture_amplitude = 10.0;            // grey levels, peak of the floor texture
  double texture_cell = 0.02;                 // m, grain of the floor texture
  unsigned texture_seed = 1;                  // the texture is the same for the same seed
  double outside_level = 90.0;                // grey level of the floor outside the arena
  // Tags: printed grey levels (paper is not 255, ink not 0).
  double tag_black = 25.0;
  double tag_white = 235.0;
  // Robot bodies: a dark cylinder centred at base_link, drawn up to this height or the
  // tag's height, whichever is lower (the tag lies on top of the body: never covered).
  double body_radius = 0.08;  // m (0: no body drawn)
  double body_height = 0.12;  // m
  double body_side_level = 45.0;
  double body_top_level = 70.0;
  // Anti-aliasing: each tag is warped into a patch `supersampling` times finer than the
  // image in each direction, from its bitmap upscaled to bitmap_px_per_cell, then
  // area-averaged down to image pixels (box filter = pixel coverage). Measured on 12 cm
  // tags at 168 px/m: detected corners vs truth 0.111 px RMS at 4, 8 and 16 alike (the
  // detector's own error), 0.117 px at 2.
  int supersampling = 4;        // >= 1
  int bitmap_px_per_cell = 16;  // >= 1
  // Image formation after the geometry.
  bool distort = true;       // apply the intrinsics' plumb_bob distortion (if non-zero)
  double blur_sigma = 0.0;   // px, Gaussian optical blur (0: none)
  double noise_sigma = 0.0;  // grey levels, Gaussian sensor noise, seeded per frame (0: none)
};

// A robot as the camera sees it: its true pose and where its tag sits on it.
struct RobotView {
  int robot_id = -1;
  path::PlanarPose pose;     // base_link in the arena frame
  scenario::TagMount mount;  // tag id, size (black square edge), height, planar pose on the robot
  bool tag_visible = true;   // false: the body is drawn, the tag is not (covered; fault tests)
};

// Where a rendered tag is in the image. Corners in AprilTag's order (see TagDetection):
// the black square's corners at tag-frame (-s/2, -s/2), (s/2, -s/2), (s/2, s/2), (-s/2, s/2)
// (tag frame of floor_pose.h: x = bitmap left -> right, y = bitmap bottom -> top), projected
// through the intrinsics including distortion when it is rendered.
struct TagTruth {
  int id = -1;
  int robot_id = -1;  // -1: a reference tag
  double size = 0.0;
  Eigen::Isometry3d arena_from_tag = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector2d, 4> corners;            // px, OpenCV convention
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px, the tag centre's projection
};

class OverheadCameraRenderer {
 public:
  // Renders the static floor and the reference tags (fixed in the arena, mounted with the
  // arena frame as their parent, as in localisation::ArenaTags). Throws std::invalid_argument
  // naming the setting that is out of range (a programming error: the node validates first), an
  // unknown family, an id beyond the family, or a camera whose image size is not positive.
  OverheadCameraRenderer(const localisation::CameraIntrinsics& intrinsics,
                         const localisation::CameraExtrinsics& extrinsics,
                         const RenderSettings& settings, const scenario::Arena& arena,
                         const std::vector<scenario::TagMount>& reference_tags = {});
  ~OverheadCameraRenderer();
  OverheadCameraRenderer(const OverheadCameraRenderer&) = delete;
  OverheadCameraRenderer& operator=(const OverheadCameraRenderer&) = delete;

  // One CV_8UC1 frame of intrinsics' width x height. `seed` draws the sensor noise (same
  // seed, same frame). `truth` (optional) receives every tag, robot or reference, whose
  // four corners all lie inside the image and in front of the camera. Throws
  // std::invalid_argument for a robot with a tag id beyond the family, a tag size <= 0 or
  // a non-finite pose or mount. Safe to call from several threads at once.
  cv::Mat render(const std::vector<RobotView>& robots, unsigned seed,
                 std::vector<TagTruth>* truth = nullptr) const;

  const localisation::CameraIntrinsics& intrinsics() const;
  const localisation::CameraExtrinsics& extrinsics() const;
  const RenderSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The tag's pose in the arena: its parent's pose (a robot's base_link; the identity for a
// reference tag) composed with the tag's planar mounting pose, lifted to the tag's height,
// face up.
Eigen::Isometry3d arenaFromTag(const path::PlanarPose& parent, const scenario::TagMount& mount);

}  // namespace mvpc::sim
