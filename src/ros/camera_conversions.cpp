#include "camera_conversions.h"

#include <cv_bridge/cv_bridge.h>

#include <opencv2/imgcodecs.hpp>

namespace mvpc::ros_adapters {

sensor_msgs::CameraInfo toCameraInfo(const localisation::CameraIntrinsics& intrinsics,
                                     const ros::Time& stamp) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = intrinsics.camera_name + "_optical";
  info.width = intrinsics.width;
  info.height = intrinsics.height;
  info.distortion_model = "plumb_bob";
  info.D = intrinsics.distortion;
  info.D.resize(5, 0.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      info.K[3 * r + c] = intrinsics.camera_matrix(r, c);
      info.R[3 * r + c] = r == c ? 1.0 : 0.0;
      info.P[4 * r + c] = intrinsics.camera_matrix(r, c);
    }
  return info;
}

bool toGrey(const sensor_msgs::ImageConstPtr& msg, cv::Mat* grey, std::string* error) {
  if (msg->width == 0 || msg->height == 0 || msg->data.size() < msg->step * msg->height) {
    *error = "empty or truncated image";
    return false;
  }
  try {
    *grey = cv_bridge::toCvShare(msg, "mono8")->image;
  } catch (const cv_bridge::Exception& e) {
    *error = "cannot convert encoding '" + msg->encoding + "' to mono8: " + e.what();
    return false;
  }
  return true;
}

bool toGrey(const sensor_msgs::CompressedImage& msg, cv::Mat* grey, std::string* error) {
  if (msg.data.empty()) {
    *error = "empty compressed image";
    return false;
  }
  *grey = cv::imdecode(msg.data, cv::IMREAD_GRAYSCALE);
  if (grey->empty()) {
    *error = "cannot decode compressed image (format '" + msg.format + "')";
    return false;
  }
  return true;
}

}  // namespace mvpc::ros_adapters
