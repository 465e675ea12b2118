#include "sim_camera.h"

#include <cv_bridge/cv_bridge.h>

#include "camera_conversions.h"
#include "node_params.h"

namespace mvpc::ros_adapters {

sim::RenderSettings loadRenderSettings(const ros::NodeHandle& nh) {
  sim::RenderSettings r;
  const ros::NodeHandle render(nh, "camera_render");
  r.blur_sigma = loadBoundedParam(render, "blur_sigma", r.blur_sigma, 0.0, 10.0);
  r.noise_sigma = loadBoundedParam(render, "noise_sigma", r.noise_sigma, 0.0, 50.0);
  r.supersampling =
      static_cast<int>(loadBoundedParam(render, "supersampling", r.supersampling, 1, 16));
  r.body_radius = loadBoundedParam(render, "body_radius", r.body_radius, 0.0, 1.0);
  r.distort = render.param("distort", r.distort);
  return r;
}

SimCameraPublisher::SimCameraPublisher(ros::NodeHandle& nh,
                                       const localisation::CameraConfig& settings,
                                       const sim::RenderSettings& render,
                                       const scenario::Arena& arena)
    : settings_(settings) {
  const localisation::CameraModel camera = localisation::loadCameraModels({settings}).front();
  const localisation::CameraIntrinsics& intrinsics = camera.intrinsics();
  renderer_ =
      std::make_unique<sim::OverheadCameraRenderer>(intrinsics, camera.extrinsics(), render, arena);
  const std::string ns = "/" + settings.name + "/";
  image_pub_ = nh.advertise<sensor_msgs::Image>(ns + "image_raw", 2);
  info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(ns + "camera_info", 2);
  frames_dropped_sub_ = nh.subscribe<std_msgs::Bool>(
      ns + "sim/frames_dropped", 1, [this](const std_msgs::Bool::ConstPtr& msg) {
        if (msg->data == frames_dropped_) return;
        frames_dropped_ = msg->data;
        ROS_WARN("sim_node: camera %s: frames %s", settings_.name.c_str(),
                 msg->data ? "dropped (fault injected)" : "published again");
      });
  thread_ = std::thread([this] { run(); });
  ROS_INFO("sim_node: camera %s %dx%d at %.1f Hz (sim) from %s and %s", settings.name.c_str(),
           intrinsics.width, intrinsics.height, settings.rate, settings.intrinsics_file.c_str(),
           settings.extrinsics_file.c_str());
}

SimCameraPublisher::~SimCameraPublisher() {
  stopping_ = true;
  wake_.notify_all();
  thread_.join();
}

void SimCameraPublisher::submit(std::vector<sim::RobotView> robots, const ros::Time& stamp) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) ++dropped_;
    pending_ = Snapshot{std::move(robots), stamp};
  }
  wake_.notify_one();
}

void SimCameraPublisher::run() {
  // Per-tag OpenCV calls are too small for OpenCV's worker threads, which only contend
  // with the rest of the loop for the cores (measured: 50 robots 37 ms vs 95-170 ms).
  cv::setNumThreads(1);
  while (!stopping_) {
    Snapshot shot;
    long dropped = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
      if (stopping_) return;
      shot = std::move(*pending_);
      pending_.reset();
      dropped = dropped_;
    }
    if (frames_dropped_) continue;
    const cv::Mat frame = renderer_->render(shot.robots, ++frames_);
    std_msgs::Header header;
    header.stamp = shot.stamp;
    header.frame_id = settings_.name + "_optical";
    image_pub_.publish(cv_bridge::CvImage(header, "mono8", frame).toImageMsg());
    info_pub_.publish(toCameraInfo(renderer_->intrinsics(), shot.stamp));
    if (dropped > 0)
      ROS_WARN_THROTTLE(
          5.0, "sim_node: camera %s: rendering slower than %.1f Hz; %ld frames dropped so far",
          settings_.name.c_str(), settings_.rate, dropped);
  }
}

}  // namespace mvpc::ros_adapters
