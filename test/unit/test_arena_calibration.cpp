// Arena calibration: reference-tag corners projected with cv::projectPoints (not the
// localiser's CameraModel) from a known, tilted camera pose give that pose back; the mean
// over several images is used; too few tags, a badly reprojecting tag and a duplicate id
// are refused with a reason naming them.
#include <gtest/gtest.h>

#include <Eigen/Core>  // before OpenCV's Eigen bridge, which needs it
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "mvpc_testbed/localisation/arena_calibration.h"
#include "mvpc_testbed/localisation/floor_pose.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::localisation;

namespace {
const std::string kSource = MVPC_SOURCE_DIR;

// A camera near the arena centre, 3.1 m up, looking down but tilted and turned:
// arena <- optical = Rz(0.06) Ry(-0.03) Rx(pi + 0.02), centre (2.2, 2.3, 3.1).
Eigen::Isometry3d truePose() {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.linear() = (Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(M_PI + 0.02, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  a.translation() = Eigen::Vector3d(2.2, 2.3, 3.1);
  return a;
}

struct Fixture {
  CameraIntrinsics intrinsics = loadIntrinsics(kSource + "/calibration/overhead_intrinsics.yaml");
  ArenaTags tags = loadArenaTags(kSource + "/calibration/arena_tags.yaml");
};

// The detection of reference tag `t` by the true camera: its corners written out by hand
// (tag frame corners (-h, -h), (h, -h), (h, h), (-h, h) in TagDetection order, turned by
// yaw and moved to (x, y, height)), projected by OpenCV.
TagDetection project(const Fixture& f, const mvpc::scenario::TagMount& t) {
  const Eigen::Isometry3d optical_from_arena = truePose().inverse();
  cv::Mat R, rvec, K;
  cv::eigen2cv(Eigen::Matrix3d(optical_from_arena.linear()), R);
  cv::Rodrigues(R, rvec);
  const Eigen::Vector3d t_oa = optical_from_arena.translation();
  const cv::Vec3d tvec(t_oa.x(), t_oa.y(), t_oa.z());
  cv::eigen2cv(f.intrinsics.camera_matrix, K);
  const double h = t.size / 2.0, c = std::cos(t.yaw), s = std::sin(t.yaw);
  const double local[4][2] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::vector<cv::Point3d> object;
  for (const auto& l : local) {
    object.emplace_back(t.x + c * l[0] - s * l[1], t.y + s * l[0] + c * l[1], t.height);
  }
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(object, rvec, tvec, K, f.intrinsics.distortion, pixels);
  TagDetection d;
  d.id = t.id;
  for (int i = 0; i < 4; ++i) d.corners[i] = Eigen::Vector2d(pixels[i].x, pixels[i].y);
  return d;
}

std::vector<TagDetection> allTags(const Fixture& f) {
  std::vector<TagDetection> image;
  for (const auto& t : f.tags.tags) image.push_back(project(f, t));
  return image;
}

double rotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}
}  // namespace

TEST(ArenaCalibration, ShippedReferenceTags) {
  const Fixture f;
  EXPECT_EQ(f.tags.family, "tag36h11");
  ASSERT_EQ(f.tags.tags.size(), 8u);
  EXPECT_EQ(f.tags.tags.front().id, 100);
  EXPECT_DOUBLE_EQ(f.tags.tags.front().size, 0.12);
  ASSERT_TRUE(f.tags.find(107));
  EXPECT_DOUBLE_EQ(f.tags.find(107)->yaw, 0.5);
  EXPECT_FALSE(f.tags.find(3));
  // No reference tag is a robot's tag.
  const auto five = mvpc::scenario::loadScenario(kSource + "/config/scenarios/five_robots.yaml");
  for (const auto& r : five.robots) EXPECT_FALSE(f.tags.find(r.tag.id)) << r.tag.id;
  // All of them in the view of the tilted test camera and of the shipped overhead camera.
  const auto inside = [](const Eigen::Vector2d& c) {
    return c.x() > 0 && c.x() < 1279 && c.y() > 0 && c.y() < 719;
  };
  for (const TagDetection& d : allTags(f)) {
    for (const Eigen::Vector2d& c : d.corners) EXPECT_TRUE(inside(c)) << d.id;
  }
  const CameraModel overhead(f.intrinsics,
                             loadExtrinsics(kSource + "/calibration/overhead_extrinsics.yaml"));
  for (const auto& t : f.tags.tags) {
    for (const Eigen::Vector3d& c : tagCorners(t)) {
      EXPECT_TRUE(inside(*overhead.project(c))) << t.id;
    }
  }
}

TEST(ArenaCalibration, RecoversAKnownPoseExactly) {
  const Fixture f;
  const ArenaCalibration c = calibrateArena({allTags(f)}, f.tags, f.intrinsics);
  ASSERT_TRUE(c.accepted) << c.reason;
  EXPECT_TRUE(c.reason.empty());
  EXPECT_EQ(c.extrinsics.camera_name, "overhead");
  const Eigen::Isometry3d& solved = c.extrinsics.arena_from_optical;
  EXPECT_LT((solved.translation() - truePose().translation()).norm(), 1e-6);
  EXPECT_LT(rotationError(solved, truePose()), 1e-6);
  EXPECT_LT(c.extrinsics.reprojection_rms_px, 1e-6);
  ASSERT_EQ(c.tags.size(), 8u);
  for (const TagReprojection& t : c.tags) {
    EXPECT_LT(t.rms_px, 1e-6) << t.id;
    EXPECT_EQ(t.images, 1);
  }
  EXPECT_TRUE(c.unknown_ids.empty());
}

TEST(ArenaCalibration, UsesTheMeanOverImages) {
  const Fixture f;
  // Image A: every corner off by +delta, image B by -delta (delta differs per corner): the
  // mean is exact. Tag 107 only in A (unshifted); a robot's tag 3 in B is ignored.
  std::vector<TagDetection> a = allTags(f), b = allTags(f);
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].id == 107) continue;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d delta(0.3 * std::cos(k + i), -0.4 * std::sin(2.0 * k + i));
      a[k].corners[i] += delta;
      b[k].corners[i] -= delta;
    }
  }
  b.erase(std::remove_if(b.begin(), b.end(), [](const TagDetection& d) { return d.id == 107; }),
          b.end());
  TagDetection robot;
  robot.id = 3;
  b.push_back(robot);
  const ArenaCalibration c = calibrateArena({a, b}, f.tags, f.intrinsics);
  ASSERT_TRUE(c.accepted) << c.reason;
  EXPECT_LT((c.extrinsics.arena_from_optical.translation() - truePose().translation()).norm(),
            1e-6);
  EXPECT_LT(rotationError(c.extrinsics.arena_from_optical, truePose()), 1e-6);
  for (const TagReprojection& t : c.tags) EXPECT_EQ(t.images, t.id == 107 ? 1 : 2) << t.id;
  EXPECT_EQ(c.unknown_ids, std::vector<int>{3});

  // One image alone (A) carries its offsets: still accepted, but no longer exact.
  const ArenaCalibration one = calibrateArena({a}, f.tags, f.intrinsics);
  ASSERT_TRUE(one.accepted) << one.reason;
  EXPECT_GT(one.extrinsics.reprojection_rms_px, 0.05);
}

