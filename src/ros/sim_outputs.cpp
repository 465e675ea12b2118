#include "sim_outputs.h"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>

#include <algorithm>

#include "pose_conversions.h"

namespace mvpc::ros_adapters {
namespace {

geometry_msgs::TransformStamped toTransform(const geometry_msgs::PoseStamped& pose,
                                            const std::string& child) {
  geometry_msgs::TransformStamped transform;
  transform.header = pose.header;
  transform.child_frame_id = child;
  transform.transform.translation.x = pose.pose.position.x;
  transform.transform.translation.y = pose.pose.position.y;
  transform.transform.translation.z = pose.pose.position.z;
  transform.transform.rotation = pose.pose.orientation;
  return transform;
}

}  // namespace

SimOutputs::SimOutputs(ros::NodeHandle& nh, const scenario::Scenario& scenario,
                       const SimNodeSettings& settings)
    : start_time_(settings.start_time),
      publish_pose_(settings.publish_pose),
      publish_clock_(settings.clock == run::RunClock::kSimTime),
      clock_cadence_(1.0 / settings.clock_rate),
      truth_cadence_(1.0 / settings.pose_rate) {
  for (const scenario::Robot& r : scenario.robots) {
    const std::string prefix = "robot_" + std::to_string(r.id);
    Robot& robot = robots_[r.id];
    robot.ground_truth_frame = prefix + "/ground_truth";
    robot.base_link_frame = prefix + "/base_link";
    robot.ground_truth = nh.advertise<geometry_msgs::PoseStamped>(prefix + "/ground_truth", 10);
    if (publish_pose_) robot.pose = nh.advertise<geometry_msgs::PoseStamped>(prefix + "/pose", 10);
  }
  for (const localisation::CameraConfig& camera : settings.cameras) {
    cameras_.push_back(
        std::make_unique<SimCameraPublisher>(nh, camera, settings.render, scenario.arena));
    frame_cadences_.emplace_back(cameras_.back()->period());
  }
  if (publish_clock_) clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
}

bool SimOutputs::posesDue(double now) const {
  return truth_cadence_.due(now) ||
         std::any_of(frame_cadences_.begin(), frame_cadences_.end(),
                     [now](const run::Cadence& frame) { return frame.due(now); });
}

double SimOutputs::publish(double now, const Poses& poses, double poses_at,
                           const std::function<std::vector<sim::RobotView>()>& views) {
  const ros::Time poses_stamp(start_time_ + poses_at);
  std::vector<sim::RobotView> seen;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    if (!frame_cadences_[c].due(now)) continue;
    if (seen.empty()) seen = views();
    cameras_[c]->submit(seen, poses_stamp);
    frame_cadences_[c].served(now);
  }
  if (publish_clock_ && clock_cadence_.due(now)) {
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(start_time_ + now);
    clock_.publish(clock);
    clock_cadence_.served(now);
  }
  if (truth_cadence_.due(now)) {
    publishTruth(poses, poses_stamp);
    truth_cadence_.served(now);
  }
  double next = publish_clock_ ? std::min(clock_cadence_.next(), truth_cadence_.next())
                               : truth_cadence_.next();
  for (const run::Cadence& frame : frame_cadences_) next = std::min(next, frame.next());
  return next;
}

void SimOutputs::publishTruth(const Poses& poses, const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> transforms;
  for (const auto& [id, pose] : poses) {
    const Robot& robot = robots_.at(id);
    const geometry_msgs::PoseStamped msg = toPoseMsg(pose, stamp);
    robot.ground_truth.publish(msg);
    transforms.push_back(toTransform(msg, robot.ground_truth_frame));
    if (publish_pose_) {
      robot.pose.publish(msg);
      transforms.push_back(toTransform(msg, robot.base_link_frame));
    }
  }
  tf_.sendTransform(transforms);
}

}  // namespace mvpc::ros_adapters
