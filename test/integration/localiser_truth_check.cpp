// rostest checker of the localiser on the simulator's synthetic camera
// (camera_localiser_nodelets.test: both as nodelets in one manager). It drives every robot
// on a slow arc (cmd_vel ~speed, ~turn_rate) and, over ~seconds of sim time, compares each
// robot_<id>/pose with the robot's ground truth at the pose's stamp (interpolated between
// the simulator's truth samples):
//   - every pose carries the stamp of a camera frame (camera_info, same stamps as image_raw);
//   - every robot is localised in at least ~min_share of the frames;
//   - per robot, position RMS <= ~max_position_rms and every error <= ~max_position_error,
//     heading RMS <= ~max_heading_rms and every error <= ~max_heading_error;
//   - every robot moved (the comparison is of moving robots, not of a still picture).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <sensor_msgs/CameraInfo.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "mvpc_testbed/eval/measured_run.h"
#include "node_params.h"
#include "pose_conversions.h"
#include "spin_until.h"

using namespace mvpc;

namespace {

// A robot's true pose over time: position, and heading as a unit vector (both linearly
// interpolated, so the heading turns the short way between samples).
struct TruthTrack {
  eval::PositionTrack position, heading;
  void add(double t, const path::PlanarPose& p) {
    position.add(t, {p.x, p.y});
    heading.add(t, {std::cos(p.yaw), std::sin(p.yaw)});
  }
};

struct Measured {
  double t;
  path::PlanarPose pose;
};

TEST(LocaliserTruth, EveryRobotsPoseMatchesItsTruthAtTheFramesStamp) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const std::string camera = pnh.param<std::string>("camera", "overhead");
  const double seconds = pnh.param("seconds", 8.0);
  const double speed = pnh.param("speed", 0.05), turn_rate = pnh.param("turn_rate", 0.25);
  const double min_share = pnh.param("min_share", 0.8);
  const double max_position_rms = pnh.param("max_position_rms", 0.002);
  const double max_position_error = pnh.param("max_position_error", 0.005);
  const double max_heading_rms = pnh.param("max_heading_rms", 0.5 * M_PI / 180.0);
  const double max_heading_error = pnh.param("max_heading_error", 1.5 * M_PI / 180.0);

  std::map<int, TruthTrack> truth;
  std::map<int, std::vector<Measured>> measured;
  std::set<double> frames;
  double from = -1.0, until = -1.0;  // the window compared, sim s
  const auto inWindow = [&](double t) { return from > 0.0 && t >= from && t <= until; };
  std::vector<ros::Subscriber> subs;
  std::map<int, ros::Publisher> commands;
  for (const scenario::Robot& r : sc.robots) {
    const std::string ns = "/robot_" + std::to_string(r.id) + "/";
    const auto read = [](const geometry_msgs::PoseStamped& m) {
      path::PlanarPose p;
      std::string error;
      EXPECT_TRUE(ros_adapters::fromPoseMsg(m, &p, &error)) << error;
      return p;
    };
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "ground_truth", 100, [&, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          truth[id].add(m->header.stamp.toSec(), read(*m));
        }));
    subs.push_back(nh.subscribe<geometry_msgs::PoseStamped>(
        ns + "pose", 100, [&, id = r.id](const geometry_msgs::PoseStampedConstPtr& m) {
          if (inWindow(m->header.stamp.toSec()))
            measured[id].push_back({m->header.stamp.toSec(), read(*m)});
        }));
    commands[r.id] = nh.advertise<geometry_msgs::Twist>(ns + "cmd_vel", 1);
  }
  subs.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
      "/" + camera + "/camera_info", 100, [&](const sensor_msgs::CameraInfoConstPtr& m) {
        if (inWindow(m->header.stamp.toSec())) frames.insert(m->header.stamp.toSec());
      }));
  // Well inside the sim's cmd_timeout (0.5 s), in wall time (sim time may stall under load).
  const ros::WallTimer drive = nh.createWallTimer(ros::WallDuration(0.1), [&](const auto&) {
    geometry_msgs::Twist twist;
    twist.linear.x = speed;
    twist.angular.z = turn_rate;
    for (const auto& [id, pub] : commands) pub.publish(twist);
  });

  ASSERT_TRUE(spinUntil(
      [&] { return !ros::Time::now().isZero() && truth.size() == sc.robots.size(); }, 30.0))
      << "no clock or no ground truth from the simulator";
  from = ros::Time::now().toSec() + 1.0;  // once the robots are under way
  until = from + seconds;
  ASSERT_TRUE(spinUntil([&] { return ros::Time::now().toSec() > until + 0.5; }, 60.0 + seconds))
      << "sim time did not reach the end of the window";

  ASSERT_GT(frames.size(), 0u) << "no camera frame in the window";
  std::printf(
      "\n%zu frames in %.1f s of sim time\nrobot  poses  pos RMS  pos max  hdg RMS  hdg max "
      "(mm, deg)\n",
      frames.size(), seconds);
  for (const scenario::Robot& r : sc.robots) {
    const std::vector<Measured>& poses = measured[r.id];
    const TruthTrack& track = truth.at(r.id);
    EXPECT_GE(static_cast<double>(poses.size()), min_share * frames.size()) << "robot " << r.id;
    EXPECT_GT((track.position.at(until) - track.position.at(from)).norm(), 0.5 * speed * seconds)
        << "robot " << r.id << " did not move";
    double position_sq = 0.0, position_max = 0.0, heading_sq = 0.0, heading_max = 0.0;
    for (const Measured& m : poses) {
      EXPECT_TRUE(frames.count(m.t))
          << "robot " << r.id << ": pose at " << m.t << " s is not stamped with a frame's stamp";
      const double position = (Eigen::Vector2d(m.pose.x, m.pose.y) - track.position.at(m.t)).norm();
      const Eigen::Vector2d h = track.heading.at(m.t);
      const double heading =
          std::abs(std::remainder(m.pose.yaw - std::atan2(h.y(), h.x()), 2 * M_PI));
      position_sq += position * position;
      heading_sq += heading * heading;
      position_max = std::max(position_max, position);
      heading_max = std::max(heading_max, heading);
    }
    const double n = std::max<size_t>(1, poses.size());
    const double position_rms = std::sqrt(position_sq / n), heading_rms = std::sqrt(heading_sq / n);
    std::printf("%5d  %5zu  %7.2f  %7.2f  %7.3f  %7.3f\n", r.id, poses.size(), 1e3 * position_rms,
                1e3 * position_max, heading_rms * 180 / M_PI, heading_max * 180 / M_PI);
    EXPECT_LE(position_rms, max_position_rms) << "robot " << r.id;
    EXPECT_LE(position_max, max_position_error) << "robot " << r.id;
    EXPECT_LE(heading_rms, max_heading_rms) << "robot " << r.id;
    EXPECT_LE(heading_max, max_heading_error) << "robot " << r.id;
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "localiser_truth_check");
  return RUN_ALL_TESTS();
}
