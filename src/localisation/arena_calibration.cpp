#include "mvpc_testbed/localisation/arena_calibration.h"

#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "mvpc_testbed/localisation/floor_pose.h"

namespace mvpc::localisation {
namespace {

std::string idList(const std::vector<int>& ids) {
  std::string s = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + "]";
}

// Mean corner pixels of one reference tag over the images it was seen in.
struct SeenTag {
  std::array<Eigen::Vector2d, 4> sum{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                     Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  int images = 0;
  Eigen::Vector2d mean(int i) const { return sum[i] / images; }
};

}  // namespace

ArenaCalibration calibrateArena(const std::vector<std::vector<TagDetection>>& images,
                                const ArenaTags& reference, const CameraIntrinsics& intrinsics,
                                const ArenaCalibrationSettings& settings) {
  if (settings.min_tags < 2) {
    throw std::invalid_argument("calibrateArena: min_tags must be >= 2, got " +
                                std::to_string(settings.min_tags));
  }
  if (!(settings.max_rms_px > 0.0)) {
    throw std::invalid_argument("calibrateArena: max_rms_px must be > 0");
  }
  ArenaCalibration result;
  result.extrinsics.camera_name = intrinsics.camera_name;

  std::map<int, SeenTag> seen;  // by id, so the result lists tags in id order
  std::set<int> unknown;
  for (std::size_t k = 0; k < images.size(); ++k) {
    std::set<int> in_image;
    for (const TagDetection& d : images[k]) {
      if (!reference.find(d.id)) {
        unknown.insert(d.id);
        continue;
      }
      if (!in_image.insert(d.id).second) {
        result.reason = "reference tag " + std::to_string(d.id) + " detected twice in image " +
                        std::to_string(k);
        return result;
      }
      SeenTag& tag = seen[d.id];
      for (int i = 0; i < 4; ++i) tag.sum[i] += d.corners[i];
      ++tag.images;
    }
  }
  result.unknown_ids.assign(unknown.begin(), unknown.end());
  if (static_cast<int>(seen.size()) < settings.min_tags) {
    std::vector<int> ids;
    for (const auto& [id, tag] : seen) ids.push_back(id);
    result.reason = "needs at least " + std::to_string(settings.min_tags) +
                    " reference tags, saw " + std::to_string(seen.size()) + ": ids " + idList(ids);
    return result;
  }

  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (const auto& [id, tag] : seen) {
    const std::array<Eigen::Vector3d, 4> corners = tagCorners(*reference.find(id));
    for (int i = 0; i < 4; ++i) {
      object.emplace_back(corners[i].x(), corners[i].y(), corners[i].z());
      pixels.emplace_back(tag.mean(i).x(), tag.mean(i).y());
    }
  }
  cv::Mat K;
  cv::eigen2cv(intrinsics.camera_matrix, K);
  const cv::Mat distortion(intrinsics.distortion, true);
  // SQPnP is globally optimal for any point layout (no planar pose-flip); LM then
  // minimises the reprojection error itself.
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(object, pixels, K, distortion, rvec, tvec, false, cv::SOLVEPNP_SQPNP)) {
    result.reason = "cv::solvePnP found no camera pose";
    return result;
  }
  cv::solvePnPRefineLM(
      object, pixels, K, distortion, rvec, tvec,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-14));

  std::vector<cv::Point2d> reprojected;
  cv::projectPoints(object, rvec, tvec, K, distortion, reprojected);
  double all_squared = 0.0;
  std::size_t corner = 0;
  const TagReprojection* worst = nullptr;
  for (const auto& [id, tag] : seen) {
    double squared = 0.0;
    for (int i = 0; i < 4; ++i, ++corner) {
      const cv::Point2d e = reprojected[corner] - pixels[corner];
      squared += e.dot(e);
    }
    all_squared += squared;
    result.tags.push_back({id, tag.images, std::sqrt(squared / 4.0)});
  }
  for (const TagReprojection& t : result.tags) {
    if (!worst || t.rms_px > worst->rms_px) worst = &t;
  }

  cv::Mat rotation;
  cv::Rodrigues(rvec, rotation);
  Eigen::Matrix3d optical_from_arena_rotation;
  Eigen::Vector3d optical_from_arena_translation;
  cv::cv2eigen(rotation, optical_from_arena_rotation);
  cv::cv2eigen(tvec, optical_from_arena_translation);
  Eigen::Isometry3d optical_from_arena = Eigen::Isometry3d::Identity();
  optical_from_arena.linear() = optical_from_arena_rotation;
  optical_from_arena.translation() = optical_from_arena_translation;
  result.extrinsics.arena_from_optical = optical_from_arena.inverse();
  result.extrinsics.reprojection_rms_px = std::sqrt(all_squared / static_cast<double>(corner));

  if (worst->rms_px > settings.max_rms_px) {
    std::ostringstream s;
    s << "reference tag " << worst->id << " reprojects with RMS " << worst->rms_px
      << " px, more than max_rms_px = " << settings.max_rms_px
      << " (moved tag, wrong arena_tags entry or wrong intrinsics?)";
    result.reason = s.str();
    return result;
  }
  result.accepted = true;
  return result;
}

}  // namespace mvpc::localisation
