// Which clock a sim_node keeps, and the time settings it refuses. A sim_node that simulates
// the whole fleet may be the run's clock source (sim time, /clock, at any rate). One that
// simulates part of it is in a mixed run (launch/mixed.launch): the other robots are real,
// or another process's, and real robots cannot be sped up or follow a simulated clock, so
// the run keeps wall time at rate 1.
#pragma once

#include <optional>
#include <string>

namespace mvpc::run {

enum class RunClock {
  kSimTime,   // /use_sim_time: the sim_node publishes /clock and runs at its rate
  kWallTime,  // the wall clock, at rate 1: no /clock; stamps are wall times
};

struct TimeSetting {
  bool use_sim_time = false;  // /use_sim_time
  double rate = 1.0;          // sim s per wall s (the sim_node's ~rate)
  bool whole_fleet = true;    // the sim_node simulates every robot of the scenario
};

// A refused setting: the parameter at fault ("use_sim_time" or "rate") and why.
struct TimeSettingProblem {
  std::string parameter;
  std::string what;
};

// Refused: part of the fleet on sim time, and wall time at a rate other than 1.
std::optional<TimeSettingProblem> checkTimeSetting(const TimeSetting& setting);

// The clock of an accepted setting.
inline RunClock runClock(const TimeSetting& setting) {
  return setting.use_sim_time ? RunClock::kSimTime : RunClock::kWallTime;
}

}  // namespace mvpc::run
