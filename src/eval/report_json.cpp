#include "mvpc_testbed/eval/report_json.h"

#include <algorithm>
#include <cmath>

namespace mvpc::eval {

void putNumber(Json* object, const std::string& key, std::optional<double> value,
               const std::string& why_missing) {
  if (value && std::isfinite(*value)) {
    (*object)[key] = *value;
  } else {
    (*object)[key] = nullptr;
    (*object)[key + "_reason"] = why_missing;
  }
}

namespace {

constexpr double kDegrees = 180.0 / M_PI;

// An error summary's RMS (scaled), or nothing without samples.
std::optional<double> rmsOf(const ErrorSummary& e, double scale = 1.0) {
  return e.samples > 0 ? std::optional<double>(e.rms * scale) : std::nullopt;
}
std::optional<double> maxOf(const ErrorSummary& e) {
  return e.samples > 0 ? std::optional<double>(e.max) : std::nullopt;
}

// The whole path every 2 cm, to 0.1 mm, for the plots.
Json pathPoints(const path::SplinePath& path) {
  Json points = Json::array();
  const double length = path.length();
  const int n = std::max(2, static_cast<int>(std::ceil(length / 0.02)) + 1);
  const auto rounded = [](double v) { return std::round(v * 1e4) / 1e4; };
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d q = path.position(length * k / (n - 1));
    points.push_back({rounded(q.x()), rounded(q.y())});
  }
  return points;
}

Json robotJson(const scenario::Robot& robot, const RobotReport& r, const std::string& actual) {
  const std::string no_samples = "no " + actual + " samples under a plan";
  const std::string no_localisation = "needs pose and ground_truth samples over the same time";
  Json j;
  j["id"] = r.robot_id;
  j["kind"] = scenario::kindName(robot);  // real | virtual, as the scenario marks it
  j["samples"] = r.samples.size();
  putNumber(&j, "arrival", r.arrival >= 0.0 ? std::optional<double>(r.arrival) : std::nullopt,
            robot.loop ? "a loop robot does not arrive" : "not seen at rest at its goal");
  putNumber(&j, "position_rmse", rmsOf(r.position), no_samples);
  putNumber(&j, "position_max", maxOf(r.position), no_samples);
  putNumber(&j, "along_rmse", rmsOf(r.along), no_samples);
  putNumber(&j, "cross_rmse", rmsOf(r.cross), no_samples);
  putNumber(&j, "heading_rmse_deg", rmsOf(r.heading, kDegrees), no_samples);
  putNumber(&j, "localisation_rmse", rmsOf(r.localisation_position), no_localisation);
  putNumber(&j, "localisation_heading_rmse_deg", rmsOf(r.localisation_heading, kDegrees),
            no_localisation);
  j["localisation_samples"] = r.localisation_position.samples;
  j["plans"] = r.plans;
  j["fallbacks"] = r.fallbacks;
  j["late_plans"] = r.late_plans;
  putNumber(&j, "max_lateness", r.max_lateness);
  Json by_step = Json::object();
  for (const auto& [step, e] : r.position_by_step)
    putNumber(&by_step, std::to_string(step), rmsOf(e), no_samples);
  j["rmse_by_step"] = by_step;
  j["loop"] = robot.loop;
  j["path"] = pathPoints(robot.path);
  return j;
}

Json auditJson(const RunAudit& a) {
  Json j;
  j["audited"] = a.audited;
  if (a.audited) {
    putNumber(&j, "from", a.from);
    putNumber(&j, "to", a.to);
    putNumber(&j, "min_pair_distance", a.measured.min_pair_distance);
    j["closest_pair"] = {a.measured.closest_a, a.measured.closest_b};
    putNumber(&j, "closest_time", a.measured.closest_time);
    putNumber(&j, "time_short", a.time_short);
    Json by_robot = Json::object();
    for (const auto& [id, t] : a.time_short_by_robot) putNumber(&by_robot, std::to_string(id), t);
    j["time_short_by_robot"] = by_robot;
    j["step_instants"] = a.measured.step_instants;
    j["step_instants_short"] = a.measured.connectivity_violations;
    // -inf when no robot needs a neighbour.
    putNumber(&j, "worst_link_gap", a.worst_link_gap, "n_conn is 0: no link is needed");
  }
  j["plans"] = a.plans;
  j["fallbacks"] = a.fallbacks;
  j["late_plans"] = a.late_plans;
  putNumber(&j, "max_lateness", a.max_lateness);
  return j;
}

}  // namespace

Json runReportJson(const scenario::Scenario& scenario, const RunReport& report,
                   const ReportSource& source) {
  const scenario::PlannerSettings& p = scenario.planner;
  Json j;
  j["bag"] = source.bags.empty() ? std::string() : source.bags.front();
  j["parts"] = source.bags;
  j["scenario"] = scenario.name;
  j["actual"] = source.actual;
  putNumber(&j, "epoch", source.epoch);
  putNumber(&j, "actual_from", source.first, "no actual samples under a plan");
  putNumber(&j, "actual_to", source.last, "no actual samples under a plan");
  putNumber(&j, "dt", p.dt);
  putNumber(&j, "d_safe", p.d_safe);
  putNumber(&j, "eta_d", p.eta_d);
  j["n_conn"] = p.n_conn;
  j["arena"] = {{"width", scenario.arena.width}, {"height", scenario.arena.height}};
  Json robots = Json::array();
  for (const RobotReport& r : report.robots)
    robots.push_back(robotJson(scenario.robot(r.robot_id), r, source.actual));
  j["robots"] = robots;
  j["audit"] = auditJson(report.audit);
  j["warnings"] = report.warnings;
  return j;
}

}  // namespace mvpc::eval
