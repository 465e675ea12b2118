// sim_node's synthetic overhead cameras: each renders the robots at their true poses at
// the camera's frame rate (sim time) and publishes <camera>/image_raw (mono8) and
// <camera>/camera_info, stamped with the instant of the poses it shows. Rendering runs on
// its own thread; when it is slower than the camera, frames are dropped, never queued.
// Fault injection: while <camera>/sim/frames_dropped (std_msgs/Bool, latched by the test)
// is true, no frame is published, as when a camera or its link fails.
#pragma once

#include <ros/ros.h>
#include <std_msgs/Bool.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace mvpc::ros_adapters {

// `~camera_render`: RenderSettings fields (blur_sigma, noise_sigma, supersampling,
// body_radius, distort). Throws ParameterError naming the field.
sim::RenderSettings loadRenderSettings(const ros::NodeHandle& nh);
inline const std::vector<std::string> kRenderParams = {
    "camera_render/blur_sigma", "camera_render/noise_sigma", "camera_render/supersampling",
    "camera_render/body_radius", "camera_render/distort"};

class SimCameraPublisher {
 public:
  SimCameraPublisher(ros::NodeHandle& nh, const localisation::CameraConfig& settings,
                     const sim::RenderSettings& render, const scenario::Arena& arena);
  ~SimCameraPublisher();
  double period() const { return 1.0 / settings_.rate; }
  const std::string& name() const { return settings_.name; }
  // Hands the robots' poses at `stamp` to the render thread, replacing a snapshot not yet
  // rendered.
  void submit(std::vector<sim::RobotView> robots, const ros::Time& stamp);

 private:
  struct Snapshot {
    std::vector<sim::RobotView> robots;
    ros::Time stamp;
  };
  void run();

  localisation::CameraConfig settings_;
  std::unique_ptr<sim::OverheadCameraRenderer> renderer_;
  ros::Publisher image_pub_, info_pub_;
  std::atomic<bool> frames_dropped_{false};
  ros::Subscriber frames_dropped_sub_;  // after the flag it sets: unsubscribed first
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Snapshot> pending_;
  std::atomic<bool> stopping_{false};
  unsigned frames_ = 0;
  long dropped_ = 0;
  std::thread thread_;
};

}  // namespace mvpc::ros_adapters
