#include "mvpc_testbed/sim/overhead_camera.h"

#include "mvpc_testbed/localisation/tag_family.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mvpc::sim {
namespace {

void require(bool ok, const std::string& setting, const std::string& what) {
  if (!ok) throw std::invalid_argument(setting + ": " + what);
}

void validate(const RenderSettings& s) {
  const auto isLevel = [](double v) { return v >= 0.0 && v <= 255.0; };
  require(isLevel(s.floor_level), "floor_level", "must be a grey level in [0, 255]");
  require(isLevel(s.outside_level), "outside_level", "must be a grey level in [0, 255]");
  require(isLevel(s.tag_black), "tag_black", "must be a grey level in [0, 255]");
  require(isLevel(s.tag_white), "tag_white", "must be a grey level in [0, 255]");
  require(isLevel(s.body_side_level), "body_side_level", "must be a grey level in [0, 255]");
  require(isLevel(s.body_top_level), "body_top_level", "must be a grey level in [0, 255]");
  require(s.tag_white > s.tag_black, "tag_white", "must be brighter than tag_black");
  require(s.illumination_falloff >= 0.0 && s.illumination_falloff < 1.0, "illumination_falloff",
          "must be in [0, 1) per metre");
  require(s.texture_amplitude >= 0.0 && s.texture_amplitude <= 100.0, "texture_amplitude",
          "must be in [0, 100] grey levels");
  require(s.texture_cell > 0.0, "texture_cell", "must be > 0 m");
  require(s.body_radius >= 0.0, "body_radius", "must be >= 0 m");
  require(s.body_height >= 0.0, "body_height", "must be >= 0 m");
  require(s.supersampling >= 1 && s.supersampling <= 32, "supersampling", "must be in [1, 32]");
  require(s.bitmap_px_per_cell >= 1 && s.bitmap_px_per_cell <= 64, "bitmap_px_per_cell",
          "must be in [1, 64]");
  require(s.blur_sigma >= 0.0 && std::isfinite(s.blur_sigma), "blur_sigma", "must be >= 0 px");
  require(s.noise_sigma >= 0.0 && std::isfinite(s.noise_sigma), "noise_sigma",
          "must be >= 0 grey levels");
}

void validate(const localisation::CameraIntrinsics& in) {
  require(in.width > 0 && in.height > 0, "intrinsics",
          "image size must be positive, got " + std::to_string(in.width) + "x" +
              std::to_string(in.height));
  require(in.camera_matrix(0, 0) > 0.0 && in.camera_matrix(1, 1) > 0.0, "intrinsics",
          "focal lengths must be > 0");
  require(in.distortion.empty() || in.distortion.size() == 5, "intrinsics",
          "plumb_bob distortion needs 5 coefficients (k1 k2 p1 p2 k3) or none, got " +
              std::to_string(in.distortion.size()));
}

cv::Mat toCv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

// Value noise on the floor: a fixed pseudo-random level in [-1, 1] per grid node, blended
// smoothly between nodes. An integer hash keeps it the same on every machine.
double latticeValue(std::int64_t ix, std::int64_t iy, unsigned seed) {
  std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL ^
                    (static_cast<std::uint64_t>(seed) + 1) * 0x165667B19E3779F9ULL;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) / static_cast<double>(1ULL << 53) * 2.0 - 1.0;
}

double valueNoise(double x, double y, unsigned seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double tx = smooth(x - fx), ty = smooth(y - fy);
  const double a = latticeValue(ix, iy, seed), b = latticeValue(ix + 1, iy, seed);
  const double c = latticeValue(ix, iy + 1, seed), d = latticeValue(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) * (1.0 - ty) + (c + (d - c) * tx) * ty;
}

}  // namespace

Eigen::Isometry3d arenaFromTag(const path::PlanarPose& parent, const scenario::TagMount& mount) {
  const double c = std::cos(parent.yaw), s = std::sin(parent.yaw);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(parent.x + c * mount.x - s * mount.y,
                                       parent.y + s * mount.x + c * mount.y, mount.height);
  pose.linear() = Eigen::AngleAxisd(parent.yaw + mount.yaw, Eigen::Vector3d::UnitZ()).matrix();
  return pose;
}

