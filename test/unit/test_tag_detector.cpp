// TagDetector: real photographs against the AprilTag library's own expected detections, the
// pixel convention on a synthetic tag placed exactly, and window detection == full frame.
#include "mvpc_testbed/localisation/tag_detector.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "synthetic_tags.h"

using mvpc::localisation::DetectorSettings;
using mvpc::localisation::TagDetection;
using mvpc::localisation::TagDetector;
using mvpc::localisation::toAprilTagPixel;
namespace synth = mvpc::localisation::test;

namespace {

const std::string kPhotos = std::string(MVPC_SOURCE_DIR) + "/test/data/apriltag_photos/";

struct ExpectedTag {
  int id;
  std::array<Eigen::Vector2d, 4> corners;  // AprilTag's raw pixels (centres at +0.5)
};

// Lines "id, (x y), (x y), (x y), (x y)", as written by AprilTag's test suite.
std::vector<ExpectedTag> readExpected(const std::string& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  const std::regex number(R"([-+0-9.eE]+)");
  std::vector<ExpectedTag> tags;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> values;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number);
         it != std::sregex_iterator(); ++it)
      values.push_back(std::stod(it->str()));
    if (values.empty()) continue;
    EXPECT_EQ(values.size(), 9u) << file << ": " << line;
    if (values.size() != 9u) continue;
    ExpectedTag tag{static_cast<int>(values[0]), {}};
    for (int k = 0; k < 4; ++k) tag.corners[k] = {values[1 + 2 * k], values[2 + 2 * k]};
    tags.push_back(tag);
  }
  return tags;
}

double maxCornerError(const std::array<Eigen::Vector2d, 4>& a,
                      const std::array<Eigen::Vector2d, 4>& b) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (a[k] - b[k]).norm());
  return worst;
}

// Settings of the photos' README: quad_decimate 1, no edge refinement, one thread, tag36h11
// (AprilTag's test adds the family with its default 2 correctable bits).
DetectorSettings photoSettings() {
  DetectorSettings s;
  s.family = "tag36h11";
  s.decimation = 1.0;
  s.blur = 0.0;
  s.threads = 1;
  s.refine_edges = false;
  s.max_hamming = 2;
  return s;
}

class RealPhotos : public ::testing::TestWithParam<std::string> {};

