// rostest checker (record_report.test): a short simulated run is recorded by
// record.launch; once every robot has arrived the recording is stopped, rmse_report runs
// on the bag, and each robot's position RMSE (desired from the recorded plans vs the
// recorded ground truth) agrees within 5 % with the RMS this test measures itself, live,
// from the followers' references against the ground truth over the same interval.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "node_params.h"
#include "run_monitor.h"

using namespace mvpc;
namespace fs = std::filesystem;

namespace {

// The newest <dir>/<prefix>*.bag written after `since` (a finished recording).
std::string newestBag(const std::string& dir, const std::string& prefix, fs::file_time_type since) {
  std::string best;
  fs::file_time_type best_time = since;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || entry.path().extension() != ".bag") continue;
    if (entry.last_write_time() > best_time) {
      best_time = entry.last_write_time();
      best = entry.path().string();
    }
  }
  return best;
}

TEST(RecordReport, RmseReportAgreesWithTheLiveMeasurement) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const std::string bag_dir = pnh.param<std::string>("bag_dir", "/tmp");
  const std::string prefix = pnh.param<std::string>("bag_prefix", "");
  const auto started = fs::file_time_type::clock::now();
  ros_adapters::RunMonitorSettings settings;
  ros_adapters::RunMonitor monitor(nh, sc, settings);
  const ros::WallTime wall_start = ros::WallTime::now();
  while (ros::ok() && !monitor.allArrived()) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
    ASSERT_LT((ros::WallTime::now() - wall_start).toSec(), 90.0) << "the run did not finish";
  }
  const ros_adapters::RunSummary live = monitor.summarise();

  // Stop the recording (rosbag closes the bag on SIGINT) and wait for the file.
  ASSERT_EQ(std::system("rosnode kill /record > /dev/null 2>&1"), 0);
  std::string bag;
  for (int i = 0; i < 200 && bag.empty(); ++i) {
    ros::WallDuration(0.05).sleep();
    bag = newestBag(bag_dir, prefix, started);
  }
  ASSERT_FALSE(bag.empty()) << "no " << prefix << "*.bag in " << bag_dir;

  const fs::path out = fs::temp_directory_path() / ("record_report_" + std::to_string(::getpid()));
  const std::string tool = (fs::canonical("/proc/self/exe").parent_path() / "rmse_report").string();
  char to[32];
  std::snprintf(to, sizeof to, "%.3f", live.sim_seconds);
  const std::string command = tool + " " + bag + " --actual ground_truth --to " + to +
                              " --no-plots --out " + out.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(out / "summary.json");
  const nlohmann::json json = nlohmann::json::parse(in);
  int compared = 0;
  for (const nlohmann::json& robot : json.at("robots")) {
    const int id = robot.at("id");
    const double reported = robot.at("position_rmse");
    const double measured = live.rms_error.at(id);
    std::printf("robot %d: rmse_report %.5f m, live %.5f m\n", id, reported, measured);
    EXPECT_NEAR(reported, measured, 0.05 * measured) << "robot " << id;
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(sc.robots.size())) << json;
  fs::remove_all(out);
  fs::remove(bag);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "record_report_check");
  return RUN_ALL_TESTS();
}