struct OverheadCameraRenderer::Impl {
  localisation::CameraIntrinsics intrinsics;
  localisation::CameraExtrinsics extrinsics;
  RenderSettings settings;
  scenario::Arena arena;
  std::unique_ptr<localisation::TagFamily> family;

  cv::Mat camera_matrix;  // K of the intrinsics
  cv::Mat distortion;     // 1x5 plumb_bob, zeros when not rendered
  cv::Mat rvec, tvec;     // optical <- arena
  bool distorted = false;
  // The geometry is drawn undistorted on a canvas with the same focal lengths, shifted by
  // canvas_offset so that it covers every pixel the distortion maps into the image.
  cv::Point2d canvas_offset{0.0, 0.0};
  cv::Size canvas_size;
  cv::Mat canvas_matrix;
  cv::Mat map_x, map_y;  // image pixel -> canvas pixel (only when distorted)
  // Which image pixels sample each kBlock x kBlock block of the canvas (through the
  // distortion map): the image rect to re-form when a canvas rect changes.
  static constexpr int kBlock = 16;
  cv::Size block_grid;
  std::vector<cv::Rect> block_image_bounds;
  int blur_radius = 0;    // px, half the Gaussian kernel
  cv::Mat static_canvas;  // CV_32F: floor and reference tags
  cv::Mat static_frame;   // CV_32F: static_canvas formed into an image (distortion, blur)
  std::vector<TagTruth> reference_truth;

  // The square's edge in bitmap cells, and the bitmap's own width (it includes the white
  // border cell around tag36h11's black square).
  int cells_in_square = 0, cells_in_bitmap = 0;
  mutable std::mutex bitmap_mutex;
  // id -> upscaled bitmap, CV_32FC2: (grey level, coverage 1), so that one warp with a
  // zero border gives both the premultiplied tag and how much of each pixel it covers.
  mutable std::map<int, cv::Mat> bitmaps;

  Eigen::Vector3d toOptical(const Eigen::Vector3d& arena_point) const {
    return extrinsics.arena_from_optical.inverse() * arena_point;
  }

  std::vector<cv::Point2d> projectToCanvas(const std::vector<cv::Point3d>& points) const {
    std::vector<cv::Point2d> pixels;
    cv::projectPoints(points, rvec, tvec, canvas_matrix, cv::noArray(), pixels);
    return pixels;
  }

  bool inFront(const std::vector<cv::Point3d>& points) const {
    constexpr double kMinDepth = 1e-3;  // m
    for (const cv::Point3d& p : points) {
      if (toOptical(Eigen::Vector3d(p.x, p.y, p.z)).z() < kMinDepth) return false;
    }
    return true;
  }

