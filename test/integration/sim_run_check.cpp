// rostest checker of a whole simulated run (sim_five_robots*.test). From ground truth:
//   - every robot reaches its goal before ~sim_time_limit (sim s after the epoch);
//   - the minimum true pairwise distance >= d_safe - ~safety_tolerance;
//   - at every step instant every robot has >= n_conn others within eta_d +
//     ~connectivity_tolerance;
//   - each robot's RMS position error, reference vs truth, <= ~max_rms;
//   - the run takes less than ~wall_time_limit of wall time.
// The tolerances are the loop's tracking tolerance: the planner guarantees its
// constraints for the planned motion; the robots follow it within a few centimetres.
#include <gtest/gtest.h>

#include <cstdio>

#include "node_params.h"
#include "run_monitor.h"

using namespace mvpc;

namespace {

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
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_run_check");
  return RUN_ALL_TESTS();
}
