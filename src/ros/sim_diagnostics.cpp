#include "sim_diagnostics.h"

#include <string>

#include "node_diagnostics.h"

namespace mvpc::ros_adapters {

void addSimDiagnostics(diagnostic_updater::Updater& updater, const std::vector<int>& robot_ids,
                       double start_time, double rate, std::function<double()> elapsed,
                       std::function<double()> wall_elapsed,
                       std::function<DriveStatus(int robot_id)> drive) {
  updater.add("clock", [=](DiagnosticStatusWrapper& status) {
    const double since_start = elapsed();
    summarisef(status, health::Level::kOk, "sim time %.1f s at %.2f x real time",
               start_time + since_start, rate);
    status.addf("sim s since start", "%.3f", since_start);
    const double wall = wall_elapsed();
    status.addf("rate achieved (sim s per wall s)", "%.3f", wall > 0.0 ? since_start / wall : 0.0);
  });
  for (int robot_id : robot_ids) {
    updater.add("robot " + std::to_string(robot_id) + " drive",
                [drive, id = robot_id](DiagnosticStatusWrapper& status) {
                  const DriveStatus robot = drive(id);
                  summarise(status, health::Level::kOk, robot.driving ? "driving" : "at rest");
                  if (robot.wheels_blocked)
                    mergeSummary(status, health::Level::kWarn, "blocked (fault injected)");
                  if (robot.tag_hidden)
                    mergeSummary(status, health::Level::kWarn, "tag hidden (fault injected)");
                  status.add("command timeouts", robot.command_timeouts);
                  status.addf("last command age (sim s)", "%.3f", robot.last_command_age);
                });
  }
}

}  // namespace mvpc::ros_adapters
