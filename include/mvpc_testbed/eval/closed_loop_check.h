// What a closed-loop run must show (issue 15, item 8), decided from its report (run_report.h,
// made from the simulator's ground truth by `rmse_report --actual ground_truth --check`):
// every robot with a goal arrives, no pair of robots comes closer than d_safe, and at every
// step instant every robot has n_conn others within eta_d. The followers track their plans
// to within a few centimetres, so both distances may be given a tracking tolerance: a pair
// closer than d_safe - tolerance is a safety violation, and connectivity is counted within
// eta_d + ReportSettings::connectivity_tolerance (applied when the report is made).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mvpc_testbed/eval/report_json.h"
#include "mvpc_testbed/eval/run_report.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

struct ClosedLoopCheck {
  int robots_with_goal = 0;       // loop robots have none and are not counted
  std::vector<int> not_arrived;   // robots with a goal not seen at rest at it
  bool audited = false;           // the report has a constraint audit
  double safety_tolerance = 0.0;  // m below d_safe still accepted
  // Pairs (a < b) that came closer than d_safe - safety_tolerance at some audit sample.
  std::vector<std::pair<int, int>> unsafe_pairs;
  double min_pair_distance = 0.0;   // m (audited only)
  int connectivity_shortfalls = 0;  // (robot, step instant) pairs short of n_conn
  int step_instants = 0;
  double worst_position_rmse = -1.0;  // m, over the robots with samples; -1: none
  int worst_rmse_robot = -1;

  int arrived() const { return robots_with_goal - static_cast<int>(not_arrived.size()); }
  bool passed() const {
    return not_arrived.empty() && audited && unsafe_pairs.empty() && connectivity_shortfalls == 0;
  }
};

ClosedLoopCheck checkClosedLoop(const scenario::Scenario& scenario, const RunReport& report,
                                double safety_tolerance);

// One line: PASS or FAIL, then arrivals, safety, connectivity and the worst RMSE, each
// failure naming the robots or pairs.
std::string checkLine(const scenario::Scenario& scenario, const ClosedLoopCheck& check);

// The check in summary.json ("check"): the same figures, "passed" first.
Json checkJson(const ClosedLoopCheck& check);

}  // namespace mvpc::eval
