// localise_frames on footage that is not a bag: a folder of images and a lossless video
// file of rendered frames (five_robots.yaml's robots moving 1 cm per frame along their
// paths) give every robot in every frame within 3 mm and 1 degree of the rendered truth.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/sim/overhead_camera.h"

namespace {

using namespace mvpc;
namespace fs = std::filesystem;

const std::string kSource = MVPC_SOURCE_DIR;
constexpr int kFrames = 20;

struct Truth {
  double x, y, yaw;
};
using Frames = std::vector<std::map<int, Truth>>;  // per frame: robot id -> truth

// Renders the frames; returns the truth and the images.
Frames render(std::vector<cv::Mat>* images) {
  const scenario::Scenario sc =
      scenario::loadScenario(kSource + "/config/scenarios/five_robots.yaml");
  const auto models = localisation::loadCameraModels(
      localisation::loadCameraList(kSource + "/config/sim_cameras.yaml"));
  sim::RenderSettings settings;
  settings.blur_sigma = 0.5;
  settings.noise_sigma = 2.0;
  const sim::OverheadCameraRenderer renderer(models[0].intrinsics(), models[0].extrinsics(),
                                             settings, sc.arena);
  Frames truth(kFrames);
  for (int n = 0; n < kFrames; ++n) {
    std::vector<sim::RobotView> views;
    for (const scenario::Robot& r : sc.robots) {
      const double u = 0.01 * n;
      const Eigen::Vector2d p = r.path.position(u);
      views.push_back({r.id, {p.x(), p.y(), r.path.heading(u)}, r.tag});
      truth[n][r.id] = {p.x(), p.y(), r.path.heading(u)};
    }
    images->push_back(renderer.render(views, static_cast<unsigned>(n + 1)));
  }
  return truth;
}

// Runs the tool; returns its exit status and the CSV rows (frame -> robot -> pose).
int runTool(const std::string& source_args, Frames* poses) {
  const fs::path csv =
      fs::temp_directory_path() / ("localise_frames_" + std::to_string(::getpid()) + ".csv");
  const std::string tool =
      (fs::canonical("/proc/self/exe").parent_path() / "localise_frames").string();
  const std::string command =
      tool + " --scenario " + kSource + "/config/scenarios/five_robots.yaml --cameras " + kSource +
      "/config/sim_cameras.yaml --settings " + kSource + "/config/localiser.yaml " + source_args +
      " --out " + csv.string() + " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  poses->assign(kFrames, {});
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string f[7];
    for (auto& field : f) std::getline(row, field, ',');
    const int frame = std::stoi(f[0]);
    if (frame >= 0 && frame < kFrames)
      (*poses)[frame][std::stoi(f[2])] = {std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
  }
  fs::remove(csv);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void expectMatches(const Frames& truth, const Frames& poses) {
  for (int n = 0; n < kFrames; ++n) {
    ASSERT_EQ(poses[n].size(), truth[n].size()) << "frame " << n;
    for (const auto& [id, t] : truth[n]) {
      const Truth& p = poses[n].at(id);
      EXPECT_LT(std::hypot(p.x - t.x, p.y - t.y), 0.003) << "frame " << n << " robot " << id;
      EXPECT_LT(std::abs(std::remainder(p.yaw - t.yaw, 2 * M_PI)), M_PI / 180) << "frame " << n;
    }
  }
}

TEST(LocaliseFramesTool, ImageFolderAndVideoFile) {
  std::vector<cv::Mat> images;
  const Frames truth = render(&images);
  const fs::path dir = fs::temp_directory_path() / ("frames_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (int n = 0; n < kFrames; ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", n);
    cv::imwrite((dir / name).string(), images[n]);
  }
  Frames poses;
  ASSERT_EQ(runTool("--images " + dir.string() + " --camera overhead", &poses), 0);
  expectMatches(truth, poses);

  // A lossless video (FFV1), so that the comparison is the localiser's, not a codec's.
  const std::string video = (dir / "run.mkv").string();
  cv::VideoWriter writer(video, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 15.0, images[0].size(),
                         false);
  ASSERT_TRUE(writer.isOpened()) << "OpenCV cannot write FFV1 video here";
  for (const cv::Mat& image : images) writer.write(image);
  writer.release();
  ASSERT_EQ(runTool("--video " + video + " --camera overhead", &poses), 0);
  expectMatches(truth, poses);

  // A folder without images is refused.
  const fs::path empty = dir / "empty";
  fs::create_directories(empty);
  EXPECT_EQ(runTool("--images " + empty.string() + " --camera overhead", &poses), 1);
  fs::remove_all(dir);
}

}  // namespace
