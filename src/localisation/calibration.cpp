#include "mvpc_testbed/localisation/calibration.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>

#include "mvpc_testbed/scenario/yaml_reader.h"

namespace mvpc::localisation {
namespace {

using scenario::formatNumber;
using scenario::YamlReader;

YamlReader reader(const std::string& file) { return YamlReader::throwing<CalibrationError>(file); }

// A ROS camera_calibration matrix section {rows, cols, data}, row-major.
std::vector<double> readMatrix(const YamlReader& in, const YAML::Node& root, const std::string& key,
                               int rows, int cols) {
  const YAML::Node node = in.map(root, key, "", true);
  in.onlyKeys(node, key, {"rows", "cols", "data"});
  const long long r = in.integer(node, "rows", key, std::nullopt);
  const long long c = in.integer(node, "cols", key, std::nullopt);
  if (r != rows) {
    in.fail(key + ".rows", "must be " + std::to_string(rows) + ", got " + std::to_string(r));
  }
  if (c != cols) {
    in.fail(key + ".cols", "must be " + std::to_string(cols) + ", got " + std::to_string(c));
  }
  return in.numbers(node, "data", key, static_cast<std::size_t>(rows * cols));
}

}  // namespace

const scenario::TagMount* ArenaTags::find(int id) const {
  for (const scenario::TagMount& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

CameraIntrinsics loadIntrinsics(const std::string& file) {
  const YamlReader in = reader(file);
  const YAML::Node root = in.loadMap();
  in.onlyKeys(root, "",
              {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
               "distortion_coefficients", "rectification_matrix", "projection_matrix"});
  CameraIntrinsics c;
  c.width = static_cast<int>(in.integer(root, "image_width", "", std::nullopt));
  c.height = static_cast<int>(in.integer(root, "image_height", "", std::nullopt));
  if (c.width <= 0) in.fail("image_width", "must be > 0, got " + std::to_string(c.width));
  if (c.height <= 0) in.fail("image_height", "must be > 0, got " + std::to_string(c.height));
  c.camera_name = in.string(root, "camera_name", "", std::nullopt);
  if (c.camera_name.empty()) in.fail("camera_name", "must not be empty");

  const std::vector<double> k = readMatrix(in, root, "camera_matrix", 3, 3);
  c.camera_matrix = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(k.data());
  const Eigen::Matrix3d& K = c.camera_matrix;
  const std::string kf = "camera_matrix.data";
  if (!(K(0, 0) > 0.0)) in.fail(kf, "fx (entry 0) must be > 0, got " + formatNumber(K(0, 0)));
  if (!(K(1, 1) > 0.0)) in.fail(kf, "fy (entry 4) must be > 0, got " + formatNumber(K(1, 1)));
  // OpenCV's projection (which the renderer uses) has no skew term.
  if (K(0, 1) != 0.0) in.fail(kf, "skew (entry 1) must be 0, got " + formatNumber(K(0, 1)));
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
    in.fail(kf, "must be [fx, 0, cx, 0, fy, cy, 0, 0, 1]");
  }
  if (!(K(0, 2) >= 0.0 && K(0, 2) <= c.width)) {
    in.fail(kf, "cx (entry 2) = " + formatNumber(K(0, 2)) + " is outside the image [0, " +
                    std::to_string(c.width) + "]");
  }
  if (!(K(1, 2) >= 0.0 && K(1, 2) <= c.height)) {
    in.fail(kf, "cy (entry 5) = " + formatNumber(K(1, 2)) + " is outside the image [0, " +
                    std::to_string(c.height) + "]");
  }

  const std::string model = in.string(root, "distortion_model", "", std::nullopt);
  if (model != "plumb_bob") {
    in.fail("distortion_model", "'" + model + "' is not supported (only plumb_bob)");
  }
  c.distortion = readMatrix(in, root, "distortion_coefficients", 1, 5);
  readMatrix(in, root, "rectification_matrix", 3, 3);
  readMatrix(in, root, "projection_matrix", 3, 4);
  return c;
}

CameraExtrinsics loadExtrinsics(const std::string& file) {
  const YamlReader in = reader(file);
  const YAML::Node root = in.loadMap();
  in.onlyKeys(root, "",
              {"camera_name", "parent_frame", "child_frame", "translation", "rotation",
               "reprojection_rms_px"});
  CameraExtrinsics e;
  e.camera_name = in.string(root, "camera_name", "", std::nullopt);
  if (e.camera_name.empty()) in.fail("camera_name", "must not be empty");
  const std::string parent = in.string(root, "parent_frame", "", std::nullopt);
  if (parent != "arena") in.fail("parent_frame", "must be 'arena', got '" + parent + "'");
  const std::string child = in.string(root, "child_frame", "", std::nullopt);
  if (child != e.opticalFrame()) {
    in.fail("child_frame",
            "must be '" + e.opticalFrame() + "' (camera_name + '_optical'), got '" + child + "'");
  }
  const std::vector<double> t = in.numbers(root, "translation", "", 3);
  const std::vector<double> q = in.numbers(root, "rotation", "", 4);
  Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);  // file order x y z w
  if (std::abs(rotation.norm() - 1.0) > 1e-6) {
    in.fail("rotation",
            "quaternion norm is " + formatNumber(rotation.norm()) + ", must be 1 within 1e-6");
  }
  rotation.normalize();
  e.arena_from_optical = Eigen::Isometry3d::Identity();
  e.arena_from_optical.linear() = rotation.toRotationMatrix();
  e.arena_from_optical.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  e.reprojection_rms_px = in.number(root, "reprojection_rms_px", "", 0.0);
  if (e.reprojection_rms_px < 0.0) {
    in.fail("reprojection_rms_px", "must be >= 0, got " + formatNumber(e.reprojection_rms_px));
  }
  return e;
}

void saveExtrinsics(const std::string& file, const CameraExtrinsics& extrinsics) {
  std::ofstream out(file);
  if (!out) throw CalibrationError(file, "(file)", "cannot be written");
  const Eigen::Quaterniond q(extrinsics.arena_from_optical.rotation());
  const Eigen::Vector3d& t = extrinsics.arena_from_optical.translation();
  // 17 significant digits: a double reads back bit for bit.
  out << std::setprecision(17);
  out << "# Camera pose in the arena (format: include/mvpc_testbed/localisation/calibration.h).\n"
      << "camera_name: " << extrinsics.camera_name << "\n"
      << "parent_frame: arena\n"
      << "child_frame: " << extrinsics.opticalFrame() << "\n"
      << "translation: [" << t.x() << ", " << t.y() << ", " << t.z() << "]  # m\n"
      << "rotation: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w()
      << "]  # qx qy qz qw, arena <- optical\n"
      << "reprojection_rms_px: " << extrinsics.reprojection_rms_px << "\n";
  out.flush();
  if (!out) throw CalibrationError(file, "(file)", "cannot be written");
}

ArenaTags loadArenaTags(const std::string& file) {
  const YamlReader in = reader(file);
  const YAML::Node root = in.loadMap();
  in.onlyKeys(root, "", {"family", "tags"});
  ArenaTags a;
  a.family = in.string(root, "family", "", std::nullopt);
  if (a.family.empty()) in.fail("family", "must not be empty");
  const YAML::Node tags = root["tags"];
  if (!tags) in.fail("tags", "missing (required list of reference tags)");
  if (!tags.IsSequence()) in.fail("tags", "expected a list of reference tags");
  std::set<int> ids;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const YAML::Node node = tags[i];
    std::string path = "tags[" + std::to_string(i) + "]";
    if (!node.IsMap()) in.fail(path, "expected a map of tag fields");
    scenario::TagMount t;
    t.id = static_cast<int>(in.integer(node, "id", path, std::nullopt));
    if (t.id < 0) in.fail(path + ".id", "must be >= 0, got " + std::to_string(t.id));
    if (!ids.insert(t.id).second) {
      in.fail(path + ".id", "duplicate tag id " + std::to_string(t.id) + " (ids must be unique)");
    }
    path = "tags[id=" + std::to_string(t.id) + "]";
    in.onlyKeys(node, path, {"id", "size", "x", "y", "yaw", "height"});
    t.size = in.number(node, "size", path, std::nullopt);
    t.x = in.number(node, "x", path, std::nullopt);
    t.y = in.number(node, "y", path, std::nullopt);
    t.yaw = in.number(node, "yaw", path, std::nullopt);
    t.height = in.number(node, "height", path, std::nullopt);
    if (!(t.size > 0.0)) in.fail(path + ".size", "must be > 0, got " + formatNumber(t.size));
    if (t.height < 0.0) in.fail(path + ".height", "must be >= 0, got " + formatNumber(t.height));
    a.tags.push_back(t);
  }
  if (a.tags.size() < 2) {
    in.fail("tags",
            "needs at least 2 reference tags (a camera pose from one tag is ambiguous), "
            "got " +
                std::to_string(a.tags.size()));
  }
  return a;
}

}  // namespace mvpc::localisation
