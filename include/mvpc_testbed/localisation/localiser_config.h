// The localiser's configuration files, read by localiser_node, sim_node (its cameras) and
// the offline localise_frames tool alike, so all three run the same settings:
//   - a camera list (config/sim_cameras.yaml is the reference): per camera its name,
//     intrinsics and extrinsics files (relative paths are relative to the list's folder),
//     frame rate and transport;
//   - the localiser settings (config/localiser.yaml): detector, tracking, fusion.
// Loading validates every field and throws CalibrationError naming the file and field.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/localisation/camera_model.h"
#include "mvpc_testbed/localisation/fusion.h"
#include "mvpc_testbed/localisation/localiser.h"
#include "mvpc_testbed/scenario/setting_fields.h"

namespace mvpc::localisation {

struct CameraConfig {
  std::string name;             // topics /<name>/image_raw[/compressed], frame <name>_optical
  std::string intrinsics_file;  // camera_calibration YAML (absolute once loaded)
  std::string extrinsics_file;  // calibration/<name>_extrinsics.yaml (absolute once loaded)
  double rate = 15.0;           // frames per second (sim: rendered; localiser: expected)
  bool compressed = false;      // transport: raw (image_raw) or compressed (JPEG/PNG)
};

std::vector<CameraConfig> loadCameraList(const std::string& file);

// The cameras' models; the configured name replaces the calibration files' camera_name
// (topics and frames carry the configured name).
std::vector<CameraModel> loadCameraModels(const std::vector<CameraConfig>& cameras);

struct LocaliserConfig {
  DetectorSettings detector;
  TrackingSettings tracking;
  FusionSettings fusion;
  double lost_after = 1.0;  // s without a sighting before a robot is warned of
};

// The numeric settings, named as in config/localiser.yaml (section.key), with their bounds;
// cfg/Localiser.cfg offers those safe to change live under the same names with '.' as '_'
// and the same bounds (test_live_settings holds them equal).
std::vector<scenario::SettingField<LocaliserConfig>> localiserSettingFields();

// The one check of the settings, for the loader and live tuning alike: every field in bounds
// (the family name the loader checks as it reads it). The first problem, or none.
std::optional<scenario::SettingProblem> checkLocaliserConfig(const LocaliserConfig& config);

LocaliserConfig loadLocaliserConfig(const std::string& file);

}  // namespace mvpc::localisation
