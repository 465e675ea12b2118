// rostest checker (record_report.test): a short simulated run is recorded by
// record.launch; once every robot has arrived the recording is stopped, rmse_report runs
// on the bag, and each robot's position RMSE (desired from the recorded plans vs the
// recorded ground truth) agrees within 5 % with the RMS this test measures itself, live,
// from the followers' references against the ground truth over the same interval.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "node_params.h"
#include "recorded_report.h"
#include "run_monitor.h"

using namespace mvpc;
namespace fs = std::filesystem;

namespace {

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

  const std::string bag = stopRecording(bag_dir, prefix, started);
  ASSERT_FALSE(bag.empty()) << "no " << prefix << "*.bag in " << bag_dir;

  char to[32];
  std::snprintf(to, sizeof to, "%.3f", live.sim_seconds);
  const ReportRun report = runRmseReport(bag, std::string("--actual ground_truth --to ") + to);
  ASSERT_EQ(report.status, 0) << report.command;
  const nlohmann::json& json = report.summary;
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
  fs::remove(bag);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "record_report_check");
  return RUN_ALL_TESTS();
}