  void setUpCanvas() {
    const int w = intrinsics.width, h = intrinsics.height;
    canvas_matrix = camera_matrix.clone();
    canvas_size = cv::Size(w, h);
    if (!distorted) return;
    std::vector<cv::Point2f> image_pixels;
    image_pixels.reserve(static_cast<size_t>(w) * h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        image_pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
    std::vector<cv::Point2f> undistorted;
    const cv::TermCriteria converged(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6);
    cv::undistortPoints(image_pixels, undistorted, camera_matrix, distortion, cv::noArray(),
                        camera_matrix, converged);
    float min_x = 0.0f, min_y = 0.0f, max_x = static_cast<float>(w - 1),
          max_y = static_cast<float>(h - 1);
    for (const cv::Point2f& p : undistorted) {
      require(std::isfinite(p.x) && std::isfinite(p.y), "intrinsics",
              "distortion cannot be inverted over the image");
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
    require(max_x - min_x < 4.0f * w && max_y - min_y < 4.0f * h, "intrinsics",
            "distortion maps the image onto more than 4 times its size");
    constexpr float kMargin = 2.0f;  // px, room for interpolation at the canvas edge
    canvas_offset = cv::Point2d(std::ceil(kMargin - min_x), std::ceil(kMargin - min_y));
    canvas_size = cv::Size(static_cast<int>(std::ceil(max_x + canvas_offset.x + kMargin)),
                           static_cast<int>(std::ceil(max_y + canvas_offset.y + kMargin)));
    canvas_matrix.at<double>(0, 2) += canvas_offset.x;
    canvas_matrix.at<double>(1, 2) += canvas_offset.y;
    map_x.create(h, w, CV_32F);
    map_y.create(h, w, CV_32F);
    block_grid = cv::Size((canvas_size.width + kBlock - 1) / kBlock,
                          (canvas_size.height + kBlock - 1) / kBlock);
    block_image_bounds.assign(static_cast<size_t>(block_grid.area()), cv::Rect());
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const cv::Point2f& p = undistorted[static_cast<size_t>(v) * w + u];
        const float x = p.x + static_cast<float>(canvas_offset.x);
        const float y = p.y + static_cast<float>(canvas_offset.y);
        map_x.at<float>(v, u) = x;
        map_y.at<float>(v, u) = y;
        // Bilinear sampling reads the 2x2 canvas pixels around (x, y).
        for (const float bx : {x, x + 1.0f}) {
          for (const float by : {y, y + 1.0f}) {
            const int col = std::clamp(static_cast<int>(bx) / kBlock, 0, block_grid.width - 1);
            const int row = std::clamp(static_cast<int>(by) / kBlock, 0, block_grid.height - 1);
            cv::Rect& bounds =
                block_image_bounds[static_cast<size_t>(row) * block_grid.width + col];
            bounds = bounds.empty() ? cv::Rect(u, v, 1, 1) : bounds | cv::Rect(u, v, 1, 1);
          }
        }
      }
    }
  }

  // The image pixels whose value depends on the canvas pixels in `changed`.
  cv::Rect imageRectOf(const cv::Rect& changed) const {
    if (!distorted) return changed;
    cv::Rect bounds;
    for (int row = changed.y / kBlock; row <= (changed.br().y - 1) / kBlock; ++row) {
      for (int col = changed.x / kBlock; col <= (changed.br().x - 1) / kBlock; ++col) {
        const cv::Rect& b = block_image_bounds[static_cast<size_t>(row) * block_grid.width + col];
        if (!b.empty()) bounds = bounds.empty() ? b : bounds | b;
      }
    }
    return bounds;
  }

  // The image (before noise) over `region` from the canvas: distortion, then blur. Exact
  // only `blur_radius` px inside `region`'s edges, except at the image's own edges.
  cv::Mat formImage(const cv::Mat& canvas, const cv::Rect& region) const {
    cv::Mat image;
    if (distorted) {
      cv::remap(canvas, image, map_x(region), map_y(region), cv::INTER_LINEAR,
                cv::BORDER_REPLICATE);
    } else {
      image = canvas(region).clone();
    }
    if (blur_radius > 0) {
      const int k = 2 * blur_radius + 1;
      cv::GaussianBlur(image, image, cv::Size(k, k), settings.blur_sigma, settings.blur_sigma,
                       cv::BORDER_REPLICATE);
    }
    return image;
  }

