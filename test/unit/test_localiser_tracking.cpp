// Localiser's window tracking on synthetic frames: tags warped with OpenCV onto a grey floor
// at poses projected through a straight-down camera. What is checked is the tracking logic
// (windows vs scan tiles, misses, unknown ids), not the pose accuracy (the renderer tests);
// re-acquisition on rendered frames: test_localiser_reacquisition.
#include "mvpc_testbed/localisation/localiser.h"

#include <gtest/gtest.h>

#include <random>

#include "synthetic_tags.h"

namespace loc = mvpc::localisation;
namespace synth = mvpc::localisation::test;
using mvpc::path::PlanarPose;

namespace {

// 1280x720, 3 m above the arena centre looking straight down, image x along arena x and
// image y along -arena y: f = 480 px gives 160 px/m on the floor, 480 / 2.85 = 168.4 px/m at
// the tags' 0.15 m height, so a 0.12 m tag is about 20 px wide.
loc::CameraModel downwardCamera() {
  loc::CameraIntrinsics intrinsics;
  intrinsics.camera_name = "overhead";
  intrinsics.width = 1280;
  intrinsics.height = 720;
  intrinsics.camera_matrix << 480, 0, 639.5, 0, 480, 359.5, 0, 0, 1;
  intrinsics.distortion = {0, 0, 0, 0, 0};
  loc::CameraExtrinsics extrinsics;
  extrinsics.camera_name = "overhead";
  Eigen::Matrix3d arena_from_optical;
  arena_from_optical << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  extrinsics.arena_from_optical.linear() = arena_from_optical;
  extrinsics.arena_from_optical.translation() = Eigen::Vector3d(2.25, 2.25, 3.0);
  return loc::CameraModel(intrinsics, extrinsics);
}

mvpc::scenario::Scenario robotsWithTags(const std::vector<int>& tag_ids, double size = 0.12) {
  mvpc::scenario::Scenario scenario;
  for (size_t i = 0; i < tag_ids.size(); ++i) {
    mvpc::scenario::Robot robot;
    robot.id = static_cast<int>(i) + 1;
    robot.tag.id = tag_ids[i];
    robot.tag.size = size;
    robot.tag.height = 0.15;
    robot.tag.x = 0.02;  // off base_link, turned: the mount must be undone
    robot.tag.yaw = 0.1;
    scenario.robots.push_back(robot);
  }
  return scenario;
}

struct DrawnTag {
  int tag_id;
  PlanarPose base_link;
  mvpc::scenario::TagMount mount;
};

cv::Mat frame(const loc::CameraModel& camera, const std::vector<DrawnTag>& tags,
              unsigned seed = 1) {
  cv::Mat image(720, 1280, CV_8UC1, cv::Scalar(140));
  static const synth::Tag36h11Bitmaps bitmaps;
  for (const DrawnTag& tag : tags) {
    mvpc::scenario::TagMount mount = tag.mount;
    mount.id = tag.tag_id;
    const std::array<Eigen::Vector3d, 4> corners = loc::tagCorners(mount, tag.base_link);
    synth::Quad quad;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d p = *camera.project(corners[k]);
      quad[k] = cv::Point2d(p.x(), p.y());
    }
    synth::drawTag(image, bitmaps, tag.tag_id, quad);
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.5);
  for (auto it = image.begin<uint8_t>(); it != image.end<uint8_t>(); ++it)
    *it = cv::saturate_cast<uint8_t>(*it + noise(rng));
  return image;
}

// Robot poses at headings off the pixel axes (see test_tag_detector: axis-aligned tags tie).
std::vector<DrawnTag> fiveRobots(const mvpc::scenario::Scenario& scenario) {
  const std::vector<PlanarPose> poses = {
      {0.6, 0.7, 0.35}, {1.9, 3.6, 1.2}, {2.4, 2.2, -0.8}, {3.7, 1.1, 2.6}, {4.0, 3.9, -2.2}};
  std::vector<DrawnTag> tags;
  for (size_t i = 0; i < poses.size(); ++i)
    tags.push_back({scenario.robots[i].tag.id, poses[i], scenario.robots[i].tag});
  return tags;
}

loc::TrackingSettings slowScans() {
  loc::TrackingSettings s;
  s.scan_sweep_frames = 1000;  // after the first frame, tiny tiles (about 25x18 px cores)
  return s;
}

double maxCornerError(const loc::TagDetection& a, const loc::TagDetection& b) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, (a.corners[k] - b.corners[k]).norm());
  return worst;
}

