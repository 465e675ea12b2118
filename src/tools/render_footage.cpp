// render_footage SCENARIO.yaml --cameras CAMERAS.yaml --out RUN.bag [--seconds T]
//                [--fps F] [--compressed] [--noise SIGMA] [--blur SIGMA]
// Synthetic "recorded footage" without a roscore: solves the scenario offline, moves every
// robot exactly along its executed plan, renders every camera of the camera list at its
// frame rate (or --fps) and writes a bag of /<camera>/image_raw (or .../compressed, PNG)
// and /<camera>/camera_info, with each robot's true pose on /robot_<id>/ground_truth at
// the same instants. Replay it with launch/replay.launch or localise_frames.
#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "camera_conversions.h"
#include "cli.h"
#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/sim/overhead_camera.h"
#include "pose_conversions.h"

using namespace mvpc;

namespace {

void usage(std::ostream& out) {
  out << "usage: render_footage SCENARIO.yaml --cameras CAMERAS.yaml --out RUN.bag\n"
         "                      [--seconds T] [--fps F] [--compressed] [--noise SIGMA] [--blur "
         "SIGMA]\n"
         "Renders the scenario's offline run through every camera of the list into a bag.\n";
}

// Every robot's pose at `t` seconds of the executed run: arc length within the step with
// speed linear in it, heading from the path's tangent.
std::vector<sim::RobotView> posesAt(const scenario::Scenario& sc, const planner::OfflineRun& run,
                                    double t) {
  const double dt = sc.planner.dt;
  std::vector<sim::RobotView> views;
  for (size_t i = 0; i < run.robot_ids.size(); ++i) {
    const scenario::Robot& r = sc.robot(run.robot_ids[i]);
    const auto& u = run.u[i];
    const auto& s = run.s[i];
    const long last = static_cast<long>(u.size()) - 1;
    const long k = std::min(last, static_cast<long>(std::floor(t / dt)));
    const double arc =
        k >= last ? u[last] : eval::arcLengthWithinStep(u[k], s[k], s[k + 1], dt, t - k * dt);
    const Eigen::Vector2d p = r.path.position(arc);
    views.push_back({r.id, {p.x(), p.y(), r.path.heading(arc)}, r.tag});
  }
  return views;
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed = tools::parseCommandLine(
      argc, argv, {"--cameras", "--out", "--seconds", "--fps", "--noise", "--blur"},
      {"--compressed"}, &args, &error);
  if (const int status = tools::commandLineExit(parsed, args, error, usage); status >= 0)
    return status;
  if (args.positional.size() != 1 || !args.has("--cameras") || !args.has("--out")) {
    usage(std::cerr);
    return 2;
  }
  // Positive numbers; -1: not given.
  std::map<std::string, double> number = {
      {"--seconds", -1.0}, {"--fps", -1.0}, {"--noise", 2.0}, {"--blur", 0.5}};
  for (auto& [name, v] : number) {
    if (args.has(name) && (!tools::parseDouble(args.value(name), &v) || v <= 0.0)) {
      std::cerr << "error: " << name << " expects a positive number, got '" << args.value(name)
                << "'\n";
      return 2;
    }
  }
  const std::string scenario_path = args.positional.front(), cameras_path = args.value("--cameras"),
                    out_path = args.value("--out");
  const double seconds = number["--seconds"], fps = number["--fps"], noise = number["--noise"],
               blur = number["--blur"];
  const bool compressed = args.flag("--compressed");
  try {
    const scenario::Scenario sc = scenario::loadScenario(scenario_path);
    const std::vector<localisation::CameraConfig> cameras =
        localisation::loadCameraList(cameras_path);
    const std::vector<localisation::CameraModel> models = localisation::loadCameraModels(cameras);
    std::fprintf(stderr, "render_footage: solving %s offline ...\n", sc.name.c_str());
    const planner::OfflineRun run = planner::runOffline(sc, planner::PlannerOptions(), 1000);
    const double duration = seconds > 0.0 ? seconds : run.steps * sc.planner.dt;
    sim::RenderSettings render;
    render.noise_sigma = noise;
    render.blur_sigma = blur;
    cv::setNumThreads(1);  // per-tag calls: OpenCV's threads only add overhead (sim_camera.cpp)
    std::vector<std::unique_ptr<sim::OverheadCameraRenderer>> renderers;
    for (const auto& m : models)
      renderers.push_back(std::make_unique<sim::OverheadCameraRenderer>(
          m.intrinsics(), m.extrinsics(), render, sc.arena));
    rosbag::Bag bag(out_path, rosbag::bagmode::Write);
    const double start = 1.0;  // ros::Time 0 means "no time"
    long frames = 0;
    for (size_t c = 0; c < cameras.size(); ++c) {
      const double period = 1.0 / (fps > 0.0 ? fps : cameras[c].rate);
      const std::string ns = "/" + cameras[c].name + "/";
      for (long n = 0; n * period <= duration + 1e-9; ++n) {
        const double t = n * period;
        const ros::Time stamp(start + t);
        const std::vector<sim::RobotView> views = posesAt(sc, run, t);
        const cv::Mat frame = renderers[c]->render(views, static_cast<unsigned>(n + 1));
        std_msgs::Header header;
        header.stamp = stamp;
        header.seq = static_cast<uint32_t>(n);
        header.frame_id = cameras[c].name + "_optical";
        if (compressed) {
          sensor_msgs::CompressedImage msg;
          msg.header = header;
          msg.format = "mono8; png compressed";
          cv::imencode(".png", frame, msg.data);
          bag.write(ns + "image_raw/compressed", stamp, msg);
        } else {
          bag.write(ns + "image_raw", stamp,
                    *cv_bridge::CvImage(header, "mono8", frame).toImageMsg());
        }
        bag.write(ns + "camera_info", stamp,
                  ros_adapters::toCameraInfo(models[c].intrinsics(), stamp));
        if (c == 0)
          for (const sim::RobotView& v : views)
            bag.write("/robot_" + std::to_string(v.robot_id) + "/ground_truth", stamp,
                      ros_adapters::toPoseMsg(v.pose, stamp));
        if (++frames % 50 == 0)
          std::fprintf(stderr, "render_footage: %ld frames (camera %s, t = %.1f of %.1f s)\n",
                       frames, cameras[c].name.c_str(), t, duration);
      }
    }
    bag.close();
    std::printf("wrote %s: %ld frames of %zu camera(s), %.1f s\n", out_path.c_str(), frames,
                cameras.size(), duration);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
