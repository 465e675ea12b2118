// camera_node: frames from a V4L2 camera or a recorded video file -> <camera>/image_raw
// (mono8 or bgr8) and <camera>/camera_info (from the camera's intrinsics file).
//
//   rosrun mvpc_testbed camera_node _camera_name:=overhead _device:=/dev/video0
//          _intrinsics:=calibration/overhead_intrinsics.yaml [_width:=1280 _height:=720 _fps:=30]
//   rosrun mvpc_testbed camera_node _camera_name:=overhead _video_file:=run.mp4 [_loop:=true]
//
// A video file plays at its recorded frame rate. Frames are stamped when grabbed (ROS
// time, so sim time works); a bag of image topics replays with `rosbag play --clock`.
// Diagnostics: "camera <name> frames", the published frame rate against
// the expected one (fps, else the device's or the file's): below 90 % WARN, none ERROR.
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <atomic>
#include <limits>
#include <memory>
#include <thread>

#include "camera_conversions.h"
#include "node_bodies.h"
#include "node_diagnostics.h"
#include "node_params.h"

namespace mvpc::ros_adapters {
namespace {

struct CameraNodeSettings {
  std::string camera_name = "overhead";  // topics /<camera_name>/image_raw, camera_info
  std::string device;                    // V4L2 device: an index ("0") or a path (/dev/video0) ...
  std::string video_file;                // ... or a recorded video file (exactly one of the two)
  bool loop = false;                     // video file: start again at its end
  int width = 0, height = 0;             // device resolution (0: the device's default)
  double fps = 0.0;                      // device frame rate (0: the device's default)
  std::string encoding = "mono8";        // mono8 (what the localiser reads) or bgr8
  std::string intrinsics;                // camera_calibration YAML; its size must match the frames
};

// Every private parameter loadSettings reads (an unknown one is refused).
const std::vector<std::string> kCameraParams = {"camera_name", "device",   "video_file",
                                                "loop",        "width",    "height",
                                                "fps",         "encoding", "intrinsics"};

CameraNodeSettings loadSettings(const ros::NodeHandle& pnh) {
  refuseUnknownParams(pnh, namesOf({kCameraParams, kDiagnosticsParams}));
  CameraNodeSettings s;
  s.camera_name = pnh.param("camera_name", s.camera_name);
  s.device = pnh.param("device", s.device);
  s.video_file = pnh.param("video_file", s.video_file);
  s.loop = pnh.param("loop", s.loop);
  s.width = static_cast<int>(loadBoundedParam(pnh, "width", 0, 0, 16384));
  s.height = static_cast<int>(loadBoundedParam(pnh, "height", 0, 0, 16384));
  s.fps = loadBoundedParam(pnh, "fps", 0.0, 0.0, 1000.0);
  s.encoding = pnh.param("encoding", s.encoding);
  s.intrinsics = pnh.param("intrinsics", s.intrinsics);
  if (s.camera_name.empty() || s.camera_name.find('/') != std::string::npos)
    throw ParameterError("parameter " + pnh.resolveName("camera_name") +
                         " must be a non-empty name without '/'");
  if (s.device.empty() == s.video_file.empty())
    throw ParameterError("set exactly one of " + pnh.resolveName("device") + " and " +
                         pnh.resolveName("video_file"));
  if (s.encoding != "mono8" && s.encoding != "bgr8")
    throw ParameterError("parameter " + pnh.resolveName("encoding") + " = '" + s.encoding +
                         "': expected mono8 or bgr8");
  if (s.intrinsics.empty())
    throw ParameterError("parameter " + pnh.resolveName("intrinsics") +
                         " (the camera's camera_calibration YAML) is required");
  return s;
}

class CameraNode {
 public:
  CameraNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : settings_(loadSettings(pnh)),
        intrinsics_(localisation::loadIntrinsics(settings_.intrinsics)),
        diagnostics_(nh, pnh) {
    open();
    frame_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
        diagnostic_updater::FrequencyStatusParam(&min_fps_, &max_fps_, kRateTolerance),
        "camera " + settings_.camera_name + " frames");
    diagnostics_.updater().add(*frame_rate_);
    const std::string ns = "/" + settings_.camera_name + "/";
    image_pub_ = nh.advertise<sensor_msgs::Image>(ns + "image_raw", 2);
    info_pub_ = nh.advertise<sensor_msgs::CameraInfo>(ns + "camera_info", 2);
    thread_ = std::thread([this] { run(); });
  }
  ~CameraNode() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void open() {
    const CameraNodeSettings& s = settings_;
    if (!s.video_file.empty()) {
      if (!capture_.open(s.video_file))
        throw ParameterError("video_file " + s.video_file + ": cannot be opened");
      period_ = 1.0 / std::max(1.0, capture_.get(cv::CAP_PROP_FPS));
      min_fps_ = 1.0 / period_;
    } else {
      const bool index = s.device.find_first_not_of("0123456789") == std::string::npos;
      const bool opened = index ? capture_.open(std::stoi(s.device), cv::CAP_V4L2)
                                : capture_.open(s.device, cv::CAP_V4L2);
      if (!opened) throw ParameterError("device " + s.device + ": cannot be opened (V4L2)");
      if (s.width > 0) capture_.set(cv::CAP_PROP_FRAME_WIDTH, s.width);
      if (s.height > 0) capture_.set(cv::CAP_PROP_FRAME_HEIGHT, s.height);
      if (s.fps > 0) capture_.set(cv::CAP_PROP_FPS, s.fps);
      // 0 when neither the settings nor the device know the rate: only "no frames" counts.
      min_fps_ = s.fps > 0 ? s.fps : std::max(0.0, capture_.get(cv::CAP_PROP_FPS));
    }
    ROS_INFO("camera_node: %s from %s, %.0fx%.0f at %.1f fps, intrinsics %s",
             settings_.camera_name.c_str(),
             s.video_file.empty() ? s.device.c_str() : s.video_file.c_str(),
             capture_.get(cv::CAP_PROP_FRAME_WIDTH), capture_.get(cv::CAP_PROP_FRAME_HEIGHT),
             capture_.get(cv::CAP_PROP_FPS), s.intrinsics.c_str());
  }