TEST(LocaliserTracking, WindowDetectionsEqualFullFrameDetections) {
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4});
  const loc::CameraModel camera = downwardCamera();
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, slowScans());
  const cv::Mat image = frame(camera, fiveRobots(scenario));
  const loc::LocalisedFrame first = localiser.processFrame(0, image, 0.0);
  EXPECT_TRUE(first.stats.full_scan);
  ASSERT_EQ(first.observations.size(), 5u);
  const loc::LocalisedFrame second = localiser.processFrame(0, image, 1.0 / 60);
  EXPECT_FALSE(second.stats.full_scan);
  EXPECT_EQ(second.stats.windows, 5);
  ASSERT_EQ(second.observations.size(), 5u);

  loc::TagDetector full(loc::DetectorSettings{});
  const std::vector<loc::TagDetection> reference = full.detect(image);
  ASSERT_EQ(reference.size(), 5u);
  for (const loc::RobotObservation& o : second.observations) {
    EXPECT_EQ(o.robot_id, o.detection.id + 1);  // tag ids 0..4 on robots 1..5
    const auto ref =
        std::find_if(reference.begin(), reference.end(),
                     [&](const loc::TagDetection& d) { return d.id == o.detection.id; });
    ASSERT_NE(ref, reference.end());
    EXPECT_LT(maxCornerError(o.detection, *ref), 0.05) << "tag " << o.detection.id;
  }
  // The poses are the drawn ones (about 6 mm per floor pixel: a few mm allowed).
  const std::vector<DrawnTag> drawn = fiveRobots(scenario);
  for (const loc::RobotObservation& o : second.observations) {
    const PlanarPose& truth = drawn[o.robot_id - 1].base_link;
    EXPECT_NEAR(o.pose.base_link.x, truth.x, 0.005) << "robot " << o.robot_id;
    EXPECT_NEAR(o.pose.base_link.y, truth.y, 0.005) << "robot " << o.robot_id;
    EXPECT_NEAR(std::remainder(o.pose.base_link.yaw - truth.yaw, 2 * M_PI), 0.0, 0.02);
    EXPECT_EQ(o.camera, 0);
    EXPECT_DOUBLE_EQ(o.stamp, 1.0 / 60);
  }
}

TEST(LocaliserTracking, TagMovedByAFewPixelsIsFoundInItsWindow) {
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4});
  const loc::CameraModel camera = downwardCamera();
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, slowScans());
  std::vector<DrawnTag> tags = fiveRobots(scenario);
  ASSERT_TRUE(localiser.processFrame(0, frame(camera, tags), 0.0).stats.full_scan);
  // Robot 3 moves 3 cm (about 5 px) and turns 0.05 rad: with no velocity yet (one
  // observation), still inside the window's 10 px margin.
  tags[2].base_link.x += 0.03;
  tags[2].base_link.yaw += 0.05;
  const loc::LocalisedFrame moved = localiser.processFrame(0, frame(camera, tags, 2), 0.1);
  EXPECT_FALSE(moved.stats.full_scan);
  ASSERT_EQ(moved.observations.size(), 5u);
  EXPECT_NEAR(moved.observations[2].pose.base_link.x, tags[2].base_link.x, 0.005);
  EXPECT_NEAR(moved.observations[2].pose.base_link.yaw, tags[2].base_link.yaw, 0.02);
  EXPECT_TRUE(moved.stats.lost.empty());
}

TEST(LocaliserTracking, ConstantVelocityPredictionKeepsAFastTagInItsWindow) {
  const auto scenario = robotsWithTags({7});
  const loc::CameraModel camera = downwardCamera();
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, slowScans());
  // 0.15 m per frame at the tag plane is about 25 px: more than the 10 px margin, so a
  // window at the last position misses, one at the extrapolated position does not.
  const auto at = [&](int k) {
    return std::vector<DrawnTag>{{7, {1.0 + 0.15 * k, 2.0, 0.4}, scenario.robots[0].tag}};
  };
  EXPECT_TRUE(localiser.processFrame(0, frame(camera, at(0)), 0.0).stats.full_scan);
  // One observation only: no velocity yet, the window misses; widened by max_speed (2 m/s)
  // times 0.1 s, about 34 px, it finds the tag (the scan's tiles are tiny).
  const loc::LocalisedFrame second = localiser.processFrame(0, frame(camera, at(1)), 0.1);
  EXPECT_EQ(second.stats.windows, 2);
  ASSERT_EQ(second.observations.size(), 1u);
  EXPECT_NEAR(second.observations[0].pose.base_link.x, 1.15, 0.005);
  EXPECT_TRUE(second.stats.lost.empty());
  EXPECT_TRUE(second.stats.found.empty());  // tracked before: not a new find
  for (int k = 2; k < 6; ++k) {
    const loc::LocalisedFrame f = localiser.processFrame(0, frame(camera, at(k)), 0.1 * k);
    EXPECT_EQ(f.stats.windows, 1) << "frame " << k;  // its window found it
    ASSERT_EQ(f.observations.size(), 1u);
    EXPECT_NEAR(f.observations[0].pose.base_link.x, 1.0 + 0.15 * k, 0.005);
  }
}

