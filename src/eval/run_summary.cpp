#include "mvpc_testbed/eval/run_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "mvpc_testbed/eval/statistics.h"

namespace mvpc::eval {

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kComplete:
      return "complete";
    case Outcome::kIncomplete:
      return "incomplete";
    case Outcome::kUnsolvable:
      return "unsolvable";
  }
  return "?";
}

int PlannerCounts::fallbacksOutOfTime() const {
  return static_cast<int>(std::count_if(fallbacks.begin(), fallbacks.end(),
                                        [](const FallbackRecord& f) { return f.out_of_time; }));
}

Outcome outcomeOf(const AuditResult& audit, const PlannerCounts& planner) {
  if (audit.all_arrived) return Outcome::kComplete;
  return planner.deadlock.empty() ? Outcome::kIncomplete : Outcome::kUnsolvable;
}

int totalViolations(const AuditResult& a) {
  return a.safety_violations + a.connectivity_violations + a.speed_violations +
         a.acceleration_violations + a.turn_rate_violations + a.goal_overrun_violations;
}

namespace {

constexpr const char* kNoGoals = "every robot is on a loop: none has a goal";
constexpr const char* kNoPair = "fewer than two robots";

// One number in a printf pattern.
std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

bool anyGoal(const scenario::Scenario& sc) {
  return std::any_of(sc.robots.begin(), sc.robots.end(),
                     [](const scenario::Robot& r) { return !r.loop; });
}

// Open-path robots that never arrived.
std::vector<int> notArrived(const scenario::Scenario& sc, const AuditResult& a) {
  std::vector<int> ids;
  for (const scenario::Robot& r : sc.robots)
    if (!r.loop && a.arrival_time.count(r.id) == 0) ids.push_back(r.id);
  return ids;
}

std::string incompleteReason(long steps) {
  return "not every robot reached its goal within the step limit (" + std::to_string(steps) +
         " steps)";
}

void putPeak(Json* j, const std::string& key, const LimitPeak& p, const std::string& why_missing) {
  if (p.robot < 0) {
    (*j)[key] = nullptr;
    (*j)[key + "_reason"] = why_missing;
    return;
  }
  Json peak;
  putNumber(&peak, "value", p.value);
  putNumber(&peak, "limit", p.limit);
  putNumber(&peak, "ratio", p.ratio());
  peak["robot"] = p.robot;
  putNumber(&peak, "time", p.time);
  (*j)[key] = peak;
}

Json timesJson(const std::vector<double>& ms) {
  Json j;
  putNumber(&j, "median", percentile(ms, 0.5));
  putNumber(&j, "p99", percentile(ms, 0.99));
  putNumber(&j, "max", largest(ms));
  return j;
}

// "1.250 x s_max (robot 2 at 4.5 s)", or "-" when nothing was sampled.
std::string peakText(const LimitPeak& p, const char* unit) {
  if (p.robot < 0) return "-";
  return format("%.3f x ", p.ratio()) + unit + " (robot " + std::to_string(p.robot) +
         format(" at %.1f s)", p.time);
}

}  // namespace

