// Diagnostics shared by the nodes: each node's diagnostic_updater on /diagnostics, and the
// stamp checks of its incoming messages (health::StampCheck) with their throttled
// warnings. README "Diagnostics" lists every status and its thresholds.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/node_handle.h>
#include <ros/time.h>
#include <ros/timer.h>

#include <string>
#include <vector>

#include "mvpc_testbed/health/level.h"
#include "mvpc_testbed/health/stamp_check.h"

namespace mvpc::ros_adapters {

using diagnostic_updater::DiagnosticStatusWrapper;

// A node's diagnostic_updater, published every ~diagnostic_period s of ROS time (the
// updater's own parameter, default 1 s) with the host name as hardware id: on the testbed
// it says which PC a status comes from. Tasks are added to updater(). `private_nh` holds
// that parameter and names the statuses' prefix: a nodelet passes its own, since "~" is its
// manager's.
// The updater's private parameters (refuseUnknownParams).
inline const std::vector<std::string> kDiagnosticsParams = {"diagnostic_period"};

class NodeDiagnostics {
 public:
  explicit NodeDiagnostics(ros::NodeHandle& nh,
                           const ros::NodeHandle& private_nh = ros::NodeHandle("~"));
  diagnostic_updater::Updater& updater() { return updater_; }

 private:
  diagnostic_updater::Updater updater_;
  ros::Timer timer_;
};

// Sets (or merges into) a status's summary from a health level.
void summarise(DiagnosticStatusWrapper& status, health::Level level, const std::string& message);
void mergeSummary(DiagnosticStatusWrapper& status, health::Level level, const std::string& message);
void summarisef(DiagnosticStatusWrapper& status, health::Level level, const char* format, ...)
    __attribute__((format(printf, 3, 4)));

// What a node does with a message stamped in the future beyond the tolerance.
enum class FutureStamps {
  kUse,   // only report it (a node that passes the stamp on for others to check)
  kDrop,  // drop the message: a stamp ahead of this clock would blind the node's own
          // timeouts (a pose "from the future" never goes stale)
};

// The stamp check of one stream of incoming messages (a robot's poses, a camera's
// frames), on this node's ROS clock. Each bad stamp is warned of, at most every 2 s per
// stream (a shared throttle would let one robot's warnings hide another's).
class StampMonitor {
 public:
  StampMonitor(std::string stream, const health::StampCheckSettings& settings, FutureStamps future);
  // False when the message is to be dropped (FutureStamps::kDrop and a future stamp).
  bool accept(const ros::Time& stamp);
  // Merges the check's level and message (prefixed with the stream) into `status` and
  // adds its counters as values.
  void report(DiagnosticStatusWrapper& status) const;

 private:
  std::string stream_;
  health::StampCheck check_;
  FutureStamps future_;
  ros::WallTime last_warning_;
};

// ~latency_budget and ~future_tolerance (s; unset: the node's defaults, in `defaults`).
inline const std::vector<std::string> kStampCheckParams = {"latency_budget", "future_tolerance"};
// Throws ParameterError naming the parameter.
health::StampCheckSettings loadStampCheckSettings(const ros::NodeHandle& pnh,
                                                  health::StampCheckSettings defaults);

}  // namespace mvpc::ros_adapters
