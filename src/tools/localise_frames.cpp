// localise_frames --scenario SCENARIO.yaml --cameras CAMERAS.yaml --settings LOCALISER.yaml
//                 (--bag RUN.bag | --video FILE --camera NAME | --images DIR --camera NAME)
//                 [--out POSES.csv]
// The localiser offline, without a roscore: frames from a bag of image topics (every
// configured camera's /<camera>/image_raw or .../compressed, in bag order), a video file
// or a folder of images (sorted by name) go through the same RobotLocaliser as
// localiser_node, with the same settings files. Writes CSV rows
// frame,time,robot,x,y,theta,camera (time: the image's stamp; for a video or a folder,
// frame index / frame rate); progress on stderr.
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "camera_conversions.h"
#include "cli.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/localisation/robot_localiser.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

void usage(std::ostream& out) {
  out << "usage: localise_frames --scenario SCENARIO.yaml --cameras CAMERAS.yaml\n"
         "                       --settings LOCALISER.yaml\n"
         "                       (--bag RUN.bag | --video FILE --camera NAME | --images DIR "
         "--camera NAME)\n"
         "                       [--out POSES.csv]\n"
         "Localises the robots in recorded frames; CSV frame,time,robot,x,y,theta,camera.\n";
}

class CsvOut {
 public:
  CsvOut(std::ostream& out, const std::vector<localisation::CameraConfig>& cameras)
      : out_(out), cameras_(cameras) {
    out_ << "frame,time,robot,x,y,theta,camera\n";
  }
  void write(long frame, double time, int camera,
             const std::vector<localisation::LocalisedRobot>& robots) {
    char line[256];
    for (const localisation::LocalisedRobot& r : robots) {
      std::snprintf(line, sizeof line, "%ld,%.9f,%d,%.6f,%.6f,%.6f,%s\n", frame, time, r.robot_id,
                    r.pose.base_link.x, r.pose.base_link.y, r.pose.base_link.yaw,
                    cameras_[camera].name.c_str());
      out_ << line;
      ++rows_;
    }
  }
  long rows() const { return rows_; }

 private:
  std::ostream& out_;
  const std::vector<localisation::CameraConfig>& cameras_;
  long rows_ = 0;
};