TEST(ArenaCalibration, RefusesTooFewTags) {
  const Fixture f;
  const ArenaCalibration one =
      calibrateArena({{project(f, *f.tags.find(103))}}, f.tags, f.intrinsics);
  EXPECT_FALSE(one.accepted);
  EXPECT_EQ(one.reason, "needs at least 2 reference tags, saw 1: ids [103]");
  const ArenaCalibration none = calibrateArena({{}}, f.tags, f.intrinsics);
  EXPECT_FALSE(none.accepted);
  EXPECT_EQ(none.reason, "needs at least 2 reference tags, saw 0: ids []");
  // With a stricter minimum, two are too few.
  ArenaCalibrationSettings strict;
  strict.min_tags = 3;
  const ArenaCalibration two =
      calibrateArena({{project(f, *f.tags.find(100)), project(f, *f.tags.find(102))}}, f.tags,
                     f.intrinsics, strict);
  EXPECT_FALSE(two.accepted);
  EXPECT_EQ(two.reason, "needs at least 3 reference tags, saw 2: ids [100, 102]");
}

TEST(ArenaCalibration, RefusesALargeReprojectionError) {
  const Fixture f;
  std::vector<TagDetection> image = allTags(f);
  for (TagDetection& d : image) {
    if (d.id == 105) {
      for (Eigen::Vector2d& c : d.corners) c.x() += 3.0;  // a tag moved by ~2 cm
    }
  }
  const ArenaCalibration c = calibrateArena({image}, f.tags, f.intrinsics);
  EXPECT_FALSE(c.accepted);
  EXPECT_NE(c.reason.find("reference tag 105 reprojects with RMS"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("more than max_rms_px = 1"), std::string::npos) << c.reason;
  ASSERT_EQ(c.tags.size(), 8u);  // the per-tag errors are still reported
  for (const TagReprojection& t : c.tags) {
    if (t.id == 105) {
      EXPECT_GT(t.rms_px, 1.0);
    } else {
      EXPECT_LT(t.rms_px, 1.0) << t.id;
    }
  }
  ArenaCalibrationSettings lenient;
  lenient.max_rms_px = 20.0;
  EXPECT_TRUE(calibrateArena({image}, f.tags, f.intrinsics, lenient).accepted);
}

TEST(ArenaCalibration, RefusesADuplicateIdAndBadSettings) {
  const Fixture f;
  std::vector<TagDetection> image = allTags(f);
  image.push_back(image[2]);
  const ArenaCalibration c = calibrateArena({image}, f.tags, f.intrinsics);
  EXPECT_FALSE(c.accepted);
  EXPECT_EQ(c.reason, "reference tag 102 detected twice in image 0");
  ArenaCalibrationSettings bad;
  bad.min_tags = 1;
  EXPECT_THROW(calibrateArena({allTags(f)}, f.tags, f.intrinsics, bad), std::invalid_argument);
  bad = ArenaCalibrationSettings();
  bad.max_rms_px = 0.0;
  EXPECT_THROW(calibrateArena({allTags(f)}, f.tags, f.intrinsics, bad), std::invalid_argument);
}
