// Stamp checks on incoming messages: a stamp ahead of the receiver's clock, or one older
// than the latency budget on arrival, is the symptom of testbed PCs whose clocks are not
// synchronised (or of a network or a node falling behind). Pure logic: the caller passes
// the stamp and its own clock's time (s), and publishes the report.
#pragma once

#include <limits>
#include <string>

#include "mvpc_testbed/health/level.h"

namespace mvpc::health {

struct StampCheckSettings {
  // s: a stamp up to this far ahead of the receiver's clock is still right. In simulation
  // the receiver's clock is the last /clock message it handled, which lags the poses'
  // stamps by up to 0.21 s on a loaded machine (measured, 2 cores); on hardware a clock
  // this far ahead delays a pose watchdog's stop by less than the follower's pose_timeout.
  double future_tolerance = 0.25;
  // s: a message older than this on arrival is late. A localised pose is a frame's
  // capture, transport and detection old (about 0.1 s after a full-frame scan).
  double latency_budget = 0.2;
  // s: a future or late stamp keeps the report at WARN this long, so that one bad message
  // is seen by a diagnostics aggregator publishing once a second.
  double warn_hold = 5.0;
};

enum class StampVerdict { kOk, kFuture, kLate };
const char* toString(StampVerdict verdict);

struct StampReport {
  Level level = Level::kOk;
  std::string message;
  long checked = 0, future = 0, late = 0;  // messages since the start
  // s, receive time minus stamp of the latest message (negative: ahead); NaN: none yet.
  double latest_age = std::numeric_limits<double>::quiet_NaN();
};

class StampCheck {
 public:
  explicit StampCheck(const StampCheckSettings& settings) : settings_(settings) {}

  // Classifies the stamp of a message received at `now` (both s on the receiver's clock):
  // future when more than future_tolerance ahead, late when older than latency_budget;
  // a stamp exactly at either limit is ok.
  StampVerdict check(double stamp, double now);

  // WARN while a future or a late stamp arrived within warn_hold before `now`, the
  // message saying by how much (the latest of each kind); OK otherwise.
  StampReport report(double now) const;

  const StampCheckSettings& settings() const { return settings_; }

 private:
  struct LastBad {
    double at = -std::numeric_limits<double>::infinity();  // receive time
    double age = 0.0;                                      // receive time minus stamp
  };
  bool recent(const LastBad& bad, double now) const { return now - bad.at <= settings_.warn_hold; }

  StampCheckSettings settings_;
  long checked_ = 0, future_ = 0, late_ = 0;
  double latest_age_ = std::numeric_limits<double>::quiet_NaN();
  LastBad last_future_, last_late_;
};

}  // namespace mvpc::health