  void renderFloor() {
    const RenderSettings& s = settings;
    static_canvas.create(canvas_size, CV_32F);
    const Eigen::Matrix3d k_inverse = [&] {
      Eigen::Matrix3d k;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) k(r, c) = canvas_matrix.at<double>(r, c);
      return k.inverse().eval();
    }();
    const Eigen::Matrix3d arena_rotation = extrinsics.arena_from_optical.linear();
    const Eigen::Vector3d centre = extrinsics.arena_from_optical.translation();
    for (int v = 0; v < canvas_size.height; ++v) {
      float* row = static_canvas.ptr<float>(v);
      for (int u = 0; u < canvas_size.width; ++u) {
        const Eigen::Vector3d ray = arena_rotation * (k_inverse * Eigen::Vector3d(u, v, 1.0));
        if (ray.z() >= 0.0) {  // above the horizon: no floor there
          row[u] = static_cast<float>(s.outside_level);
          continue;
        }
        const Eigen::Vector3d floor = centre + ray * (-centre.z() / ray.z());
        const bool in_arena = floor.x() >= 0.0 && floor.x() <= arena.width && floor.y() >= 0.0 &&
                              floor.y() <= arena.height;
        const double distance = (floor.head<2>() - s.brightest_point).norm();
        const double illumination = std::max(0.2, 1.0 - s.illumination_falloff * distance);
        const double texture =
            s.texture_amplitude *
            valueNoise(floor.x() / s.texture_cell, floor.y() / s.texture_cell, s.texture_seed);
        const double level = (in_arena ? s.floor_level : s.outside_level) * illumination + texture;
        row[u] = static_cast<float>(std::clamp(level, 0.0, 255.0));
      }
    }
  }

  const cv::Mat& bitmap(int id) const {
    std::lock_guard<std::mutex> lock(bitmap_mutex);
    auto found = bitmaps.find(id);
    if (found != bitmaps.end()) return found->second;
    const cv::Mat cells = family->bitmap(id);
    // Upscaled by whole cells: upscaled pixel U belongs to cell floor(U / px_per_cell), so
    // cell i spans [i * px_per_cell - 0.5, (i + 1) * px_per_cell - 0.5] in pixel coordinates.
    const int px_per_cell = settings.bitmap_px_per_cell;
    cv::Mat upscaled(cells.rows * px_per_cell, cells.cols * px_per_cell, CV_32FC2);
    for (int r = 0; r < upscaled.rows; ++r) {
      for (int c = 0; c < upscaled.cols; ++c) {
        const bool white = cells.at<uint8_t>(r / px_per_cell, c / px_per_cell) > 127;
        upscaled.at<cv::Vec2f>(r, c) =
            cv::Vec2f(static_cast<float>(white ? settings.tag_white : settings.tag_black), 1.0f);
      }
    }
    return bitmaps.emplace(id, upscaled).first->second;
  }

  void checkTag(int id, double size, const std::string& what) const {
    require(id >= 0 && id < family->codes(), what,
            "tag id " + std::to_string(id) + " is not in " + settings.family + " (0.." +
                std::to_string(family->codes() - 1) + ")");
    require(size > 0.0 && std::isfinite(size), what, "tag size must be > 0 m");
  }

  // Tag-frame points of a tag's corners at +-half, in the order bitmap top-left, top-right,
  // bottom-right, bottom-left (tag y points up the bitmap).
  static std::vector<cv::Point3d> squareCorners(const Eigen::Isometry3d& arena_from_tag,
                                                double half) {
    const Eigen::Vector3d local[4] = {
        {-half, half, 0.0}, {half, half, 0.0}, {half, -half, 0.0}, {-half, -half, 0.0}};
    std::vector<cv::Point3d> corners;
    for (const Eigen::Vector3d& p : local) {
      const Eigen::Vector3d a = arena_from_tag * p;
      corners.emplace_back(a.x(), a.y(), a.z());
    }
    return corners;
  }

  // Warps the tag's bitmap onto the canvas with pixel-coverage anti-aliasing; returns the
  // canvas rect it changed (empty: none).
  cv::Rect drawTag(cv::Mat& canvas, int id, double size,
                   const Eigen::Isometry3d& arena_from_tag) const {
    const double cell = size / cells_in_square;
    const std::vector<cv::Point3d> outer =
        squareCorners(arena_from_tag, 0.5 * cells_in_bitmap * cell);
    if (!inFront(outer)) return cv::Rect();
    const std::vector<cv::Point2d> projected = projectToCanvas(outer);
    double min_x = projected[0].x, max_x = min_x, min_y = projected[0].y, max_y = min_y;
    for (const cv::Point2d& p : projected) {
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    }
    const cv::Rect bounds(
        cv::Point(static_cast<int>(std::floor(min_x)) - 1, static_cast<int>(std::floor(min_y)) - 1),
        cv::Point(static_cast<int>(std::ceil(max_x)) + 2, static_cast<int>(std::ceil(max_y)) + 2));
    const cv::Rect roi = bounds & cv::Rect(0, 0, canvas.cols, canvas.rows);
    if (roi.empty()) return roi;

    // Patch pixel a covers canvas [x0 - 0.5 + a / S, x0 - 0.5 + (a + 1) / S]: its centre is
    // canvas x = x0 - 0.5 + (a + 0.5) / S, i.e. a = (x - x0 + 0.5) S - 0.5.
    const int s = settings.supersampling;
    std::vector<cv::Point2f> destination;
    for (const cv::Point2d& p : projected) {
      destination.emplace_back(static_cast<float>((p.x - roi.x + 0.5) * s - 0.5),
                               static_cast<float>((p.y - roi.y + 0.5) * s - 0.5));
    }
    // The bitmap's outer edges in its upscaled pixels (centres at integers).
    const cv::Mat& tag_image = bitmap(id);
    const float far = static_cast<float>(tag_image.cols) - 0.5f;
    const std::vector<cv::Point2f> source = {
        {-0.5f, -0.5f}, {far, -0.5f}, {far, far}, {-0.5f, far}};
    const cv::Mat homography = cv::getPerspectiveTransform(source, destination);

    const cv::Size patch_size(roi.width * s, roi.height * s);
    cv::Mat patch, pixels;
    cv::warpPerspective(tag_image, patch, homography, patch_size, cv::INTER_LINEAR,
                        cv::BORDER_CONSTANT, cv::Scalar(0.0, 0.0));
    cv::resize(patch, pixels, roi.size(), 0.0, 0.0, cv::INTER_AREA);
    cv::Mat tag_and_coverage[2];
    cv::split(pixels, tag_and_coverage);
    cv::Mat background = canvas(roi);
    const cv::Mat composite = tag_and_coverage[0] + background.mul(1.0 - tag_and_coverage[1]);
    composite.copyTo(background);
    return roi;
  }

  // Returns the canvas rect it changed (empty: none).
  cv::Rect drawBody(cv::Mat& canvas, const RobotView& robot) const {
    if (settings.body_radius <= 0.0) return cv::Rect();
    const double top = std::min(settings.body_height, robot.mount.height);
    if (top <= 0.0) return cv::Rect();
    constexpr int kRimPoints = 48;
    std::vector<cv::Point3d> top_rim, all_rims;
    for (int i = 0; i < kRimPoints; ++i) {
      const double a = 2.0 * M_PI * i / kRimPoints;
      const double x = robot.pose.x + settings.body_radius * std::cos(a);
      const double y = robot.pose.y + settings.body_radius * std::sin(a);
      top_rim.emplace_back(x, y, top);
      all_rims.emplace_back(x, y, top);
      all_rims.emplace_back(x, y, 0.0);
    }
    if (!inFront(all_rims)) return cv::Rect();
    constexpr int kShift = 4;  // sub-pixel vertices: coordinates in 1/16 px
    const auto toFixed = [](const std::vector<cv::Point2d>& pixels) {
      std::vector<cv::Point> fixed;
      for (const cv::Point2d& p : pixels)
        fixed.emplace_back(static_cast<int>(std::lround(p.x * (1 << kShift))),
                           static_cast<int>(std::lround(p.y * (1 << kShift))));
      return fixed;
    };
    // A cylinder is convex, so its silhouette is the hull of both rims' images.
    std::vector<cv::Point> hull;
    cv::convexHull(toFixed(projectToCanvas(all_rims)), hull);
    cv::fillConvexPoly(canvas, hull, cv::Scalar(settings.body_side_level), cv::LINE_8, kShift);
    cv::fillConvexPoly(canvas, toFixed(projectToCanvas(top_rim)),
                       cv::Scalar(settings.body_top_level), cv::LINE_8, kShift);
    const cv::Rect fixed_bounds = cv::boundingRect(hull);
    const cv::Rect bounds(fixed_bounds.x / (1 << kShift) - 1, fixed_bounds.y / (1 << kShift) - 1,
                          fixed_bounds.width / (1 << kShift) + 3,
                          fixed_bounds.height / (1 << kShift) + 3);
    return bounds & cv::Rect(0, 0, canvas.cols, canvas.rows);
  }

  // The truth of a tag if its black square lies wholly inside the image.
  bool truthOf(int id, int robot_id, double size, const Eigen::Isometry3d& arena_from_tag,
               TagTruth* truth) const {
    std::vector<cv::Point3d> points = squareCorners(arena_from_tag, 0.5 * size);
    if (!inFront(points)) return false;
    // Undistorted, on the canvas: guards against distortion folding far points back in.
    for (const cv::Point2d& p : projectToCanvas(points)) {
      if (p.x < 0.0 || p.y < 0.0 || p.x > canvas_size.width - 1 || p.y > canvas_size.height - 1)
        return false;
    }
    // AprilTag's order (-1, 1), (1, 1), (1, -1), (-1, -1) in its homography frame, whose y
    // runs down the bitmap: bottom-left, bottom-right, top-right, top-left.
    std::vector<cv::Point3d> ordered = {points[3], points[2], points[1], points[0]};
    const Eigen::Vector3d centre = arena_from_tag.translation();
    ordered.emplace_back(centre.x(), centre.y(), centre.z());
    std::vector<cv::Point2d> pixels;
    cv::projectPoints(ordered, rvec, tvec, camera_matrix, distortion, pixels);
    for (int i = 0; i < 4; ++i) {
      if (pixels[i].x < 0.0 || pixels[i].y < 0.0 || pixels[i].x > intrinsics.width - 1 ||
          pixels[i].y > intrinsics.height - 1)
        return false;
    }
    truth->id = id;
    truth->robot_id = robot_id;
    truth->size = size;
    truth->arena_from_tag = arena_from_tag;
    for (int i = 0; i < 4; ++i) truth->corners[i] = Eigen::Vector2d(pixels[i].x, pixels[i].y);
    truth->centre = Eigen::Vector2d(pixels[4].x, pixels[4].y);
    return true;
  }
};

