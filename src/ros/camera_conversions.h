// Camera calibration and frames <-> sensor_msgs: CameraInfo from the intrinsics file, and
// incoming images (raw or JPEG/PNG-compressed) to 8-bit grey for the detector.
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mvpc_testbed/localisation/calibration.h"

namespace mvpc::ros_adapters {

// plumb_bob, R = I, P = [K | 0]; frame_id <camera>_optical.
sensor_msgs::CameraInfo toCameraInfo(const localisation::CameraIntrinsics& intrinsics,
                                     const ros::Time& stamp);

// False (and *error says why) for an encoding or size that cannot be read. A mono8 image
// is wrapped without a copy (valid while `msg` lives); colour and 16-bit ones are converted.
bool toGrey(const sensor_msgs::ImageConstPtr& msg, cv::Mat* grey, std::string* error);
bool toGrey(const sensor_msgs::CompressedImage& msg, cv::Mat* grey, std::string* error);

}  // namespace mvpc::ros_adapters