int cameraIndex(const std::vector<localisation::CameraConfig>& cameras, const std::string& name) {
  for (size_t c = 0; c < cameras.size(); ++c)
    if (cameras[c].name == name) return static_cast<int>(c);
  std::string names;
  for (const auto& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
  throw std::runtime_error("--camera " + name + " is not in the camera list (" + names + ")");
}

void progress(long frames) {
  if (frames % 100 == 0) std::fprintf(stderr, "localise_frames: %ld frames\n", frames);
}

long fromBag(const std::string& file, const std::vector<localisation::CameraConfig>& cameras,
             localisation::RobotLocaliser& localiser, CsvOut& csv) {
  rosbag::Bag bag(file, rosbag::bagmode::Read);
  std::map<std::string, int> topics;
  for (size_t c = 0; c < cameras.size(); ++c)
    topics["/" + cameras[c].name + "/image_raw" + (cameras[c].compressed ? "/compressed" : "")] =
        static_cast<int>(c);
  std::vector<std::string> names;
  for (const auto& [t, c] : topics) names.push_back(t);
  rosbag::View view(bag, rosbag::TopicQuery(names));
  if (view.size() == 0)
    throw std::runtime_error(file + ": no messages on the cameras' image topics");
  long frames = 0;
  for (const rosbag::MessageInstance& m : view) {
    const int c = topics.at(m.getTopic());
    cv::Mat grey;
    std::string error;
    ros::Time stamp;
    bool ok = false;
    if (cameras[c].compressed) {
      const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
      ok = msg && ros_adapters::toGrey(*msg, &grey, &error);
      if (msg) stamp = msg->header.stamp;
    } else {
      const auto msg = m.instantiate<sensor_msgs::Image>();
      ok = msg && ros_adapters::toGrey(msg, &grey, &error);
      if (msg) stamp = msg->header.stamp;
      if (ok) grey = grey.clone();  // the message goes out of scope
    }
    if (!ok) {
      std::fprintf(stderr, "localise_frames: frame %ld on %s skipped: %s\n", frames,
                   m.getTopic().c_str(), error.empty() ? "not an image message" : error.c_str());
      ++frames;
      continue;
    }
    csv.write(frames, stamp.toSec(), c, localiser.processFrame(c, grey, stamp.toSec()));
    progress(++frames);
  }
  return frames;
}

long fromVideo(const std::string& file, int camera, localisation::RobotLocaliser& localiser,
               CsvOut& csv) {
  cv::VideoCapture video(file);
  if (!video.isOpened()) throw std::runtime_error(file + ": cannot be opened as a video");
  const double fps = std::max(1.0, video.get(cv::CAP_PROP_FPS));
  cv::Mat frame, grey;
  long frames = 0;
  while (video.read(frame)) {
    if (frame.channels() == 3)
      cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else
      grey = frame;
    const double t = frames / fps;
    csv.write(frames, t, camera, localiser.processFrame(camera, grey, t));
    progress(++frames);
  }
  return frames;
}

long fromImages(const std::string& dir, int camera, double rate,
                localisation::RobotLocaliser& localiser, CsvOut& csv) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".bmp")
      files.push_back(entry.path());
  }
  if (files.empty()) throw std::runtime_error(dir + ": no .png/.jpg/.pgm/.bmp images");
  std::sort(files.begin(), files.end());
  long frames = 0;
  for (const auto& f : files) {
    const cv::Mat grey = cv::imread(f.string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) {
      std::fprintf(stderr, "localise_frames: %s skipped: not readable as an image\n", f.c_str());
      ++frames;
      continue;
    }
    const double t = frames / rate;
    csv.write(frames, t, camera, localiser.processFrame(camera, grey, t));
    progress(++frames);
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  if (!tools::parseCommandLine(argc, argv,
                               {"--scenario", "--cameras", "--settings", "--bag", "--video",
                                "--images", "--camera", "--out"},
                               {}, &args, &error) ||
      !args.positional.empty()) {
    std::cerr << "error: "
              << (error.empty() ? "unexpected argument " + args.positional.front() : error) << "\n";
    usage(std::cerr);
    return 2;
  }
  if (args.help) {
    usage(std::cout);
    return 0;
  }
  std::map<std::string, std::string> opts = args.values;
  const int sources =
      static_cast<int>(opts.count("--bag") + opts.count("--video") + opts.count("--images"));
  if (!opts.count("--scenario") || !opts.count("--cameras") || !opts.count("--settings") ||
      sources != 1 || (!opts.count("--bag") && !opts.count("--camera"))) {
    std::cerr << "error: need --scenario, --cameras, --settings and exactly one of --bag, "
                 "--video, --images (the last two with --camera)\n";
    usage(std::cerr);
    return 2;
  }
  try {
    const scenario::Scenario sc = scenario::loadScenario(opts["--scenario"]);
    const auto cameras = localisation::loadCameraList(opts["--cameras"]);
    const auto config = localisation::loadLocaliserConfig(opts["--settings"]);
    localisation::RobotLocaliser localiser(sc, localisation::loadCameraModels(cameras),
                                           config.detector, config.tracking, config.fusion);
    std::ofstream file;
    if (opts.count("--out")) {
      file.open(opts["--out"]);
      if (!file) throw std::runtime_error(opts["--out"] + ": cannot be written");
    }
    CsvOut csv(opts.count("--out") ? static_cast<std::ostream&>(file) : std::cout, cameras);
    long frames = 0;
    if (opts.count("--bag")) {
      frames = fromBag(opts["--bag"], cameras, localiser, csv);
    } else {
      const int camera = cameraIndex(cameras, opts["--camera"]);
      frames = opts.count("--video")
                   ? fromVideo(opts["--video"], camera, localiser, csv)
                   : fromImages(opts["--images"], camera, cameras[camera].rate, localiser, csv);
    }
    std::fprintf(stderr, "localise_frames: %ld frames, %ld poses\n", frames, csv.rows());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