OverheadCameraRenderer::OverheadCameraRenderer(
    const localisation::CameraIntrinsics& intrinsics,
    const localisation::CameraExtrinsics& extrinsics, const RenderSettings& settings,
    const scenario::Arena& arena, const std::vector<scenario::TagMount>& reference_tags)
    : impl_(std::make_unique<Impl>()) {
  validate(settings);
  validate(intrinsics);
  Impl& m = *impl_;
  m.intrinsics = intrinsics;
  m.extrinsics = extrinsics;
  m.settings = settings;
  m.arena = arena;
  m.family = std::make_unique<localisation::TagFamily>(settings.family);
  m.cells_in_square = m.family->widthAtBorder();
  m.cells_in_bitmap = m.family->totalWidth();

  m.camera_matrix = toCv(intrinsics.camera_matrix);
  m.distortion = cv::Mat::zeros(1, 5, CV_64F);
  if (settings.distort) {
    for (size_t i = 0; i < intrinsics.distortion.size(); ++i) {
      m.distortion.at<double>(0, static_cast<int>(i)) = intrinsics.distortion[i];
      if (intrinsics.distortion[i] != 0.0) m.distorted = true;
    }
  }
  const Eigen::Isometry3d optical_from_arena = extrinsics.arena_from_optical.inverse();
  cv::Rodrigues(toCv(optical_from_arena.linear()), m.rvec);
  const Eigen::Vector3d t = optical_from_arena.translation();
  m.tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());

  // GaussianBlur's own choice for float images: 4 sigma each side.
  m.blur_radius =
      settings.blur_sigma > 0.0 ? static_cast<int>(std::ceil(4.0 * settings.blur_sigma)) : 0;
  m.setUpCanvas();
  m.renderFloor();
  for (const scenario::TagMount& tag : reference_tags) {
    m.checkTag(tag.id, tag.size, "reference tag " + std::to_string(tag.id));
    const Eigen::Isometry3d pose = arenaFromTag(path::PlanarPose(), tag);
    m.drawTag(m.static_canvas, tag.id, tag.size, pose);
    TagTruth truth;
    if (m.truthOf(tag.id, -1, tag.size, pose, &truth)) m.reference_truth.push_back(truth);
  }
  m.static_frame =
      m.formImage(m.static_canvas, cv::Rect(0, 0, intrinsics.width, intrinsics.height));
}

