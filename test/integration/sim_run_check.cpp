// rostest checker of a whole simulated run (sim_five_robots*.test). From ground truth:
//   - every robot reaches its goal before ~sim_time_limit (sim s after the epoch);
//   - the minimum true pairwise distance >= d_safe - ~safety_tolerance;
//   - at every step instant every robot has >= n_conn others within eta_d +
//     ~connectivity_tolerance;
//   - each robot's RMS position error, reference vs truth, <= ~max_rms;
//   - the run takes less than ~wall_time_limit of wall time.
// With ~bag_prefix (a run recorded by record.launch into ~bag_dir, default /tmp): the
// recording is then stopped and rmse_report --check on the bag's ground truth must pass
// with ~safety_tolerance as its --tolerance (one for safety and links), each robot listed
// with the kind (real or virtual) the scenario gives it.
// The tolerances are the loop's tracking tolerance: the planner guarantees its
// constraints for the planned motion; the robots follow it within a few centimetres.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "node_params.h"
#include "recorded_report.h"
#include "run_monitor.h"

using namespace mvpc;

namespace {

// rmse_report --check on the recording made since `since`: passes, every robot of the
// scenario listed with its kind.
void expectRecordedReport(const scenario::Scenario& sc, const std::string& bag_dir,
                          const std::string& prefix, std::filesystem::file_time_type since,
                          double tolerance) {
  const std::string bag = stopRecording(bag_dir, prefix, since);
  ASSERT_FALSE(bag.empty()) << "no " << prefix << "*.bag in " << bag_dir;
  const ReportRun report =
      runRmseReport(bag, "--actual ground_truth --check --tolerance " + std::to_string(tolerance));
  EXPECT_EQ(report.status, 0) << report.command << "\n" << report.summary.dump(1);
  ASSERT_TRUE(report.summary.is_object()) << report.command;
  std::size_t listed = 0;
  for (const auto& robot : report.summary.at("robots")) {
    const int id = robot.at("id");
    std::printf("rmse_report: robot %d %s\n", id, robot.at("kind").get<std::string>().c_str());
    EXPECT_EQ(robot.at("kind"), scenario::kindName(sc.robot(id))) << "robot " << id;
    ++listed;
  }
  EXPECT_EQ(listed, sc.robots.size());
  std::filesystem::remove(bag);
}

TEST(SimRun, EveryRobotArrivesSafelyConnectedAndOnTrack) {
  ros::NodeHandle nh, pnh("~");
  const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
  const double sim_time_limit = pnh.param("sim_time_limit", 150.0);
  const double wall_time_limit = pnh.param("wall_time_limit", 60.0);
  const double safety_tolerance = pnh.param("safety_tolerance", 0.05);
  const double max_rms = pnh.param("max_rms", 0.03);
  ros_adapters::RunMonitorSettings settings;
  settings.connectivity_tolerance = pnh.param("connectivity_tolerance", 0.05);
  ros_adapters::RunMonitor monitor(nh, sc, settings);
  const std::string bag_prefix = pnh.param<std::string>("bag_prefix", "");
  const auto recording_since = std::filesystem::file_time_type::clock::now();

  const ros::WallTime wall_start = ros::WallTime::now();
  while (ros::ok() && !monitor.allArrived()) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
    ASSERT_LT((ros::WallTime::now() - wall_start).toSec(), wall_time_limit + 30.0)
        << "run not finished (" << monitor.arrivedCount() << " of " << sc.robots.size()
        << " robots arrived); giving up";
    ASSERT_LT(monitor.sinceEpoch(), sim_time_limit)
        << "only " << monitor.arrivedCount() << " of " << sc.robots.size()
        << " robots reached their goals within " << sim_time_limit << " s of sim time";
  }
  const double wall = (ros::WallTime::now() - wall_start).toSec();
  const ros_adapters::RunSummary summary = monitor.summarise();
  std::printf("\nrun of %s: wall %.1f s, sim %.1f s from the epoch\n%s", sc.source.c_str(), wall,
              summary.sim_seconds, summary.table.c_str());
  std::fflush(stdout);
  for (const auto& [id, rms] : summary.rms_error) {
    EXPECT_GE(rms, 0.0) << "robot " << id << ": no reference overlaps the truth";
    EXPECT_LE(rms, max_rms) << "robot " << id;
  }
  EXPECT_GE(summary.audit.min_pair_distance, sc.planner.d_safe - safety_tolerance);
  EXPECT_EQ(summary.audit.connectivity_violations, 0);
  EXPECT_LT(wall, wall_time_limit);
  if (!bag_prefix.empty())
    expectRecordedReport(sc, pnh.param<std::string>("bag_dir", "/tmp"), bag_prefix, recording_since,
                         safety_tolerance);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_run_check");
  return RUN_ALL_TESTS();
}
