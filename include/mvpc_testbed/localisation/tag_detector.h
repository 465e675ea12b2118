// The AprilTag 3 detector behind one class: settings applied once, the detector created
// once and reused for every frame, corners returned in the OpenCV / ROS pixel convention.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mvpc::localisation {

struct DetectorSettings {
  std::string family = "tag36h11";  // tag36h11 | tag25h9 | tag16h5 | tagStandard41h12 | ...
  double decimation = 1.0;          // quad_decimate; 1: full resolution
  double blur = 0.0;                // quad_sigma, px (negative: sharpen)
  int threads = 2;                  // nthreads
  bool refine_edges = true;         // refine_edges
  int max_hamming = 0;              // corrected bits accepted (0..2)
  // qtp.min_white_black_diff, grey levels: a 4x4 px threshold tile whose 12x12 px
  // neighbourhood spans less is not segmented. AprilTag's default; not in the settings file
  // (the localiser raises it for its scans, TrackingSettings::scan_min_contrast).
  int min_contrast = 5;
};

struct TagDetection {
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  // AprilTag's corner order (det->p[i] = H(tcx, tcy) with (tcx, tcy) = (-1, 1), (1, 1),
  // (1, -1), (-1, -1) in the library's homography frame), in OpenCV / ROS pixels: pixel
  // centres at integers, i.e. AprilTag's reported coordinates minus 0.5.
  std::array<Eigen::Vector2d, 4> corners;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
};

// AprilTag reports pixel centres at +0.5; OpenCV and ROS camera models at integers.
inline Eigen::Vector2d fromAprilTagPixel(const Eigen::Vector2d& p) {
  return p - Eigen::Vector2d(0.5, 0.5);
}
inline Eigen::Vector2d toAprilTagPixel(const Eigen::Vector2d& p) {
  return p + Eigen::Vector2d(0.5, 0.5);
}

class TagDetector {
 public:
  // Throws std::invalid_argument naming the bad setting (unknown family, ...).
  explicit TagDetector(const DetectorSettings& settings);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // 8-bit single-channel image (CV_8UC1); the whole frame.
  std::vector<TagDetection> detect(const cv::Mat& grey);
  // Only inside `window` (clipped to the image, and widened to AprilTag's 4 px threshold
  // tiles so that a tag well inside it gives the full frame's corners), at full resolution
  // whatever the decimation setting; corners in the full image's pixels.
  std::vector<TagDetection> detectInWindow(const cv::Mat& grey, const cv::Rect& window);
  // Only inside `region` (clipped and widened to the tile grid as above), at the settings'
  // decimation: a part of a full-frame scan.
  std::vector<TagDetection> detectInRegion(const cv::Mat& grey, const cv::Rect& region);
  const DetectorSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mvpc::localisation
