// run_monitor_node: follows a run (the demo's), printing a progress line every few seconds,
// and when every robot rests at its goal prints the summary table (arrival, RMS tracking
// error of reference vs actual, minimum pairwise distance, connectivity) and exits, so a
// launch with required="true" ends with it. Exits with status 1 after ~sim_time_limit.
//   ~actual: ground_truth (default) or pose    ~sim_time_limit: s after the epoch (300)
// Diagnostics: "run" (robots at their goals; ERROR past the time limit).
#include <cstdio>

#include "node_diagnostics.h"
#include "node_params.h"
#include "run_monitor.h"

using namespace mvpc;

// Every private parameter the node reads (an unknown one is refused).
const std::vector<std::string> kRunMonitorParams = {"scenario_file", "actual", "sim_time_limit"};

int main(int argc, char** argv) {
  ros::init(argc, argv, "run_monitor");
  ros::NodeHandle nh, pnh("~");
  try {
    ros_adapters::refuseUnknownParams(
        pnh, ros_adapters::namesOf({kRunMonitorParams, ros_adapters::kDiagnosticsParams}));
    const scenario::Scenario sc = ros_adapters::loadScenarioParam(pnh);
    ros_adapters::RunMonitorSettings settings;
    settings.actual_topic = pnh.param<std::string>("actual", settings.actual_topic);
    if (settings.actual_topic != "ground_truth" && settings.actual_topic != "pose")
      throw ros_adapters::ParameterError("parameter " + pnh.resolveName("actual") +
                                         " must be ground_truth or pose");
    const double limit = ros_adapters::loadBoundedParam(pnh, "sim_time_limit", 300.0, 1.0, 86400.0);
    ros_adapters::RunMonitor monitor(nh, sc, settings);
    ros_adapters::NodeDiagnostics diagnostics(nh);
    diagnostics.updater().add("run", [&](ros_adapters::DiagnosticStatusWrapper& status) {
      if (!monitor.started()) {
        ros_adapters::summarise(status, health::Level::kOk, "waiting for the start");
        return;
      }
      ros_adapters::summarisef(status, health::levelAbove(monitor.sinceEpoch(), limit, limit),
                               "t0 + %.0f s: %d of %zu robots at their goals", monitor.sinceEpoch(),
                               monitor.arrivedCount(), sc.robots.size());
      status.addf("sim time limit (s after t0)", "%.0f", limit);
    });
    const ros::WallTime wall_start = ros::WallTime::now();
    ros::WallTime last_line = wall_start;
    while (ros::ok() && !monitor.allArrived()) {
      ros::spinOnce();
      ros::WallDuration(0.02).sleep();
      if ((ros::WallTime::now() - last_line).toSec() >= 5.0) {
        last_line = ros::WallTime::now();
        std::printf("[run] %s: t0 + %.0f s, %d of %zu robots at their goals (wall %.0f s)\n",
                    monitor.started() ? "running" : "waiting for the start", monitor.sinceEpoch(),
                    monitor.arrivedCount(), sc.robots.size(), (last_line - wall_start).toSec());
        std::fflush(stdout);
      }
      if (monitor.sinceEpoch() > limit) {
        std::printf("[run] giving up: only %d of %zu robots arrived within %.0f s\n",
                    monitor.arrivedCount(), sc.robots.size(), limit);
        return 1;
      }
    }
    if (!ros::ok()) return 1;
    const ros_adapters::RunSummary summary = monitor.summarise();
    std::printf(
        "\n[run] %s finished: every robot at its goal %.1f s after the epoch "
        "(wall %.1f s)\n%s\n",
        sc.source.c_str(), summary.sim_seconds, (ros::WallTime::now() - wall_start).toSec(),
        summary.table.c_str());
    std::fflush(stdout);
  } catch (const std::exception& e) {
    ROS_FATAL("run_monitor: refusing to start: %s", e.what());
    return 1;
  }
  return 0;
}