// A tag that leaves its window is reported lost in that very frame unless the frame's own
// tiles see it; it is never given its old pose, and the sweep finds it again within
// scan_sweep_frames frames wherever it went.
TEST(LocaliserTracking, MissedTagIsLostAtOnceAndFoundAgainBySweep) {
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4});
  const loc::CameraModel camera = downwardCamera();
  loc::TrackingSettings settings;
  settings.scan_sweep_frames = 6;
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, settings);
  std::vector<DrawnTag> tags = fiveRobots(scenario);
  localiser.processFrame(0, frame(camera, tags), 0.0);
  // Robot 4 (tag 3) leaves the picture; robot 2 (tag 1) jumps 1 m, far out of its window.
  tags.erase(tags.begin() + 3);
  tags[1].base_link.x += 1.0;
  const loc::LocalisedFrame missed = localiser.processFrame(0, frame(camera, tags), 0.1);
  EXPECT_FALSE(missed.stats.full_scan);
  EXPECT_EQ(missed.stats.scan_tiles, 2);
  const auto robot2 = [](const loc::LocalisedFrame& f) {
    return std::find_if(f.observations.begin(), f.observations.end(),
                        [](const loc::RobotObservation& o) { return o.robot_id == 2; });
  };
  bool found_again = robot2(missed) != missed.observations.end();
  EXPECT_EQ(missed.stats.lost, found_again ? std::vector<int>{3} : (std::vector<int>{1, 3}));
  for (int k = 2; k <= 6 && !found_again; ++k) {
    const loc::LocalisedFrame f = localiser.processFrame(0, frame(camera, tags, k), 0.1 * k);
    EXPECT_FALSE(f.stats.full_scan);
    EXPECT_TRUE(f.stats.lost.empty());
    found_again = robot2(f) != f.observations.end();
    if (found_again) {
      EXPECT_EQ(f.stats.found, std::vector<int>{1});
      EXPECT_NEAR(robot2(f)->pose.base_link.x, tags[1].base_link.x, 0.005);
    } else {
      EXPECT_EQ(f.observations.size(), 3u);  // never the old pose
    }
  }
  EXPECT_TRUE(found_again) << "not found again within 6 frames";
  EXPECT_EQ(localiser.trackedTags(0), (std::vector<int>{0, 1, 2, 4}));
}

TEST(LocaliserTracking, UnknownTagIdIsReportedNotUsed) {
  const auto scenario = robotsWithTags({0, 1});
  const loc::CameraModel camera = downwardCamera();
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, slowScans());
  std::vector<DrawnTag> tags = fiveRobots(robotsWithTags({0, 1, 2, 3, 4}));
  tags.resize(3);
  tags[2].tag_id = 99;
  const loc::LocalisedFrame f = localiser.processFrame(0, frame(camera, tags), 0.0);
  EXPECT_TRUE(f.stats.full_scan);
  EXPECT_EQ(f.stats.unknown, std::vector<int>{99});
  ASSERT_EQ(f.observations.size(), 2u);
  EXPECT_EQ(f.observations[0].robot_id, 1);
  EXPECT_EQ(f.observations[1].robot_id, 2);
}

