#include "mvpc_testbed/eval/closed_loop_check.h"

#include <cstdio>
#include <set>

namespace mvpc::eval {

ClosedLoopCheck checkClosedLoop(const scenario::Scenario& scenario, const RunReport& report,
                                double safety_tolerance) {
  ClosedLoopCheck check;
  check.safety_tolerance = safety_tolerance;
  for (const RobotReport& r : report.robots) {
    if (!scenario.robot(r.robot_id).loop) {
      ++check.robots_with_goal;
      if (r.arrival < 0.0) check.not_arrived.push_back(r.robot_id);
    }
    if (r.position.samples > 0 && r.position.rms > check.worst_position_rmse) {
      check.worst_position_rmse = r.position.rms;
      check.worst_rmse_robot = r.robot_id;
    }
  }
  const RunAudit& audit = report.audit;
  check.audited = audit.audited;
  if (!audit.audited) return check;
  check.min_pair_distance = audit.measured.min_pair_distance;
  check.connectivity_shortfalls = audit.measured.connectivity_violations;
  check.step_instants = audit.measured.step_instants;
  const double limit = scenario.planner.d_safe - safety_tolerance;
  const PairDistances& series = audit.pair_distances;
  std::set<std::size_t> unsafe;
  for (const std::vector<double>& sample : series.distance)
    for (std::size_t p = 0; p < sample.size(); ++p)
      if (sample[p] < limit) unsafe.insert(p);
  for (std::size_t p : unsafe) check.unsafe_pairs.push_back(series.pairs.at(p));
  return check;
}

namespace {

std::string idList(const std::vector<int>& ids) {
  std::string text;
  for (int id : ids) text += (text.empty() ? "" : ",") + std::to_string(id);
  return text;
}

}  // namespace

std::string checkLine(const scenario::Scenario& scenario, const ClosedLoopCheck& check) {
  std::string line = check.passed() ? "PASS" : "FAIL";
  char part[200];
  std::snprintf(part, sizeof part, "  arrived %d/%d", check.arrived(), check.robots_with_goal);
  line += part;
  if (!check.not_arrived.empty()) line += " (not: " + idList(check.not_arrived) + ")";
  if (!check.audited) return line + "  no constraint audit (no common ground truth)";
  std::snprintf(part, sizeof part, "  safety %zu pair(s) < d_safe %.3f - %.3f m (min %.4f m)",
                check.unsafe_pairs.size(), scenario.planner.d_safe, check.safety_tolerance,
                check.min_pair_distance);
  line += part;
  for (std::size_t i = 0; i < check.unsafe_pairs.size(); ++i)
    line += (i == 0 ? " [" : ",") + std::to_string(check.unsafe_pairs[i].first) + "-" +
            std::to_string(check.unsafe_pairs[i].second) +
            (i + 1 == check.unsafe_pairs.size() ? "]" : "");
  std::snprintf(part, sizeof part, "  connectivity %d shortfall(s) / %d step instants (n_conn %d)",
                check.connectivity_shortfalls, check.step_instants, scenario.planner.n_conn);
  line += part;
  if (check.worst_rmse_robot >= 0) {
    std::snprintf(part, sizeof part, "  rmse max %.4f m (robot %d)", check.worst_position_rmse,
                  check.worst_rmse_robot);
    line += part;
  }
  return line;
}

Json checkJson(const ClosedLoopCheck& check) {
  Json j;
  j["passed"] = check.passed();
  j["robots_with_goal"] = check.robots_with_goal;
  j["arrived"] = check.arrived();
  j["not_arrived"] = check.not_arrived;
  j["audited"] = check.audited;
  j["safety_tolerance"] = check.safety_tolerance;
  Json pairs = Json::array();
  for (const auto& [a, b] : check.unsafe_pairs) pairs.push_back({a, b});
  j["unsafe_pairs"] = pairs;
  if (check.audited) putNumber(&j, "min_pair_distance", check.min_pair_distance);
  j["connectivity_shortfalls"] = check.connectivity_shortfalls;
  j["step_instants"] = check.step_instants;
  putNumber(
      &j, "worst_position_rmse",
      check.worst_rmse_robot >= 0 ? std::optional<double>(check.worst_position_rmse) : std::nullopt,
      "no robot has samples under a plan");
  return j;
}

}  // namespace mvpc::eval