OverheadCameraRenderer::~OverheadCameraRenderer() = default;

cv::Mat OverheadCameraRenderer::render(const std::vector<RobotView>& robots, unsigned seed,
                                       std::vector<TagTruth>* truth) const {
  const Impl& m = *impl_;
  for (const RobotView& robot : robots) {
    const std::string what = "robot " + std::to_string(robot.robot_id);
    m.checkTag(robot.mount.id, robot.mount.size, what);
    require(std::isfinite(robot.pose.x) && std::isfinite(robot.pose.y) &&
                std::isfinite(robot.pose.yaw) && std::isfinite(robot.mount.x) &&
                std::isfinite(robot.mount.y) && std::isfinite(robot.mount.yaw) &&
                std::isfinite(robot.mount.height),
            what, "pose and tag mount must be finite");
  }
  // Only what the robots change is drawn and formed into the image again, on top of the
  // static frame: distortion and blur are the costly part of a whole frame.
  cv::Mat canvas = m.static_canvas.clone();
  std::vector<cv::Rect> changed;
  for (const RobotView& robot : robots) changed.push_back(m.drawBody(canvas, robot));
  // Lower tags first, so a higher one covers it where they overlap in the image.
  std::vector<const RobotView*> by_height;
  for (const RobotView& robot : robots)
    if (robot.tag_visible) by_height.push_back(&robot);
  std::stable_sort(by_height.begin(), by_height.end(), [](const RobotView* a, const RobotView* b) {
    return a->mount.height < b->mount.height;
  });
  for (const RobotView* robot : by_height) {
    changed.push_back(m.drawTag(canvas, robot->mount.id, robot->mount.size,
                                arenaFromTag(robot->pose, robot->mount)));
  }

  cv::Mat frame = m.static_frame.clone();
  const cv::Rect image_rect(0, 0, frame.cols, frame.rows);
  for (const cv::Rect& rect : changed) {
    if (rect.empty()) continue;
    // The blur spreads a change blur_radius px further and needs as much again around it.
    const int r = m.blur_radius;
    const cv::Rect target =
        (m.imageRectOf(rect) + cv::Point(-r, -r) + cv::Size(2 * r, 2 * r)) & image_rect;
    if (target.empty()) continue;
    const cv::Rect region = (target + cv::Point(-r, -r) + cv::Size(2 * r, 2 * r)) & image_rect;
    m.formImage(canvas, region)(target - region.tl()).copyTo(frame(target));
  }
  if (m.settings.noise_sigma > 0.0) {
    cv::Mat noise(frame.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, m.settings.noise_sigma);
    frame += noise;
  }
  cv::Mat grey;
  frame.convertTo(grey, CV_8U);  // rounds and saturates

  if (truth) {
    truth->clear();
    for (const RobotView& robot : robots) {
      TagTruth tag;
      if (robot.tag_visible && m.truthOf(robot.mount.id, robot.robot_id, robot.mount.size,
                                         arenaFromTag(robot.pose, robot.mount), &tag))
        truth->push_back(tag);
    }
    truth->insert(truth->end(), m.reference_truth.begin(), m.reference_truth.end());
  }
  return grey;
}

const localisation::CameraIntrinsics& OverheadCameraRenderer::intrinsics() const {
  return impl_->intrinsics;
}
const localisation::CameraExtrinsics& OverheadCameraRenderer::extrinsics() const {
  return impl_->extrinsics;
}
const RenderSettings& OverheadCameraRenderer::settings() const { return impl_->settings; }

}  // namespace mvpc::sim
