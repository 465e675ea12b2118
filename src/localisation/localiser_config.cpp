#include "mvpc_testbed/localisation/localiser_config.h"

#include <filesystem>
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

// A count (threads, bits): a whole number, so 2.5 is refused rather than truncated.
int boundedCount(const YamlReader& in, const YAML::Node& map, const char* key,
                 const std::string& path, int fallback, int min, int max) {
  const long long v = in.integer(map, key, path, fallback);
  if (v < min || v > max)
    in.fail(YamlReader::join(path, key), std::to_string(v) + " is outside [" +
                                             std::to_string(min) + ", " + std::to_string(max) + "]");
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
    c.detector.decimation = bounded(in, det, "decimation", "detector", c.detector.decimation, 1, 8);
    c.detector.blur = bounded(in, det, "blur", "detector", c.detector.blur, -5, 5);
    c.detector.threads = boundedCount(in, det, "threads", "detector", c.detector.threads, 1, 64);
    c.detector.refine_edges = in.boolean(det, "refine_edges", "detector", c.detector.refine_edges);
    c.detector.max_hamming =
        boundedCount(in, det, "max_hamming", "detector", c.detector.max_hamming, 0, 2);
  }
  const YAML::Node trk = in.map(root, "tracking", "", false);
  if (trk) {
    in.onlyKeys(trk, "tracking",
                {"full_scan_interval", "window_margin", "max_velocity_gap", "max_speed", "threads"});
    c.tracking.full_scan_interval = bounded(in, trk, "full_scan_interval", "tracking",
                                            c.tracking.full_scan_interval, 0, 3600);
    c.tracking.window_margin =
        bounded(in, trk, "window_margin", "tracking", c.tracking.window_margin, 1, 500);
    c.tracking.max_velocity_gap =
        bounded(in, trk, "max_velocity_gap", "tracking", c.tracking.max_velocity_gap, 0, 10);
    c.tracking.max_speed = bounded(in, trk, "max_speed", "tracking", c.tracking.max_speed, 0.01, 100);
    c.tracking.threads = boundedCount(in, trk, "threads", "tracking", c.tracking.threads, 1, 64);
  }
  const YAML::Node fus = in.map(root, "fusion", "", false);
  if (fus) {
    in.onlyKeys(fus, "fusion", {"max_age"});
    c.fusion.max_age = bounded(in, fus, "max_age", "fusion", c.fusion.max_age, 1e-3, 10);
  }
  c.lost_after = bounded(in, root, "lost_after", "", c.lost_after, 0.01, 3600);
  return c;
}

}  // namespace mvpc::localisation