Json runSummaryJson(const scenario::Scenario& sc, const RunSummary& summary) {
  const AuditResult& a = summary.audit;
  const PlannerCounts& p = summary.planner;
  Json js;
  js["scenario"] = sc.name;
  js["robots"] = sc.robots.size();
  js["n_conn"] = sc.planner.n_conn;
  putNumber(&js, "d_safe", sc.planner.d_safe);
  putNumber(&js, "eta_d", sc.planner.eta_d);
  putNumber(&js, "dt", sc.planner.dt);
  js["horizon"] = sc.planner.horizon;
  js["outcome"] = toString(summary.outcome);
  js["steps"] = p.steps;
  putNumber(&js, "completion_time",
            a.completion_time >= 0.0 ? std::optional<double>(a.completion_time) : std::nullopt,
            a.all_arrived ? kNoGoals : incompleteReason(p.steps));
  Json arrivals = Json::object();
  for (const auto& [id, t] : a.arrival_time) arrivals[std::to_string(id)] = t;
  js["arrival_times"] = arrivals;
  js["not_arrived"] = notArrived(sc, a);
  putNumber(&js, "min_pair_distance", a.min_pair_distance, kNoPair);
  if (a.closest_a >= 0) {
    js["closest_pair"] = {a.closest_a, a.closest_b};
    putNumber(&js, "closest_time", a.closest_time);
  }
  js["safety_violations"] = a.safety_violations;
  js["connectivity_violations"] = a.connectivity_violations;
  js["speed_violations"] = a.speed_violations;
  js["acceleration_violations"] = a.acceleration_violations;
  js["turn_rate_violations"] = a.turn_rate_violations;
  js["goal_overrun_violations"] = a.goal_overrun_violations;
  js["violations"] = totalViolations(a);
  Json worst;
  const std::string nothing = "no step was run";
  putPeak(&worst, "speed", a.peak_speed, nothing);
  putNumber(&worst, "min_speed", a.min_speed, nothing);
  putPeak(&worst, "acceleration", a.peak_acceleration, nothing);
  putPeak(&worst, "turn_rate", a.peak_turn_rate, nothing);
  putPeak(&worst, "progress", a.peak_progress, anyGoal(sc) ? nothing : kNoGoals);
  js["worst"] = worst;
  js["fallbacks"] = p.fallbacks.size();
  js["fallbacks_out_of_time"] = p.fallbacksOutOfTime();
  js["fallbacks_infeasible"] = p.fallbacksInfeasible();
  Json records = Json::array();
  for (const FallbackRecord& f : p.fallbacks) {
    records.push_back({{"step", f.step},
                       {"robot", f.robot},
                       {"for", f.out_of_time ? "time" : "infeasibility"},
                       {"why", f.why}});
  }
  js["fallback_list"] = records;
  js["branch_and_bound_solves"] = p.branch_and_bound;
  js["reordered_rounds"] = p.reordered_rounds;
  js["reorder_helped"] = p.reorder_helped;
  js["deadlocks_detected"] = p.deadlocks_detected;
  js["deadlocks_resolved"] = p.deadlocks_resolved;
  Json stuck = Json::array();
  for (const DeadlockRecord& d : p.deadlock)
    stuck.push_back({{"robot", d.robot}, {"since_step", d.since_step}, {"waits", d.waits}});
  js["deadlock"] = stuck;
  js["robot_solves"] = p.robot_solves;
  js["solve_ms"] = timesJson(p.solve_ms);
  js["round_ms"] = timesJson(p.round_ms);
  return js;
}

