// sim_node's statuses: "clock" (sim time and the rate achieved) and "robot <id> drive" per
// robot (WARN while a fault is injected: blocked or tag hidden; its command timeouts).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>

#include <functional>
#include <vector>

namespace mvpc::ros_adapters {

// One robot's drive as the statuses show it, read under the node's lock.
struct DriveStatus {
  bool driving = false;           // its last command was a moving one, still watched
  bool wheels_blocked = false;    // fault injected
  bool tag_hidden = false;        // fault injected
  long command_timeouts = 0;      // stops for want of a fresh command
  double last_command_age = 0.0;  // sim s
};

// `elapsed`: sim s since the start; `wall_elapsed`: wall s since the start.
void addSimDiagnostics(diagnostic_updater::Updater& updater, const std::vector<int>& robot_ids,
                       double start_time, double rate, std::function<double()> elapsed,
                       std::function<double()> wall_elapsed,
                       std::function<DriveStatus(int robot_id)> drive);

}  // namespace mvpc::ros_adapters
