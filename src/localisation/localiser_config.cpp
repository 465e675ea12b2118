#include "mvpc_testbed/localisation/localiser_config.h"

#include <filesystem>
#include <limits>
#include <stdexcept>

#include "mvpc_testbed/localisation/tag_family.h"
#include "mvpc_testbed/scenario/yaml_reader.h"

namespace mvpc::localisation {

using scenario::YamlReader;

namespace {

double bounded(const YamlReader& in, const YAML::Node& map, const char* key,
               const std::string& path, double fallback, double min, double max) {
  const double v = in.number(map, key, path, fallback);
  if (v < min || v > max)
    in.fail(YamlReader::join(path, key), scenario::formatNumber(v) + " is outside [" +
                                             scenario::formatNumber(min) + ", " +
                                             scenario::formatNumber(max) + "]");
  return v;
}

// A count: whole, and small enough for an int (its bounds are the validator's).
int count(const YamlReader& in, const YAML::Node& map, const char* key, const std::string& path,
          int fallback) {
  const long long v = in.integer(map, key, path, fallback);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    in.fail(YamlReader::join(path, key), std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

}  // namespace

std::vector<CameraConfig> loadCameraList(const std::string& file) {
  const YamlReader in = YamlReader::throwing<CalibrationError>(file);
  const YAML::Node root = in.loadMap();
  in.onlyKeys(root, "", {"cameras"});
  const YAML::Node list = root["cameras"];
  if (!list || !list.IsSequence() || list.size() == 0)
    in.fail("cameras", "a non-empty list of cameras is required");
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  const auto resolve = [&folder](const std::string& p) {
    const std::filesystem::path path(p);
    return (path.is_absolute() ? path : folder / path).lexically_normal().string();
  };
  std::vector<CameraConfig> cameras;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "cameras[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    if (!entry.IsMap()) in.fail(path, "must be a map");
    in.onlyKeys(entry, path, {"name", "intrinsics", "extrinsics", "rate", "transport"});
    CameraConfig c;
    c.name = in.string(entry, "name", path, std::nullopt);
    if (c.name.empty() || c.name.find_first_of("/ ") != std::string::npos)
      in.fail(path + ".name", "must be a non-empty name without '/' or spaces");
    for (const CameraConfig& other : cameras)
      if (other.name == c.name) in.fail(path + ".name", "camera '" + c.name + "' listed twice");
    c.intrinsics_file = resolve(in.string(entry, "intrinsics", path, std::nullopt));
    c.extrinsics_file = resolve(in.string(entry, "extrinsics", path, std::nullopt));
    c.rate = bounded(in, entry, "rate", path, c.rate, 0.1, 1000.0);
    const std::string transport = in.string(entry, "transport", path, std::string("raw"));
    if (transport != "raw" && transport != "compressed")
      in.fail(path + ".transport", "'" + transport + "': expected raw or compressed");
    c.compressed = transport == "compressed";
    cameras.push_back(c);
  }
  return cameras;
}

std::vector<CameraModel> loadCameraModels(const std::vector<CameraConfig>& cameras) {
  std::vector<CameraModel> models;
  for (const CameraConfig& c : cameras) {
    CameraIntrinsics intrinsics = loadIntrinsics(c.intrinsics_file);
    CameraExtrinsics extrinsics = loadExtrinsics(c.extrinsics_file);
    intrinsics.camera_name = c.name;
    extrinsics.camera_name = c.name;
    models.emplace_back(intrinsics, extrinsics);
  }
  return models;
}

std::vector<scenario::SettingField<LocaliserConfig>> localiserSettingFields() {
  using scenario::settingField;
  using C = LocaliserConfig;
  return {
      settingField<C>(
          "detector.decimation", 1, 8, [](auto& c) -> auto& { return c.detector.decimation; }),
      settingField<C>(
          "detector.blur", -5, 5, [](auto& c) -> auto& { return c.detector.blur; }),
      settingField<C>(
          "detector.threads", 1, 64, [](auto& c) -> auto& { return c.detector.threads; }),
      settingField<C>(
          "detector.refine_edges", 0, 1, [](auto& c) -> auto& { return c.detector.refine_edges; }),
      settingField<C>(
          "detector.max_hamming", 0, 2, [](auto& c) -> auto& { return c.detector.max_hamming; }),
      settingField<C>(
          "tracking.scan_sweep_frames", 1, 3600,
          [](auto& c) -> auto& { return c.tracking.scan_sweep_frames; }),
      settingField<C>(
          "tracking.scan_min_contrast", 0, 255,
          [](auto& c) -> auto& { return c.tracking.scan_min_contrast; }),
      settingField<C>(
          "tracking.window_margin", 1, 500,
          [](auto& c) -> auto& { return c.tracking.window_margin; }),
      settingField<C>(
          "tracking.max_velocity_gap", 0, 10,
          [](auto& c) -> auto& { return c.tracking.max_velocity_gap; }),
      settingField<C>(
          "tracking.max_speed", 0.01, 100, [](auto& c) -> auto& { return c.tracking.max_speed; }),
      settingField<C>(
          "tracking.threads", 1, 64, [](auto& c) -> auto& { return c.tracking.threads; }),
      settingField<C>(
          "fusion.max_age", 1e-3, 10, [](auto& c) -> auto& { return c.fusion.max_age; }),
      settingField<C>(
          "lost_after", 0.01, 3600, [](auto& c) -> auto& { return c.lost_after; }),
  };
}

std::optional<scenario::SettingProblem> checkLocaliserConfig(const LocaliserConfig& config) {
  return scenario::checkBounds(localiserSettingFields(), config);
}

// Every field is read as it is written (a count must be a whole number: 2.5 threads is
// refused, not truncated), then the whole is checked by the validator live tuning runs too.
LocaliserConfig loadLocaliserConfig(const std::string& file) {
  const YamlReader in = YamlReader::throwing<CalibrationError>(file);
  const YAML::Node root = in.loadMap();
  in.onlyKeys(root, "", {"detector", "tracking", "fusion", "lost_after"});
  LocaliserConfig c;
  const YAML::Node det = in.map(root, "detector", "", false);
  if (det) {
    in.onlyKeys(det, "detector",
                {"family", "decimation", "blur", "threads", "refine_edges", "max_hamming"});
    c.detector.family = in.string(det, "family", "detector", c.detector.family);
    try {
      TagFamily known(c.detector.family);  // refused here, not when the detector starts
    } catch (const std::invalid_argument& e) {
      in.fail("detector.family", e.what());
    }
    c.detector.decimation = in.number(det, "decimation", "detector", c.detector.decimation);
    c.detector.blur = in.number(det, "blur", "detector", c.detector.blur);
    c.detector.threads = count(in, det, "threads", "detector", c.detector.threads);
    c.detector.refine_edges = in.boolean(det, "refine_edges", "detector", c.detector.refine_edges);
    c.detector.max_hamming = count(in, det, "max_hamming", "detector", c.detector.max_hamming);
  }
  const YAML::Node trk = in.map(root, "tracking", "", false);
  if (trk) {
    in.onlyKeys(trk, "tracking",
                {"scan_sweep_frames", "scan_min_contrast", "window_margin", "max_velocity_gap",
                 "max_speed", "threads"});
    c.tracking.scan_sweep_frames =
        count(in, trk, "scan_sweep_frames", "tracking", c.tracking.scan_sweep_frames);
    c.tracking.scan_min_contrast =
        count(in, trk, "scan_min_contrast", "tracking", c.tracking.scan_min_contrast);
    c.tracking.window_margin =
        in.number(trk, "window_margin", "tracking", c.tracking.window_margin);
    c.tracking.max_velocity_gap =
        in.number(trk, "max_velocity_gap", "tracking", c.tracking.max_velocity_gap);
    c.tracking.max_speed = in.number(trk, "max_speed", "tracking", c.tracking.max_speed);
    c.tracking.threads = count(in, trk, "threads", "tracking", c.tracking.threads);
  }
  const YAML::Node fus = in.map(root, "fusion", "", false);
  if (fus) {
    in.onlyKeys(fus, "fusion", {"max_age"});
    c.fusion.max_age = in.number(fus, "max_age", "fusion", c.fusion.max_age);
  }
  c.lost_after = in.number(root, "lost_after", "", c.lost_after);
  if (const std::optional<scenario::SettingProblem> problem = checkLocaliserConfig(c))
    in.fail(problem->name, problem->valueAndWhat());
  return c;
}

}  // namespace mvpc::localisation
