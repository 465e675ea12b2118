// What sim_node publishes of the simulation, each on its cadence in sim time: /clock at
// clock_rate (on sim time only: on wall time the stamps are wall times); every robot's true pose at
// pose_rate on robot_<id>/ground_truth and its tf frame (and, standing in for the localiser with
// ~publish_pose, robot_<id>/pose and the robot_<id>/base_link frame); the synthetic cameras' frames
// at their rates.
#pragma once

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mvpc_testbed/path/planar_pose.h"
#include "mvpc_testbed/run/cadence.h"
#include "mvpc_testbed/scenario/scenario.h"
#include "sim_camera.h"
#include "sim_node_settings.h"

namespace mvpc::ros_adapters {

class SimOutputs {
 public:
  using Poses = std::vector<std::pair<int, path::PlanarPose>>;  // robot id, true pose

  SimOutputs(ros::NodeHandle& nh, const scenario::Scenario& scenario,
             const SimNodeSettings& settings);

  // The sim clock at the start (s; settings.start_time until set), before the first publish.
  void setStartTime(double start_time) { start_time_ = start_time; }

  // Whether anything that shows the robots (true poses, a camera frame) is due at `now`
  // (sim s since the start).
  bool posesDue(double now) const;
  // Publishes what is due at `now`: /clock, and the robots' `poses` at `poses_at` (sim s
  // since the start; taken when posesDue) — `views` says what the cameras see of them.
  // Returns when the next output is due.
  double publish(double now, const Poses& poses, double poses_at,
                 const std::function<std::vector<sim::RobotView>()>& views);

 private:
  struct Robot {
    std::string ground_truth_frame, base_link_frame;
    ros::Publisher ground_truth, pose;
  };
  void publishTruth(const Poses& poses, const ros::Time& stamp);

  double start_time_;  // s: the sim clock at the start (on wall time: the wall clock's)
  bool publish_pose_;
  bool publish_clock_;  // sim time: this node is the clock source
  std::map<int, Robot> robots_;
  std::vector<std::unique_ptr<SimCameraPublisher>> cameras_;
  ros::Publisher clock_;
  tf2_ros::TransformBroadcaster tf_;
  run::Cadence clock_cadence_, truth_cadence_;
  std::vector<run::Cadence> frame_cadences_;  // one per camera
};

}  // namespace mvpc::ros_adapters