void printSummary(std::ostream& out, const scenario::Scenario& sc, const RunSummary& summary) {
  const AuditResult& a = summary.audit;
  const PlannerCounts& p = summary.planner;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "scenario %s: %zu robots, n_conn %d, d_safe %.3g m, eta_d %.3f m, dt %.3g s, H %d\n",
      sc.name.c_str(), sc.robots.size(), sc.planner.n_conn, sc.planner.d_safe, sc.planner.eta_d,
      sc.planner.dt, sc.planner.horizon);
  out << line << "outcome " << toString(summary.outcome) << ": ";
  if (a.completion_time >= 0.0) {
    out << format("completion time %.1f s", a.completion_time);
  } else if (a.all_arrived) {
    out << kNoGoals << ", no completion time";
  } else {
    out << (summary.outcome == Outcome::kUnsolvable
                ? "every robot not at its goal is stuck; not at the goal:"
                : "the steps ran out; not at the goal:");
    for (int id : notArrived(sc, a)) out << ' ' << id;
  }
  out << " (" << p.steps << " steps)\narrival:";
  for (const scenario::Robot& r : sc.robots) {
    const auto it = a.arrival_time.find(r.id);
    out << ' ' << r.id << ':'
        << (r.loop                       ? "loop"
            : it == a.arrival_time.end() ? "-"
                                         : format("%.0fs", it->second));
  }
  out << "\nmin pair distance ";
  if (std::isfinite(a.min_pair_distance)) {
    std::snprintf(line, sizeof line, "%.4f m (robots %d-%d at %.1f s; d_safe %.3g)\n",
                  a.min_pair_distance, a.closest_a, a.closest_b, a.closest_time, sc.planner.d_safe);
    out << line;
  } else {
    out << "- (" << kNoPair << ")\n";
  }
  out << "safety violations " << a.safety_violations << ", connectivity violations "
      << a.connectivity_violations << " (robot-steps)\n"
      << "limit violations (robot-steps): speed " << a.speed_violations << ", acceleration "
      << a.acceleration_violations << ", turn rate " << a.turn_rate_violations << ", u > U "
      << a.goal_overrun_violations << "\n"
      << "worst: speed " << peakText(a.peak_speed, "s_max") << ", acceleration "
      << peakText(a.peak_acceleration, "its bound") << ", turn rate "
      << peakText(a.peak_turn_rate, "omega_max") << ", u " << peakText(a.peak_progress, "U") << "\n"
      << "fallbacks " << p.fallbacks.size() << " (for lack of time " << p.fallbacksOutOfTime()
      << ", infeasible " << p.fallbacksInfeasible() << "), branch-and-bound solves "
      << p.branch_and_bound << ", re-ordered rounds " << p.reordered_rounds << " (helped "
      << p.reorder_helped << ")\n";
  // The first few fallbacks with their reasons; all of them are in the JSON.
  constexpr std::size_t kListed = 10;
  for (std::size_t i = 0; i < std::min(kListed, p.fallbacks.size()); ++i) {
    const FallbackRecord& f = p.fallbacks[i];
    out << "  fallback: step " << f.step << " robot " << f.robot << " ("
        << (f.out_of_time ? "time" : "infeasible") << "): " << f.why << "\n";
  }
  if (p.fallbacks.size() > kListed)
    out << "  ... " << p.fallbacks.size() - kListed << " more fallbacks (--json lists all)\n";
  out << "deadlocks detected " << p.deadlocks_detected << ", resolved " << p.deadlocks_resolved
      << "\n";
  for (const DeadlockRecord& d : p.deadlock) {
    out << "  stuck: robot " << d.robot << " since step " << d.since_step << ":";
    if (d.waits.empty()) out << " nothing the planner can name holds it";
    for (std::size_t w = 0; w < d.waits.size(); ++w) out << (w == 0 ? " " : "; ") << d.waits[w];
    out << "\n";
  }
  std::snprintf(line, sizeof line,
                "solve ms: median %.2f  p99 %.2f  max %.2f  (%d robot solves); round ms: median "
                "%.2f  p99 %.2f\n",
                percentile(p.solve_ms, 0.5), percentile(p.solve_ms, 0.99), largest(p.solve_ms),
                p.robot_solves, percentile(p.round_ms, 0.5), percentile(p.round_ms, 0.99));
  out << line;
}

namespace {
constexpr const char* kRowFormat = "%-10s %8s %6s %6s %6s %6s %6s %6s %7s %7s %6s %6s %9s %9s %9s";
}  // namespace

std::string summaryRowHeader(int line) {
  char text[256];
  if (line == 0) {
    std::snprintf(text, sizeof text, kRowFormat, "outcome", "complete", "safety", "conn", "speed",
                  "accel", "turn", "u>U", "fb_time", "fb_inf", "dl", "dl_ok", "solve_med",
                  "solve_p99", "round_p99");
  } else {
    std::snprintf(text, sizeof text, kRowFormat, "", "s", "", "", "", "", "", "", "", "", "", "",
                  "ms", "ms", "ms");
  }
  return text;
}

std::string summaryRow(const RunSummary& summary) {
  const AuditResult& a = summary.audit;
  const PlannerCounts& p = summary.planner;
  const auto n = [](long v) { return std::to_string(v); };
  const auto ms = [](double v) { return format("%.2f", v); };
  char text[256];
  std::snprintf(text, sizeof text, kRowFormat, toString(summary.outcome),
                a.completion_time >= 0.0 ? format("%.1f", a.completion_time).c_str() : "-",
                n(a.safety_violations).c_str(), n(a.connectivity_violations).c_str(),
                n(a.speed_violations).c_str(), n(a.acceleration_violations).c_str(),
                n(a.turn_rate_violations).c_str(), n(a.goal_overrun_violations).c_str(),
                n(p.fallbacksOutOfTime()).c_str(), n(p.fallbacksInfeasible()).c_str(),
                n(p.deadlocks_detected).c_str(), n(p.deadlocks_resolved).c_str(),
                ms(percentile(p.solve_ms, 0.5)).c_str(), ms(percentile(p.solve_ms, 0.99)).c_str(),
                ms(percentile(p.round_ms, 0.99)).c_str());
  return text;
}

}  // namespace mvpc::eval
