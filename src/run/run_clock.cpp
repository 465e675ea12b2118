#include "mvpc_testbed/run/run_clock.h"

#include <cstdio>

namespace mvpc::run {

std::optional<TimeSettingProblem> checkTimeSetting(const TimeSetting& setting) {
  if (setting.use_sim_time && !setting.whole_fleet)
    return TimeSettingProblem{
        "use_sim_time",
        "is true, but this simulator has only part of the fleet: a mixed run (real robots, or "
        "another process's) keeps wall time at rate 1, real robots cannot follow a simulated "
        "clock; set /use_sim_time false"};
  if (!setting.use_sim_time && setting.rate != 1.0) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "= %g, but on wall time (/use_sim_time false, as in a mixed run) the "
                  "simulation runs at rate 1: real robots cannot be sped up",
                  setting.rate);
    return TimeSettingProblem{"rate", what};
  }
  return std::nullopt;
}

}  // namespace mvpc::run
