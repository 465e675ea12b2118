#include "node_diagnostics.h"

#include <ros/network.h>
#include <ros/ros.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "node_params.h"

namespace mvpc::ros_adapters {

NodeDiagnostics::NodeDiagnostics(ros::NodeHandle& nh, const ros::NodeHandle& private_nh)
    : updater_(nh, private_nh, private_nh.getNamespace()) {
  updater_.setHardwareID(ros::network::getHost());
  // force_update: a timer as long as the period would otherwise skip every other update.
  timer_ = nh.createTimer(ros::Duration(updater_.getPeriod()),
                          [this](const ros::TimerEvent&) { updater_.force_update(); });
}

void summarise(DiagnosticStatusWrapper& status, health::Level level, const std::string& message) {
  status.summary(static_cast<unsigned char>(level), message);
}

void summarisef(DiagnosticStatusWrapper& status, health::Level level, const char* format, ...) {
  char message[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, sizeof message, format, args);
  va_end(args);
  summarise(status, level, message);
}

void mergeSummary(DiagnosticStatusWrapper& status, health::Level level,
                  const std::string& message) {
  status.mergeSummary(static_cast<unsigned char>(level), message);
}

StampMonitor::StampMonitor(std::string stream, const health::StampCheckSettings& settings,
                           FutureStamps future)
    : stream_(std::move(stream)), check_(settings), future_(future) {}

bool StampMonitor::accept(const ros::Time& stamp) {
  if (ros::Time::now().isZero()) return true;  // no /clock yet: nothing to compare with
  const double now = ros::Time::now().toSec();
  const health::StampVerdict verdict = check_.check(stamp.toSec(), now);
  const bool drop = verdict == health::StampVerdict::kFuture && future_ == FutureStamps::kDrop;
  const ros::WallTime wall = ros::WallTime::now();
  if (verdict != health::StampVerdict::kOk && (wall - last_warning_).toSec() >= 2.0) {
    last_warning_ = wall;
    ROS_WARN("%s: %s: %s%s", ros::this_node::getName().c_str(), stream_.c_str(),
             check_.report(now).message.c_str(), drop ? "; dropped" : "");
  }
  return !drop;
}

void StampMonitor::report(DiagnosticStatusWrapper& status) const {
  const health::StampReport r = check_.report(ros::Time::now().toSec());
  if (r.level != health::Level::kOk) mergeSummary(status, r.level, stream_ + ": " + r.message);
  status.add(stream_ + ": stamps checked", r.checked);
  status.add(stream_ + ": stamps in the future", r.future);
  status.add(stream_ + ": stamps late", r.late);
  if (!std::isnan(r.latest_age)) status.addf(stream_ + ": latest age (s)", "%.3f", r.latest_age);
}

health::StampCheckSettings loadStampCheckSettings(const ros::NodeHandle& pnh,
                                                  health::StampCheckSettings defaults) {
  defaults.latency_budget =
      loadBoundedParam(pnh, "latency_budget", defaults.latency_budget, 1e-3, 60.0);
  defaults.future_tolerance =
      loadBoundedParam(pnh, "future_tolerance", defaults.future_tolerance, 0.0, 60.0);
  return defaults;
}

}  // namespace mvpc::ros_adapters
