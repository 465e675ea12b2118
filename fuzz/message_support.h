// Shared by the message targets in fuzz/: numbers decoded from the input (raw IEEE bits
// some of the time, so NaN, infinities and extremes appear), the scenario the consumers
// run on, and the property every accepted message must keep: no robot command that is
// non-finite or beyond the robot's limits.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <ros/time.h>

#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

namespace mvpc::fuzz {

// The input's next 8 bytes as a double, bit for bit (missing bytes are zero).
inline double rawDouble(FuzzedDataProvider& in) {
  uint8_t bytes[sizeof(double)] = {};
  in.ConsumeData(bytes, sizeof bytes);
  double v = 0.0;
  std::memcpy(&v, bytes, sizeof v);
  return v;
}

// Mostly a plausible number in [lo, hi]; one time in four any bit pattern.
inline double number(FuzzedDataProvider& in, double lo, double hi) {
  return in.ConsumeIntegralInRange<int>(0, 3) == 0 ? rawDouble(in)
                                                   : in.ConsumeFloatingPointInRange(lo, hi);
}

// A tick time of the follower's clock: mostly within [around + lo, around + hi], one time
// in four any ros::Time (whole seconds and nanoseconds, so never NaN: the node's clock is a
// ros::Time, from the wall or from /clock).
inline double clockTime(FuzzedDataProvider& in, double around, double lo, double hi) {
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0)
    return in.ConsumeIntegral<uint32_t>() +
           1e-9 * in.ConsumeIntegralInRange<uint32_t>(0, 999999999);
  return around + in.ConsumeFloatingPointInRange(lo, hi);
}

// `seconds` as a ros::Time, false outside what one can hold (ros::Time would throw).
inline bool rosTime(double seconds, ros::Time* t) {
  if (!(seconds >= 0.0 && seconds < 4294967295.0)) return false;
  t->fromSec(seconds);
  return true;
}

// The shipped five-robot scenario (MVPC_FUZZ_SCENARIO), loaded once.
inline const scenario::Scenario& fiveRobots() {
  static const scenario::Scenario s = scenario::loadScenario(MVPC_FUZZ_SCENARIO);
  return s;
}

// One of the scenario's robots, chosen by the input.
inline const scenario::Robot& anyRobot(FuzzedDataProvider& in) {
  const scenario::Scenario& sc = fiveRobots();
  return sc.robots[in.ConsumeIntegralInRange<size_t>(0, sc.robots.size() - 1)];
}

// The property: abort (a crash libFuzzer reports) on a command that is not finite, beyond
// the follower's limits (the robot's scenario limits times the feedback margin), or not
// exactly zero while not tracking.
inline void checkCommand(const control::FollowerOutput& out, const control::FollowerSettings& s,
                         double now) {
  const bool tracking = out.status == control::FollowerStatus::kTracking;
  const bool ok = std::isfinite(out.v) && std::isfinite(out.w) && out.v >= 0.0 &&
                  out.v <= s.v_max && std::abs(out.w) <= s.w_max &&
                  (tracking || (out.v == 0.0 && out.w == 0.0));
  if (!ok) {
    std::fprintf(stderr, "bad command at t=%.17g: v=%.17g w=%.17g (status %s, limits %g %g)\n", now,
                 out.v, out.w, control::toString(out.status), s.v_max, s.w_max);
    std::abort();
  }
}

// A few control ticks at input-chosen times around `around` (see clockTime), each command
// checked.
inline void tickAndCheck(FuzzedDataProvider& in, control::TrajectoryFollower& follower,
                         double around, double lo, double hi) {
  constexpr int kTicks = 6;
  for (int tick = 0; tick < kTicks && in.remaining_bytes() > 0; ++tick) {
    const double now = clockTime(in, around, lo, hi);
    checkCommand(follower.update(now), follower.settings(), now);
  }
}

}  // namespace mvpc::fuzz