  void run() {
    cv::Mat frame;
    ros::WallTime next = ros::WallTime::now();
    while (!stop_ && ros::ok()) {
      if (!capture_.read(frame) || frame.empty()) {
        if (!settings_.video_file.empty() && settings_.loop) {
          capture_.set(cv::CAP_PROP_POS_FRAMES, 0);
          continue;
        }
        if (!settings_.video_file.empty()) {
          ROS_INFO("camera_node: %s: end of %s", settings_.camera_name.c_str(),
                   settings_.video_file.c_str());
          return;
        }
        ROS_WARN_THROTTLE(2.0, "camera_node: %s: no frame from %s", settings_.camera_name.c_str(),
                          settings_.device.c_str());
        ros::WallDuration(0.05).sleep();
        continue;
      }
      if (frame.cols != intrinsics_.width || frame.rows != intrinsics_.height) {
        ROS_WARN_THROTTLE(5.0,
                          "camera_node: %s: frames are %dx%d but %s is for %dx%d; not published",
                          settings_.camera_name.c_str(), frame.cols, frame.rows,
                          settings_.intrinsics.c_str(), intrinsics_.width, intrinsics_.height);
        continue;
      }
      if (settings_.encoding == "mono8" && frame.channels() == 3)
        cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
      else if (settings_.encoding == "bgr8" && frame.channels() == 1)
        cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
      std_msgs::Header header;
      header.stamp = ros::Time::now();
      header.frame_id = settings_.camera_name + "_optical";
      image_pub_.publish(cv_bridge::CvImage(header, settings_.encoding, frame).toImageMsg());
      info_pub_.publish(toCameraInfo(intrinsics_, header.stamp));
      frame_rate_->tick();
      if (!settings_.video_file.empty()) {  // a file plays at its recorded rate
        next += ros::WallDuration(period_);
        const ros::WallTime now = ros::WallTime::now();
        if (next > now)
          (next - now).sleep();
        else
          next = now;
      }
    }
  }

  static constexpr double kRateTolerance = 0.1;  // below 90 % of the rate: WARN
  CameraNodeSettings settings_;
  localisation::CameraIntrinsics intrinsics_;
  NodeDiagnostics diagnostics_;
  double min_fps_ = 0.0;  // Hz, the expected frame rate; FrequencyStatus points at it
  double max_fps_ = std::numeric_limits<double>::infinity();         // faster is fine
  std::unique_ptr<diagnostic_updater::FrequencyStatus> frame_rate_;  // published frames
  cv::VideoCapture capture_;
  double period_ = 0.0;
  ros::Publisher image_pub_, info_pub_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace

std::shared_ptr<void> makeCameraNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh) {
  return std::make_shared<CameraNode>(nh, private_nh);
}

}  // namespace mvpc::ros_adapters