TEST(LocaliserTracking, ScanSweepsTilesAndStartsAgainWhenTimeGoesBack) {
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4});
  const loc::CameraModel camera = downwardCamera();
  loc::TrackingSettings settings;
  settings.scan_sweep_frames = 3;
  settings.threads = 2;
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, settings);
  const cv::Mat image = frame(camera, fiveRobots(scenario));
  const loc::LocalisedFrame first = localiser.processFrame(0, image, 10.0);
  EXPECT_TRUE(first.stats.full_scan);
  EXPECT_EQ(first.stats.scan_tiles, 6);  // 3 frames x 2 threads
  EXPECT_EQ(first.stats.found, (std::vector<int>{0, 1, 2, 3, 4}));
  for (double t : {10.5, 10.6, 10.7}) {
    const loc::LocalisedFrame f = localiser.processFrame(0, image, t);
    EXPECT_FALSE(f.stats.full_scan);
    EXPECT_EQ(f.stats.scan_tiles, 2);
    EXPECT_EQ(f.stats.windows, 5);  // the tiles' finds are tracked already: no refinement
    EXPECT_TRUE(f.stats.found.empty());
    EXPECT_EQ(f.observations.size(), 5u);
  }
  // A replay restarting: the stamp goes back, the tracks are dropped, every tile is scanned.
  const loc::LocalisedFrame restarted = localiser.processFrame(0, image, 3.0);
  EXPECT_TRUE(restarted.stats.full_scan);
  EXPECT_EQ(restarted.stats.windows, 5);  // no tracks: the 5 are the scan's refinements
  EXPECT_EQ(restarted.stats.found, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(LocaliserTracking, DecimatedAcquisitionStillGivesFullResolutionCorners) {
  // 0.2 m tags (about 34 px): decimation 2 loses some 20 px ones.
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4}, 0.2);
  const loc::CameraModel camera = downwardCamera();
  loc::DetectorSettings decimated;
  decimated.decimation = 2.0;
  loc::Localiser localiser(scenario, {camera}, decimated, slowScans());
  const cv::Mat image = frame(camera, fiveRobots(scenario));
  const loc::LocalisedFrame f = localiser.processFrame(0, image, 0.0);
  EXPECT_TRUE(f.stats.full_scan);
  ASSERT_EQ(f.observations.size(), 5u);
  loc::TagDetector full(loc::DetectorSettings{});
  const std::vector<loc::TagDetection> reference = full.detect(image);
  for (const loc::RobotObservation& o : f.observations) {
    const auto ref =
        std::find_if(reference.begin(), reference.end(),
                     [&](const loc::TagDetection& d) { return d.id == o.detection.id; });
    ASSERT_NE(ref, reference.end());
    EXPECT_LT(maxCornerError(o.detection, *ref), 0.05) << "tag " << o.detection.id;
  }
}

TEST(LocaliserTracking, BadInputIsRefused) {
  const loc::CameraModel camera = downwardCamera();
  EXPECT_THROW(loc::Localiser(robotsWithTags({5, 5}), {camera}, loc::DetectorSettings{},
                              loc::TrackingSettings{}),
               std::invalid_argument);
  loc::TrackingSettings no_threads;
  no_threads.threads = 0;
  EXPECT_THROW(loc::Localiser(robotsWithTags({1}), {camera}, loc::DetectorSettings{}, no_threads),
               std::invalid_argument);
  loc::TrackingSettings no_sweep;
  no_sweep.scan_sweep_frames = 0;
  EXPECT_THROW(loc::Localiser(robotsWithTags({1}), {camera}, loc::DetectorSettings{}, no_sweep),
               std::invalid_argument);
  loc::Localiser localiser(robotsWithTags({1}), {camera}, loc::DetectorSettings{},
                           loc::TrackingSettings{});
  EXPECT_THROW(localiser.processFrame(1, cv::Mat(720, 1280, CV_8UC1), 0.0), std::out_of_range);
  EXPECT_THROW(localiser.processFrame(0, cv::Mat(480, 640, CV_8UC1), 0.0), std::invalid_argument);
  EXPECT_THROW(localiser.processFrame(0, cv::Mat(720, 1280, CV_8UC3), 0.0), std::invalid_argument);
}

}  // namespace

// Live tuning: a sweep of 6 frames, 2 tiles a frame; new settings sweep in one frame, so
// the next frame scans every tile, and the tracks were kept (their windows still run).
TEST(LocaliserTracking, NewSettingsApplyFromTheNextFrameAndKeepTheTracks) {
  const auto scenario = robotsWithTags({0, 1, 2, 3, 4});
  const loc::CameraModel camera = downwardCamera();
  loc::TrackingSettings tracking;
  tracking.scan_sweep_frames = 6;
  loc::Localiser localiser(scenario, {camera}, loc::DetectorSettings{}, tracking);
  const cv::Mat image = frame(camera, fiveRobots(scenario));
  EXPECT_TRUE(localiser.processFrame(0, image, 10.0).stats.full_scan);
  EXPECT_FALSE(localiser.processFrame(0, image, 10.5).stats.full_scan);
  tracking.scan_sweep_frames = 1;
  loc::DetectorSettings detector;
  detector.blur = 0.8;
  localiser.setSettings(detector, tracking);
  EXPECT_EQ(localiser.detectorSettings().blur, 0.8);
  EXPECT_EQ(localiser.trackingSettings().scan_sweep_frames, 1);
  const loc::LocalisedFrame swept = localiser.processFrame(0, image, 10.6);
  EXPECT_TRUE(swept.stats.full_scan);
  EXPECT_EQ(swept.stats.scan_tiles, 2);
  EXPECT_EQ(swept.stats.windows, 5);
  EXPECT_TRUE(swept.stats.found.empty());  // tracked across the change
  EXPECT_EQ(swept.observations.size(), 5u);
  // Bad settings are refused and change nothing.
  tracking.threads = 0;
  EXPECT_THROW(localiser.setSettings(detector, tracking), std::invalid_argument);
  EXPECT_EQ(localiser.trackingSettings().scan_sweep_frames, 1);
}
