// calibrate_arena --intrinsics FILE --tags FILE --out FILE [--max-rms PX] [--min-tags N]
//                 IMAGE [IMAGE...]
// Solves a camera's pose in the arena from the fixed reference tags seen in its images
// (corners averaged per tag over the images), prints the reprojection error per tag and
// writes the extrinsics; refuses (exit 1, with the reason) when too few reference tags
// are seen or a tag reprojects badly. Bad arguments: usage and exit 2.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cli.h"
#include "mvpc_testbed/localisation/arena_calibration.h"

using namespace mvpc::localisation;

namespace {

void usage(std::ostream& out) {
  out << "usage: calibrate_arena --intrinsics FILE --tags FILE --out FILE [--max-rms PX]\n"
         "                       [--min-tags N] IMAGE [IMAGE...]\n"
         "Solves the camera's pose in the arena from the reference tags (--tags, e.g.\n"
         "calibration/arena_tags.yaml) seen in the images (all from the same, unmoved\n"
         "camera; their corners are averaged), prints the reprojection error per tag and\n"
         "writes the extrinsics to --out (e.g. calibration/<camera>_extrinsics.yaml).\n"
         "  --max-rms PX   largest accepted reprojection RMS of any tag (default 1.0)\n"
         "  --min-tags N   reference tags that must be seen, >= 2 (default 2)\n";
}

std::string joinIds(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : " ") + std::to_string(id);
  return s;
}

std::string joinIds(const std::vector<TagDetection>& detections) {
  std::vector<int> ids;
  for (const TagDetection& d : detections) ids.push_back(d.id);
  return joinIds(ids);
}

}  // namespace

int main(int argc, char** argv) {
  std::string intrinsics_path, tags_path, out_path;
  std::vector<std::string> images;
  ArenaCalibrationSettings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    }
    if (arg.rfind("--", 0) == 0) {
      if (i + 1 >= argc) {
        std::cerr << "error: " << arg << " needs a value\n";
        usage(std::cerr);
        return 2;
      }
      const std::string value = argv[++i];
      if (arg == "--intrinsics") {
        intrinsics_path = value;
      } else if (arg == "--tags") {
        tags_path = value;
      } else if (arg == "--out") {
        out_path = value;
      } else if (arg == "--max-rms") {
        if (!mvpc::tools::parseDouble(value, &settings.max_rms_px) ||
            !(settings.max_rms_px > 0.0)) {
          std::cerr << "error: --max-rms expects a number > 0, got '" << value << "'\n";
          return 2;
        }
      } else if (arg == "--min-tags") {
        long n = 0;
        if (!mvpc::tools::parseLong(value, &n) || n < 2 || n > 1000) {
          std::cerr << "error: --min-tags expects an integer >= 2, got '" << value << "'\n";
          return 2;
        }
        settings.min_tags = static_cast<int>(n);
      } else {
        std::cerr << "error: unknown option " << arg << "\n";
        usage(std::cerr);
        return 2;
      }
      continue;
    }
    images.push_back(arg);
  }
  if (intrinsics_path.empty() || tags_path.empty() || out_path.empty() || images.empty()) {
    std::cerr << "error: --intrinsics, --tags, --out and at least one IMAGE are required\n";
    usage(std::cerr);
    return 2;
  }

  CameraIntrinsics intrinsics;
  ArenaTags reference;
  try {
    intrinsics = loadIntrinsics(intrinsics_path);
    reference = loadArenaTags(tags_path);
  } catch (const CalibrationError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }

  std::vector<std::vector<TagDetection>> detections;
  try {
    DetectorSettings detector_settings;  // full resolution: calibration wants every 0.1 px
    detector_settings.family = reference.family;
    TagDetector detector(detector_settings);
    for (const std::string& path : images) {
      const cv::Mat grey = cv::imread(path, cv::IMREAD_GRAYSCALE);
      if (grey.empty()) {
        std::cerr << "error: " << path << ": cannot be read as an image\n";
        return 1;
      }
      if (grey.cols != intrinsics.width || grey.rows != intrinsics.height) {
        std::cerr << "error: " << path << ": " << grey.cols << "x" << grey.rows
                  << " px, but the intrinsics are for " << intrinsics.width << "x"
                  << intrinsics.height << "\n";
        return 1;
      }
      detections.push_back(detector.detect(grey));
      std::printf("%s: %zu tags [%s]\n", path.c_str(), detections.back().size(),
                  joinIds(detections.back()).c_str());
    }
  } catch (const std::invalid_argument& e) {  // e.g. an unknown family in the tags file
    std::cerr << "error: " << tags_path << ": " << e.what() << "\n";
    return 1;
  }

  const ArenaCalibration result = calibrateArena(detections, reference, intrinsics, settings);
  if (!result.unknown_ids.empty()) {
    std::printf("ignored tags [%s]: not reference tags in %s\n",
                joinIds(result.unknown_ids).c_str(), tags_path.c_str());
  }
  if (!result.tags.empty()) {
    std::printf("\n%5s %7s %10s\n", "tag", "images", "rms_px");
    for (const TagReprojection& t : result.tags) {
      std::printf("%5d %7d %10.4f\n", t.id, t.images, t.rms_px);
    }
    std::printf("all corners: reprojection RMS %.4f px over %zu tags\n",
                result.extrinsics.reprojection_rms_px, result.tags.size());
  }
  if (!result.accepted) {
    std::cerr << "error: refused: " << result.reason << "\n";
    return 1;
  }
  const Eigen::Isometry3d& pose = result.extrinsics.arena_from_optical;
  const Eigen::Vector3d centre = pose.translation();
  const Eigen::Vector3d view = pose.linear().col(2);  // optical z: out of the lens
  std::printf("camera %s: centre (%.4f, %.4f, %.4f) m, looking along (%.4f, %.4f, %.4f)\n",
              result.extrinsics.camera_name.c_str(), centre.x(), centre.y(), centre.z(), view.x(),
              view.y(), view.z());
  try {
    saveExtrinsics(out_path, result.extrinsics);
  } catch (const CalibrationError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}
