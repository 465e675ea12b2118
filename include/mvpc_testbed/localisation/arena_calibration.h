// A camera's pose in the arena from fixed reference tags on the floor (calibration/
// arena_tags.yaml) seen in one or more of its images: cv::solvePnP on all corners of all
// reference tags seen (corner pixels averaged per tag over the images), per-tag
// reprojection error, and refusal when too few tags are seen or the error is too large.
#pragma once

#include <string>
#include <vector>

#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/localisation/tag_detector.h"

namespace mvpc::localisation {

struct ArenaCalibrationSettings {
  int min_tags = 2;         // reference tags that must be seen (>= 2: one tag is ambiguous)
  double max_rms_px = 1.0;  // px, largest accepted reprojection RMS of any one tag
};

struct TagReprojection {
  int id = -1;
  int images = 0;       // images it was seen in (its corners are their mean)
  double rms_px = 0.0;  // px, over its 4 corners, solved pose vs mean detected corners
};

struct ArenaCalibration {
  bool accepted = false;
  std::string reason;                 // why it was refused; empty when accepted
  CameraExtrinsics extrinsics;        // camera_name from the intrinsics; RMS over all corners
  std::vector<TagReprojection> tags;  // reference tags used, by id (empty if none solved)
  std::vector<int> unknown_ids;       // detected ids that are not reference tags (ignored)
};

// `images` holds each image's detections (corners in OpenCV pixels, as TagDetector gives
// them). Refused (accepted false, with the reason) when fewer than min_tags reference tags
// are seen, a reference id is detected twice in one image, or a tag's reprojection RMS
// exceeds max_rms_px. Throws std::invalid_argument when settings are out of range
// (min_tags < 2, max_rms_px <= 0).
ArenaCalibration calibrateArena(
    const std::vector<std::vector<TagDetection>>& images, const ArenaTags& reference,
    const CameraIntrinsics& intrinsics,
    const ArenaCalibrationSettings& settings = ArenaCalibrationSettings());

}  // namespace mvpc::localisation
