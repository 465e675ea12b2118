#include "mvpc_testbed/localisation/tag_detector.h"

#include "mvpc_testbed/localisation/tag_family.h"

#include <apriltag/apriltag.h>

#include <stdexcept>

namespace mvpc::localisation {
namespace {

void validate(const DetectorSettings& s) {
  if (!(s.decimation >= 1.0))
    throw std::invalid_argument("decimation: must be >= 1, got " + std::to_string(s.decimation));
  if (s.threads < 1)
    throw std::invalid_argument("threads: must be >= 1, got " + std::to_string(s.threads));
  if (s.max_hamming < 0 || s.max_hamming > 2)
    throw std::invalid_argument("max_hamming: must be 0, 1 or 2, got " +
                                std::to_string(s.max_hamming));
  if (s.min_contrast < 0 || s.min_contrast > 255)
    throw std::invalid_argument("min_contrast: must be 0..255 grey levels, got " +
                                std::to_string(s.min_contrast));
}

// AprilTag's threshold works on 4x4 px tiles counted from the image origin (and takes the
// extremes over each tile's 3x3 neighbourhood); a window on the same tile grid thresholds
// the tag's pixels exactly as the full frame does, so its corners match full-frame ones.
constexpr int kThresholdTile = 4;

cv::Rect alignToTileGrid(const cv::Rect& window, const cv::Size& image) {
  const int x0 = std::max(0, window.x - window.x % kThresholdTile);
  const int y0 = std::max(0, window.y - window.y % kThresholdTile);
  const auto roundUp = [](int v) {
    return (v + kThresholdTile - 1) / kThresholdTile * kThresholdTile;
  };
  const int x1 = std::min(image.width, roundUp(window.x + window.width));
  const int y1 = std::min(image.height, roundUp(window.y + window.height));
  if (x1 <= x0 || y1 <= y0) return cv::Rect();
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

void requireGrey(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1)
    throw std::invalid_argument("TagDetector: image must be CV_8UC1 (8-bit grey)");
}

}  // namespace

struct TagDetector::Impl {
  DetectorSettings settings;
  std::unique_ptr<TagFamily> family;
  apriltag_detector_t* detector = nullptr;

  // Detections in `grey`'s own pixels (OpenCV convention) shifted by `offset`.
  std::vector<TagDetection> run(const cv::Mat& grey, const Eigen::Vector2d& offset) {
    requireGrey(grey);
    if (grey.empty()) return {};
    // A view of the caller's pixels, no copy: AprilTag reads the input image and writes
    // only its own decimated / blurred copies.
    image_u8_t image{grey.cols, grey.rows, static_cast<int32_t>(grey.step[0]),
                     const_cast<uint8_t*>(grey.ptr<uint8_t>(0))};
    zarray_t* found = apriltag_detector_detect(detector, &image);
    std::vector<TagDetection> detections;
    detections.reserve(zarray_size(found));
    for (int i = 0; i < zarray_size(found); ++i) {
      apriltag_detection_t* det = nullptr;
      zarray_get(found, i, &det);
      TagDetection d;
      d.id = det->id;
      d.hamming = det->hamming;
      d.decision_margin = det->decision_margin;
      for (int k = 0; k < 4; ++k)
        d.corners[k] = fromAprilTagPixel(Eigen::Vector2d(det->p[k][0], det->p[k][1])) + offset;
      d.centre = fromAprilTagPixel(Eigen::Vector2d(det->c[0], det->c[1])) + offset;
      detections.push_back(d);
    }
    apriltag_detections_destroy(found);
    return detections;
  }
};

TagDetector::TagDetector(const DetectorSettings& settings) : impl_(std::make_unique<Impl>()) {
  validate(settings);
  impl_->settings = settings;
  impl_->family = std::make_unique<TagFamily>(settings.family);
  impl_->detector = apriltag_detector_create();
  impl_->detector->quad_decimate = static_cast<float>(settings.decimation);
  impl_->detector->quad_sigma = static_cast<float>(settings.blur);
  impl_->detector->nthreads = settings.threads;
  impl_->detector->refine_edges = settings.refine_edges;
  impl_->detector->qtp.min_white_black_diff = settings.min_contrast;
  apriltag_detector_add_family_bits(impl_->detector, impl_->family->get(), settings.max_hamming);
}

TagDetector::~TagDetector() { apriltag_detector_destroy(impl_->detector); }

std::vector<TagDetection> TagDetector::detect(const cv::Mat& grey) {
  return impl_->run(grey, Eigen::Vector2d::Zero());
}

std::vector<TagDetection> TagDetector::detectInWindow(const cv::Mat& grey, const cv::Rect& window) {
  const cv::Rect roi = alignToTileGrid(window, grey.size());
  if (roi.empty()) return {};
  // A ROI header on the same pixels; its step is the full image's, which AprilTag's stride takes.
  requireGrey(grey);  // before touching the detector: run() cannot throw after this
  impl_->detector->quad_decimate = 1.0f;
  std::vector<TagDetection> detections = impl_->run(grey(roi), Eigen::Vector2d(roi.x, roi.y));
  impl_->detector->quad_decimate = static_cast<float>(impl_->settings.decimation);
  return detections;
}

std::vector<TagDetection> TagDetector::detectInRegion(const cv::Mat& grey, const cv::Rect& region) {
  requireGrey(grey);
  const cv::Rect roi = alignToTileGrid(region, grey.size());
  if (roi.empty()) return {};
  return impl_->run(grey(roi), Eigen::Vector2d(roi.x, roi.y));
}

const DetectorSettings& TagDetector::settings() const { return impl_->settings; }

}  // namespace mvpc::localisation