TEST_P(RealPhotos, SameIdsAndRawCornersAsAprilTagsOwnTest) {
  const std::vector<ExpectedTag> expected = readExpected(kPhotos + GetParam() + ".txt");
  ASSERT_FALSE(expected.empty());
  // The camera-frame path: 8-bit grey cv::Mat.
  const cv::Mat grey = cv::imread(kPhotos + GetParam() + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(grey.empty());
  ASSERT_EQ(grey.type(), CV_8UC1);
  TagDetector detector(photoSettings());
  const std::vector<TagDetection> found = detector.detect(grey);
  ASSERT_EQ(found.size(), expected.size());
  // Several tags share an id here: match each expected tag to an unused detection with its
  // id and the nearest corner set.
  std::vector<bool> used(found.size(), false);
  for (const ExpectedTag& tag : expected) {
    double best = 1e9;
    size_t best_index = found.size();
    for (size_t i = 0; i < found.size(); ++i) {
      if (used[i] || found[i].id != tag.id) continue;
      std::array<Eigen::Vector2d, 4> raw;
      for (int k = 0; k < 4; ++k) raw[k] = toAprilTagPixel(found[i].corners[k]);
      const double error = maxCornerError(raw, tag.corners);
      if (error < best) best = error, best_index = i;
    }
    ASSERT_LT(best_index, found.size()) << "no detection left with id " << tag.id;
    used[best_index] = true;
    EXPECT_LT(best, 0.5) << GetParam() << ": tag " << tag.id << " near ("
                         << tag.corners[0].transpose() << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(NasaSwarmathon, RealPhotos,
                         ::testing::Values("33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                           "34139872896_defdb2f8d9_c"));

// A 200 px tag under a perspective warp, its black square's corners chosen by hand (OpenCV
// convention): the detector's corners must land on them. Reporting AprilTag's raw +0.5
// coordinates would show as a (0.5, 0.5) error on every corner.
TEST(PixelConvention, CornersOfAWarpedTagAreWhereTheyWereDrawn) {
  cv::Mat image(400, 420, CV_8UC1, cv::Scalar(128));
  const synth::Quad quad = {cv::Point2d(103.3, 301.7), cv::Point2d(297.2, 311.4),
                            cv::Point2d(318.6, 95.1), cv::Point2d(96.8, 88.25)};
  synth::Tag36h11Bitmaps bitmaps;
  synth::drawTag(image, bitmaps, 7, quad);
  DetectorSettings settings;  // defaults: tag36h11, full resolution, edge refinement
  TagDetector detector(settings);
  const std::vector<TagDetection> found = detector.detect(image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 7);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(found[0].corners[k].x(), quad[k].x, 0.1) << "corner " << k;
    EXPECT_NEAR(found[0].corners[k].y(), quad[k].y, 0.1) << "corner " << k;
  }
  // AprilTag's centre is H(0, 0), the image of the square's centre: under a homography,
  // where the drawn quad's diagonals cross.
  const cv::Point2d d1 = quad[2] - quad[0], d2 = quad[3] - quad[1], r = quad[1] - quad[0];
  const double t = (r.x * d2.y - r.y * d2.x) / (d1.x * d2.y - d1.y * d2.x);
  const cv::Point2d centre = quad[0] + t * d1;
  EXPECT_NEAR(found[0].centre.x(), centre.x, 0.1);
  EXPECT_NEAR(found[0].centre.y(), centre.y, 0.1);
}

TEST(PixelConvention, ConversionHelpersShiftByHalfAPixel) {
  // AprilTag puts the centre of pixel (0, 0) at (0.5, 0.5); OpenCV at (0, 0).
  EXPECT_EQ(mvpc::localisation::fromAprilTagPixel({0.5, 0.5}), Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(toAprilTagPixel({10.0, 20.0}), Eigen::Vector2d(10.5, 20.5));
}

// Tags of the testbed's size (about 19 px at 160 px/m) at assorted angles and sub-pixel
// positions on a textured, noisy background. No tag exactly on the pixel axes: there
// AprilTag's own corners move by up to 0.11 px when the whole frame is shifted by 4 px (its
// cluster points tie in angle and their order follows the image size), so no window could
// match the full frame to 0.05 px.
cv::Mat severalTags(std::vector<int>& ids) {
  cv::Mat image(720, 1280, CV_8UC1);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(110 + 0.03 * c + 0.02 * r);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 2.0);
  synth::Tag36h11Bitmaps bitmaps;
  ids = {0, 3, 11, 42, 97, 150, 301};
  for (size_t i = 0; i < ids.size(); ++i) {
    const cv::Point2d centre(97.3 + 171.9 * i, 150.6 + 61.7 * i);
    const double size = 19.0 + 3.0 * i, angle = 0.2 + 0.41 * i;
    synth::drawTag(image, bitmaps, ids[i], synth::squareQuad(centre, size, angle));
  }
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(image.at<uint8_t>(r, c) + noise(rng));
  return image;
}

cv::Rect windowAround(const TagDetection& d, int margin) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const Eigen::Vector2d& c : d.corners) {
    x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y());
    x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
  }
  return cv::Rect(cv::Point(int(x0) - margin, int(y0) - margin),
                  cv::Point(int(x1) + margin + 1, int(y1) + margin + 1));
}

TEST(DetectInWindow, SameIdsAndCornersAsFullFrameAtDecimationOne) {
  std::vector<int> ids;
  const cv::Mat image = severalTags(ids);
  TagDetector full(DetectorSettings{});
  const std::vector<TagDetection> reference = full.detect(image);
  ASSERT_EQ(reference.size(), ids.size());
  // A decimating detector must still detect windows at full resolution.
  DetectorSettings decimating;
  decimating.decimation = 2.0;
  TagDetector windowed(decimating);
  for (const TagDetection& ref : reference) {
    // Odd margins: windows off AprilTag's 4 px tile grid.
    for (int margin : {13, 18, 27}) {
      const std::vector<TagDetection> found =
          windowed.detectInWindow(image, windowAround(ref, margin));
      ASSERT_EQ(found.size(), 1u) << "tag " << ref.id << " margin " << margin;
      EXPECT_EQ(found[0].id, ref.id);
      EXPECT_LT(maxCornerError(found[0].corners, ref.corners), 0.05)
          << "tag " << ref.id << " margin " << margin;
      EXPECT_LT((found[0].centre - ref.centre).norm(), 0.05);
    }
  }
  EXPECT_EQ(windowed.settings().decimation, 2.0);
}

TEST(DetectInWindow, WindowClippedToTheImage) {
  std::vector<int> ids;
  const cv::Mat image = severalTags(ids);
  TagDetector detector(DetectorSettings{});
  EXPECT_TRUE(detector.detectInWindow(image, cv::Rect(-50, -50, 40, 40)).empty());
  EXPECT_TRUE(detector.detectInWindow(image, cv::Rect(2000, 100, 40, 40)).empty());
  // The first tag's window reaching past the top-left corner still finds it.
  const std::vector<TagDetection> found =
      detector.detectInWindow(image, cv::Rect(-20, -20, 160, 220));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, ids[0]);
}

TEST(TagDetectorSettings, InvalidSettingsAreRefusedByName) {
  DetectorSettings s;
  s.family = "tag99h99";
  try {
    TagDetector detector(s);
    FAIL() << "unknown family accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tag99h99"), std::string::npos) << e.what();
  }
  s = DetectorSettings{};
  s.decimation = 0.5;
  EXPECT_THROW(TagDetector{s}, std::invalid_argument);
  s = DetectorSettings{};
  s.threads = 0;
  EXPECT_THROW(TagDetector{s}, std::invalid_argument);
  s = DetectorSettings{};
  s.max_hamming = 3;
  EXPECT_THROW(TagDetector{s}, std::invalid_argument);
  TagDetector detector(DetectorSettings{});
  EXPECT_THROW(detector.detect(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
}

TEST(TagDetectorSettings, OtherFamiliesByName) {
  for (const char* family : {"tag25h9", "tag16h5", "tagStandard41h12"}) {
    DetectorSettings s;
    s.family = family;
    TagDetector detector(s);
    EXPECT_EQ(detector.settings().family, family);
  }
}

}  // namespace
