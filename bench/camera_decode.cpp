// bench_camera_decode [--file F.avi] [--frames N]
// What camera_node spends per frame on a recorded 1920x1080 MJPEG video at 60 fps: the
// decode (cv::VideoCapture::read, as camera_node reads a video file) and the conversion to
// the mono8 the localiser reads (cv::cvtColor). Without --file, or when the file is missing,
// the file is first written with OpenCV's VideoWriter (MJPG fourcc, 60 fps) from frames of
// the synthetic overhead camera: the project's calibration scaled to 1920x1080, the
// robots of five_robots.yaml at their starts turning on the spot, sensor noise 2 grey
// levels (noise is what makes a JPEG expensive). Prints the machine (cores, load average
// before and after), the file (size, OpenCV's backend and codec) and per frame the median,
// p99 and max of each step in ms, against the 16.7 ms of a 60 fps frame. Built with the
// project, never run as a test.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/sim/overhead_camera.h"

using namespace mvpc;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kWidth = 1920, kHeight = 1080;
constexpr double kFps = 60.0;

std::string loadAverage() {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) return "unknown";
  return std::to_string(load[0]).substr(0, 4) + " " + std::to_string(load[1]).substr(0, 4) + " " +
         std::to_string(load[2]).substr(0, 4);
}

// The 1280x720 overhead camera's intrinsics at 1920x1080: the same view, 1.5 times the pixels.
localisation::CameraIntrinsics fullHdIntrinsics() {
  localisation::CameraIntrinsics k =
      localisation::loadIntrinsics(MVPC_SOURCE_DIR "/calibration/overhead_intrinsics.yaml");
  const double scale = static_cast<double>(kWidth) / k.width;
  k.camera_matrix.topRows(2) *= scale;
  // Pixel centres at integer coordinates: the centre (w - 1) / 2 scales with the offset.
  k.camera_matrix(0, 2) = (k.camera_matrix(0, 2) / scale + 0.5) * scale - 0.5;
  k.camera_matrix(1, 2) = (k.camera_matrix(1, 2) / scale + 0.5) * scale - 0.5;
  k.width = kWidth;
  k.height = kHeight;
  return k;
}

void writeVideo(const std::string& file, int frames) {
  const scenario::Scenario sc =
      scenario::loadScenario(MVPC_SOURCE_DIR "/config/scenarios/five_robots.yaml");
  sim::RenderSettings render;
  render.noise_sigma = 2.0;
  render.blur_sigma = 0.5;
  const sim::OverheadCameraRenderer camera(
      fullHdIntrinsics(),
      localisation::loadExtrinsics(MVPC_SOURCE_DIR "/calibration/overhead_extrinsics.yaml"), render,
      sc.arena);
  cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps,
                         cv::Size(kWidth, kHeight), false);
  if (!writer.isOpened()) throw std::runtime_error("cannot write " + file + " (MJPG)");
  for (int i = 0; i < frames; ++i) {
    std::vector<sim::RobotView> robots;
    for (const scenario::Robot& r : sc.robots)
      robots.push_back({r.id,
                        {r.start().x(), r.start().y(), r.path.heading(0.0) + 0.5 * i / kFps},
                        r.tag,
                        true});
    writer.write(camera.render(robots, static_cast<unsigned>(i + 1)));
  }
}

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void printRow(const char* step, const std::vector<double>& ms) {
  std::printf("  %-22s %8.2f %8.2f %8.2f %9.0f %%\n", step, eval::percentile(ms, 0.5),
              eval::percentile(ms, 0.99), eval::percentile(ms, 1.0),
              100.0 * eval::percentile(ms, 0.5) * kFps / 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = (std::filesystem::temp_directory_path() / "mvpc_mjpeg_1080p60.avi").string();
  int frames = 600;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--file" && i + 1 < argc) {
      file = argv[++i];
    } else if (arg == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_camera_decode [--file F.avi] [--frames N]\n");
      return 2;
    }
  }
  if (frames <= 0) {
    std::fprintf(stderr, "bench_camera_decode: --frames must be positive\n");
    return 2;
  }
  std::printf("machine: %u cores, load average %s\n", std::thread::hardware_concurrency(),
              loadAverage().c_str());
  try {
    if (!std::filesystem::exists(file)) {
      std::printf("writing %d frames of %dx%d MJPEG at %.0f fps to %s\n", frames, kWidth, kHeight,
                  kFps, file.c_str());
      writeVideo(file, frames);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_camera_decode: %s\n", e.what());
    return 1;
  }
  cv::VideoCapture capture(file);
  if (!capture.isOpened()) {
    std::fprintf(stderr, "bench_camera_decode: cannot open %s\n", file.c_str());
    return 1;
  }
  const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  const char codec[5] = {static_cast<char>(fourcc & 0xff), static_cast<char>((fourcc >> 8) & 0xff),
                         static_cast<char>((fourcc >> 16) & 0xff),
                         static_cast<char>((fourcc >> 24) & 0xff), 0};
  std::printf("%s: %.1f MB, %.0fx%.0f at %.0f fps, codec %s, OpenCV backend %s\n", file.c_str(),
              std::filesystem::file_size(file) / 1e6, capture.get(cv::CAP_PROP_FRAME_WIDTH),
              capture.get(cv::CAP_PROP_FRAME_HEIGHT), capture.get(cv::CAP_PROP_FPS), codec,
              capture.getBackendName().c_str());
  std::vector<double> decode, grey, both;
  cv::Mat frame, mono;
  while (true) {
    const Clock::time_point start = Clock::now();
    if (!capture.read(frame) || frame.empty()) break;
    const double decoded = msSince(start);
    const Clock::time_point converted = Clock::now();
    if (frame.channels() == 3)
      cv::cvtColor(frame, mono, cv::COLOR_BGR2GRAY);
    else
      mono = frame;
    grey.push_back(msSince(converted));
    decode.push_back(decoded);
    both.push_back(msSince(start));
  }
  std::printf("%zu frames, per frame (ms):   median      p99      max  median of 16.7 ms\n",
              decode.size());
  printRow("decode (read)", decode);
  printRow("to mono8 (cvtColor)", grey);
  printRow("camera_node's total", both);
  std::printf("machine after: load average %s\n", loadAverage().c_str());
  return 0;
}
