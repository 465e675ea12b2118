// rmse_report RUN.bag [PART.bag ...] [--out DIR] [--actual pose|ground_truth] [--from T]
//             [--to T] [--scenario FILE] [--tolerance M] [--check] [--no-plots]
// Tracking RMSE and constraint audit of a recorded run (launch/record.launch), without a
// roscore: reads every robot's plan, pose and ground_truth, the latched /scenario and
// /run_epoch with the rosbag API, and writes into DIR (default: <bag stem>_report next to
// the bag) summary.md (a table to paste into a paper), summary.json, robot_<id>.csv time
// series, robot_<id>_desired.tum / _actual.tum (TUM format, the bag's clock, for evo),
// pairs.csv, and PNG plots through scripts/plot_report when matplotlib is there.
// --check: what a closed-loop run must show (eval/closed_loop_check.h: every robot arrives,
// no pair closer than d_safe - M, n_conn others within eta_d + M at every step instant;
// M = --tolerance, default 0) as a last line "check: PASS|FAIL ..." and in summary.json;
// exit status 3 when it fails.
// A bag whose recording was killed mid-write is reindexed (a copy, with `rosbag reindex`)
// and reported on as far as it goes, with a warning. A recording split into parts
// (rosbag record --split: record.launch split_seconds) is reported on as one run.
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <std_msgs/Time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "cli.h"
#include "mvpc_testbed/eval/closed_loop_check.h"
#include "mvpc_testbed/eval/report_json.h"
#include "mvpc_testbed/eval/run_report.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "plan_conversions.h"
#include "pose_conversions.h"
#include "scenario_conversions.h"

using namespace mvpc;
namespace fs = std::filesystem;

namespace {

void usage(std::ostream& out) {
  out << "usage: rmse_report RUN.bag [PART.bag ...] [--out DIR] [--actual pose|ground_truth]\n"
         "                   [--from T] [--to T] [--scenario FILE] [--tolerance M] [--check]\n"
         "                   [--no-plots]\n"
         "Tracking RMSE (desired from the plan in force at every actual pose) and constraint\n"
         "audit of a recorded run. Several bags: the parts of one split recording, in any\n"
         "order. T: seconds after the run's epoch. --scenario: for a bag without /scenario\n"
         "(it replaces the bag's). Writes DIR (default <first bag's stem>_report next to it):\n"
         "summary.md, summary.json, robot_<id>.csv, robot_<id>_desired.tum,\n"
         "robot_<id>_actual.tum, pairs.csv and PNG plots. --tolerance M: a link up to eta_d + M\n"
         "counts (default 0). --check: every robot arrived, no pair closer than d_safe - M,\n"
         "no connectivity shortfall at the step instants; a last line check: PASS|FAIL, and\n"
         "exit status 3 when it fails.\n";
}

void warn(const std::string& what) { std::cerr << "rmse_report: warning: " << what << "\n"; }

std::string quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// What the bag holds, as far as it could be read.
struct BagContents {
  eval::RunRecording recording;
  bool has_epoch = false;
  bool reindexed = false;  // read from a reindexed copy: the run may be cut short
  std::optional<ros_adapters::RecordedScenario> scenario;  // /scenario, either format
  double first_stamp = 0.0;  // s, the bag's clock: the first message read
  double last_stamp = 0.0;   // s, the bag's clock: the last message read
  long messages = 0;         // read on the topics used
  std::vector<std::string> warnings;
};

// Opens `file` for reading; a bag that cannot be opened as it is (an unindexed or cut-off
// recording) is reindexed into `scratch` and that copy is opened.
std::unique_ptr<rosbag::Bag> openBag(const std::string& file, const fs::path& scratch,
                                     bool* reindexed, std::vector<std::string>* warnings) {
  try {
    return std::make_unique<rosbag::Bag>(file, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    warnings->push_back(file +
                        " is not indexed (the recording was stopped without closing "
                        "the bag?): reading a reindexed copy");
  } catch (const rosbag::BagException& e) {
    warnings->push_back(file + " cannot be read as it is (" + e.what() +
                        "; cut off mid-write?): reading a reindexed copy");
  }
  *reindexed = true;
  fs::create_directories(scratch);
  const std::string command = "/usr/bin/rosbag reindex -q --output-dir " +
                              quoted(scratch.string()) + " " + quoted(file) + " > " +
                              quoted((scratch / "reindex.log").string()) + " 2>&1";
  const int status = std::system(command.c_str());
  const fs::path copy = scratch / fs::path(file).filename();
  if (status != 0 || !fs::exists(copy)) {
    std::ifstream log(scratch / "reindex.log");
    const std::string why((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    throw std::runtime_error("rosbag reindex of a copy of " + file + " failed: " + why);
  }
  return std::make_unique<rosbag::Bag>(copy.string(), rosbag::bagmode::Read);
}

void addPose(const rosbag::MessageInstance& m, std::vector<eval::TimedPose>* out, long* rejected) {
  const auto msg = m.instantiate<geometry_msgs::PoseStamped>();
  ros_adapters::PlanarPose pose;
  std::string error;
  if (!msg || !ros_adapters::fromPoseMsg(*msg, &pose, &error)) {
    ++*rejected;
    return;
  }
  out->push_back({msg->header.stamp.toSec(), pose});
}

BagContents readBag(const std::string& file, const fs::path& scratch) {
  BagContents bag_contents;
  const std::unique_ptr<rosbag::Bag> bag =
      openBag(file, scratch, &bag_contents.reindexed, &bag_contents.warnings);
  const std::regex robot_topic("/robot_([0-9]+)/(pose|plan|ground_truth)");
  std::map<std::string, long> rejected;  // by topic
  double last_read = 0.0;
  try {
    // Only the topics used: a bag with camera frames need not be decoded.
    rosbag::View view(*bag, [&robot_topic](const rosbag::ConnectionInfo* c) {
      return c->topic == "/scenario" || c->topic == "/run_epoch" ||
             std::regex_match(c->topic, robot_topic);
    });
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      last_read = m.getTime().toSec();
      if (bag_contents.messages++ == 0) bag_contents.first_stamp = last_read;
      bag_contents.last_stamp = last_read;
      std::smatch match;
      if (topic == "/scenario") {
        if (bag_contents.scenario) continue;
        if (const auto info = m.instantiate<mvpc_testbed::ScenarioInfo>())
          bag_contents.scenario = ros_adapters::fromMsg(*info);
        else if (const auto legacy = m.instantiate<std_msgs::String>())  // recorded before it
          bag_contents.scenario = ros_adapters::fromLegacyScenarioString(legacy->data);
        else
          ++rejected[topic];
      } else if (topic == "/run_epoch") {
        const auto msg = m.instantiate<std_msgs::Time>();
        if (msg && !msg->data.isZero() && !bag_contents.has_epoch) {
          bag_contents.recording.epoch = msg->data.toSec();
          bag_contents.has_epoch = true;
        }
      } else if (std::regex_match(topic, match, robot_topic)) {
        const int id = std::stoi(match[1]);
        eval::RobotRecording& robot = bag_contents.recording.robots[id];
        if (match[2] == "pose") {
          addPose(m, &robot.pose, &rejected[topic]);
        } else if (match[2] == "ground_truth") {
          addPose(m, &robot.ground_truth, &rejected[topic]);
        } else {
          const auto msg = m.instantiate<mvpc_testbed::RobotPlan>();
          plan::ScheduledPlan scheduled;
          std::string error;
          if (!msg || msg->robot_id != id || !ros_adapters::fromMsg(*msg, &scheduled, &error)) {
            ++rejected[topic];
            continue;
          }
          eval::TimedPlan plan;
          plan.plan = scheduled.plan;
          plan.effective = scheduled.effective;
          plan.received = m.getTime().toSec();
          robot.plans.push_back(plan);
        }
      }
    }
  } catch (const std::exception& e) {  // rosbag::BagException and the message decoders'
    char line[160];
    std::snprintf(line, sizeof line,
                  "reading stopped after %ld messages (bag time %.3f s): ", bag_contents.messages,
                  last_read);
    bag_contents.warnings.push_back(line + std::string(e.what()) + "; reporting on what was read");
  }
  for (const auto& [topic, n] : rejected)
    if (n > 0)
      bag_contents.warnings.push_back(std::to_string(n) + " message(s) on " + topic +
                                      " rejected (wrong type or invalid)");
  return bag_contents;
}

// The parts of one recording (rosbag record --split), given in any order, read as one, in
// the order of their last messages. record --repeat-latched starts every part with the
// first message it ever recorded on each latched topic, stamped with the part's start:
// /scenario and /run_epoch (taken from the first part that has them) and each robot's
// first plan, which is dropped as a repeat (same step and stamp as a plan already read).
// Parts of different runs are refused.
BagContents readRecording(const std::vector<std::string>& files, const fs::path& scratch) {
  std::vector<std::pair<std::string, BagContents>> parts;
  for (const std::string& file : files) {
    if (!fs::exists(file)) throw std::runtime_error(file + ": no such file");
    parts.emplace_back(file, readBag(file, scratch / std::to_string(parts.size())));
  }
  std::stable_sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) {
    return a.second.last_stamp < b.second.last_stamp;
  });
  BagContents run = std::move(parts.front().second);
  const std::string& first_file = parts.front().first;
  std::map<int, std::set<std::pair<long, double>>> plans_read;  // (step, stamp) by robot
  for (size_t n = 1; n < parts.size(); ++n) {
    const auto& [file, part] = parts[n];
    const auto notOneRun = [&](const std::string& what) {
      return std::runtime_error(first_file + " and " + file +
                                " are not parts of one recording: " + what + " differ");
    };
    if (part.scenario) {
      if (!run.scenario)
        run.scenario = part.scenario;
      else if (!ros_adapters::sameScenario(*part.scenario, *run.scenario))
        throw notOneRun("their /scenario messages");
    }
    if (part.has_epoch) {
      if (!run.has_epoch) {
        run.recording.epoch = part.recording.epoch;
        run.has_epoch = true;
      } else if (part.recording.epoch != run.recording.epoch) {
        throw notOneRun("their /run_epoch messages");
      }
    }
    for (const auto& [id, robot] : part.recording.robots) {
      eval::RobotRecording& into = run.recording.robots[id];
      std::set<std::pair<long, double>>& read = plans_read[id];
      if (read.empty())
        for (const eval::TimedPlan& p : into.plans) read.emplace(p.plan.step, p.effective);
      for (const eval::TimedPlan& plan : robot.plans)
        if (read.emplace(plan.plan.step, plan.effective).second) into.plans.push_back(plan);
      into.pose.insert(into.pose.end(), robot.pose.begin(), robot.pose.end());
      into.ground_truth.insert(into.ground_truth.end(), robot.ground_truth.begin(),
                               robot.ground_truth.end());
    }
    run.reindexed = run.reindexed || part.reindexed;
    run.messages += part.messages;
    run.last_stamp = part.last_stamp;
    run.warnings.insert(run.warnings.end(), part.warnings.begin(), part.warnings.end());
  }
  return run;
}

// The scenario the run used: --scenario, else the bag's /scenario with the eta_d in force
// in the run (derived from the radio model at run time).
scenario::Scenario runScenario(const tools::CommandLine& args, const std::string& bag_file,
                               const BagContents& bag, std::vector<std::string>* warnings) {
  if (args.has("--scenario")) {
    if (bag.scenario)
      warnings->push_back("using --scenario " + args.value("--scenario") +
                          " instead of the bag's /scenario (" + bag.scenario->source + ")");
    return scenario::loadScenario(args.value("--scenario"));
  }
  if (!bag.scenario)
    throw std::runtime_error(bag_file + " has no /scenario message: give --scenario FILE");
  return ros_adapters::scenarioOf(*bag.scenario, bag_file + " /scenario", warnings);
}

// summary.json: the report's, and the planner's settings the bag's /scenario gives (each a
// JSON text).
eval::Json summaryJson(const scenario::Scenario& sc, const eval::RunReport& report,
                       const eval::ReportSource& info, const BagContents& bag) {
  eval::Json summary = eval::runReportJson(sc, report, info);
  if (bag.scenario && !bag.scenario->settings.empty()) {
    eval::Json settings = eval::Json::object();
    for (const auto& [name, text] : bag.scenario->settings) {
      eval::Json value = eval::Json::parse(text, nullptr, false);
      settings[name] = value.is_discarded() ? eval::Json(text) : value;
    }
    summary["planner_settings"] = settings;
  }
  return summary;
}

// Without /run_epoch (cut off before it?): a plan of step k takes effect at t0 + k dt.
void settleEpoch(BagContents* bag, std::vector<std::string>* warnings) {
  if (bag->has_epoch) return;
  double epoch = std::numeric_limits<double>::infinity();
  for (const auto& [id, robot] : bag->recording.robots)
    for (const eval::TimedPlan& p : robot.plans)
      epoch = std::min(epoch, p.effective - p.plan.step * p.plan.dt);
  if (std::isfinite(epoch)) {
    warnings->push_back("no /run_epoch in the bag: epoch taken from the plans' stamps and steps");
  } else {
    epoch = bag->first_stamp;
    warnings->push_back(
        "no /run_epoch and no plans in the bag: times counted from the first message");
  }
  bag->recording.epoch = epoch;
}

// ---- output (summary.json: eval::runReportJson) ------------------------------------

// summary.md's figures; "—" for one the report does not have.
std::string number(double v, const char* format) {
  if (!std::isfinite(v)) return "—";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}
// Summary fields: -1 means "none".
std::string cell(double v, const char* format) { return v < 0.0 ? "—" : number(v, format); }

constexpr double kDegrees = 180.0 / M_PI;
double degrees(double rad) { return rad < 0.0 ? rad : rad * kDegrees; }

void writeRobotFiles(const fs::path& dir, const eval::RobotReport& r, double epoch) {
  const std::string stem = "robot_" + std::to_string(r.robot_id);
  std::ofstream csv(dir / (stem + ".csv"));
  csv << "t,step,desired_x,desired_y,desired_yaw,actual_x,actual_y,actual_yaw,desired_u,actual_u,"
         "error,along,cross,heading_error,planned_speed,actual_speed\n";
  std::ofstream desired(dir / (stem + "_desired.tum")), actual(dir / (stem + "_actual.tum"));
  char line[512];
  const auto tum = [&line, epoch](std::ofstream& out, double t, const path::PlanarPose& p) {
    std::snprintf(line, sizeof line, "%.9f %.6f %.6f 0 0 0 %.9f %.9f\n", t + epoch, p.x, p.y,
                  std::sin(0.5 * p.yaw), std::cos(0.5 * p.yaw));
    out << line;
  };
  for (const eval::TrackingSample& s : r.samples) {
    std::snprintf(
        line, sizeof line,
        "%.6f,%ld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t,
        s.step, s.desired.x, s.desired.y, s.desired.yaw, s.actual.x, s.actual.y, s.actual.yaw,
        s.desired_u, s.actual_u, s.error, s.along, s.cross, s.heading, s.planned_speed,
        s.actual_speed);
    csv << line;
    tum(desired, s.t, s.desired);
    tum(actual, s.t, s.actual);
  }
}

void writePairs(const fs::path& dir, const eval::PairDistances& pairs) {
  std::ofstream csv(dir / "pairs.csv");
  csv << "t";
  for (const auto& [a, b] : pairs.pairs) csv << ",d_" << a << "_" << b;
  csv << "\n";
  char value[32];
  for (size_t n = 0; n < pairs.t.size(); ++n) {
    std::snprintf(value, sizeof value, "%.4f", pairs.t[n]);
    csv << value;
    for (double d : pairs.distance[n]) {
      std::snprintf(value, sizeof value, ",%.6f", d);
      csv << value;
    }
    csv << "\n";
  }
}

std::string markdown(const scenario::Scenario& sc, const eval::RunReport& report,
                     const eval::ReportSource& info, double tolerance) {
  std::ostringstream md;
  const scenario::PlannerSettings& p = sc.planner;
  md << "# Run report: " << sc.name << " (" << fs::path(info.bags.front()).filename().string();
  if (info.bags.size() > 1) md << " and " << info.bags.size() - 1 << " more part(s)";
  md << ")\n\n"
     << "Actual trajectory: `" << info.actual << "`; desired: the plan in force at each actual "
     << "pose. Kind: as the scenario marks the robot (`virtual: true`: simulated beside real "
     << "robots in a mixed run). Times in s after the run's epoch; actual poses from "
     << number(info.first, "%.2f") << " to " << number(info.last, "%.2f") << " s.\n\n"
     << "| robot | kind | arrival (s) | position RMSE (m) | max (m) | along-track RMSE (m) "
        "| cross-track RMSE (m) | heading RMSE (°) | localisation RMSE (m) |\n"
     << "|---:|:---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const eval::RobotReport& r : report.robots)
    md << "| " << r.robot_id << " | " << scenario::kindName(sc.robot(r.robot_id)) << " | "
       << cell(r.arrival, "%.1f") << " | " << cell(r.position.rms, "%.4f") << " | "
       << cell(r.position.max, "%.4f") << " | " << cell(r.along.rms, "%.4f") << " | "
       << cell(r.cross.rms, "%.4f") << " | " << cell(degrees(r.heading.rms), "%.2f") << " | "
       << cell(r.localisation_position.rms, "%.4f") << " |\n";
  md << "\n";
  const eval::RunAudit& a = report.audit;
  if (a.audited) {
    const double span = a.to - a.from;
    char line[400];
    std::snprintf(
        line, sizeof line,
        "- Minimum pairwise distance %.4f m (robots %d and %d at t = %.2f s); d_safe %.3f m: %s.\n",
        a.measured.min_pair_distance, a.measured.closest_a, a.measured.closest_b,
        a.measured.closest_time, p.d_safe,
        a.measured.min_pair_distance >= p.d_safe ? "held" : "VIOLATED");
    md << line;
    std::snprintf(line, sizeof line,
                  "- Connectivity (n_conn %d within eta_d %.3f m + %.3f m): some robot with "
                  "fewer for %.2f s of %.2f s; %d (robot, step instant) shortfalls over %d step "
                  "instants; the farthest neighbour a robot needed was %.4f m %s eta_d.\n",
                  p.n_conn, p.eta_d, tolerance, a.time_short, span,
                  a.measured.connectivity_violations, a.measured.step_instants,
                  std::abs(a.worst_link_gap), a.worst_link_gap > 0.0 ? "beyond" : "inside");
    md << line;
  } else {
    md << "- No constraint audit (fewer than two robots with actual poses over a common "
          "interval).\n";
  }
  md << "- Fallbacks (previous plan kept, 4.18): " << a.fallbacks << " of " << a.plans
     << " plans.\n";
  if (a.late_plans > 0)
    md << "- Late plans (recorded after their stamp, so the follower kept the previous one for a "
          "while): "
       << a.late_plans << ", up to " << number(a.max_lateness, "%.3f") << " s late.\n";
  if (!report.warnings.empty()) {
    md << "\nWarnings:\n\n";
    for (const std::string& w : report.warnings) md << "- " << w << "\n";
  }
  return md.str();
}

// Runs scripts/plot_report on DIR when Debian's python has matplotlib; a note otherwise.
void plot(const fs::path& dir, std::vector<std::string>* warnings) {
  const std::string script = MVPC_PLOT_SCRIPT;
  if (!fs::exists(script)) {
    warnings->push_back("no plots: " + script + " is missing");
    return;
  }
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    std::cerr << "rmse_report: note: no plots: /usr/bin/python3 cannot import matplotlib "
                 "(apt-get install python3-matplotlib)\n";
    return;
  }
  const std::string command =
      "/usr/bin/python3 " + quoted(script) + " " + quoted(dir.string()) + " >&2";
  if (std::system(command.c_str()) != 0)
    warnings->push_back("plot_report failed: see its messages above");
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed = tools::parseCommandLine(
      argc, argv, {"--out", "--actual", "--from", "--to", "--scenario", "--tolerance"},
      {"--no-plots", "--check"}, &args, &error);
  if (const int status = tools::commandLineExit(parsed, args, error, usage); status >= 0)
    return status;
  if (args.positional.empty()) {
    usage(std::cerr);
    return 2;
  }
  eval::ReportSettings settings;
  const std::string actual = args.value("--actual", "pose");
  if (actual != "pose" && actual != "ground_truth") {
    std::cerr << "error: --actual expects pose or ground_truth, got '" << actual << "'\n";
    return 2;
  }
  settings.actual = actual == "pose" ? eval::ActualSource::kPose : eval::ActualSource::kGroundTruth;
  for (const auto& [name, value] :
       {std::pair{"--from", &settings.from}, std::pair{"--to", &settings.to}}) {
    if (args.has(name) && !tools::parseDouble(args.value(name), value)) {
      std::cerr << "error: " << name << " expects seconds after the epoch, got '"
                << args.value(name) << "'\n";
      return 2;
    }
  }
  if (settings.to <= settings.from) {
    std::cerr << "error: --to must be later than --from\n";
    return 2;
  }
  if (args.has("--tolerance") &&
      (!tools::parseDouble(args.value("--tolerance"), &settings.connectivity_tolerance) ||
       settings.connectivity_tolerance < 0.0)) {
    std::cerr << "error: --tolerance expects metres >= 0, got '" << args.value("--tolerance")
              << "'\n";
    return 2;
  }
  const double tolerance = settings.connectivity_tolerance;  // safety's too (--check)
  const std::vector<std::string>& bag_files = args.positional;
  const std::string& bag_file = bag_files.front();
  const fs::path bag_path = fs::absolute(bag_file);
  // A recording killed mid-write is still named RUN.bag.active; a split one's parts are
  // RUN_0.bag, RUN_1.bag, ...
  std::string stem = bag_path.filename().string();
  for (const std::string suffix : {".active", ".bag"})
    if (stem.size() > suffix.size() &&
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
      stem.resize(stem.size() - suffix.size());
  if (bag_files.size() > 1) stem = std::regex_replace(stem, std::regex("_[0-9]+$"), "");
  const fs::path dir = args.has("--out") ? fs::path(args.value("--out"))
                                         : bag_path.parent_path() / (stem + "_report");
  const fs::path scratch = fs::temp_directory_path() / ("rmse_report_" + std::to_string(getpid()));
  try {
    BagContents bag = readRecording(bag_files, scratch);
    fs::remove_all(scratch);
    std::vector<std::string> warnings = bag.warnings;
    const scenario::Scenario sc = runScenario(args, bag_file, bag, &warnings);
    settleEpoch(&bag, &warnings);
    eval::RunReport report = eval::makeRunReport(sc, bag.recording, settings);
    warnings.insert(warnings.end(), report.warnings.begin(), report.warnings.end());
    eval::ReportSource info{bag_files, actual, bag.recording.epoch,
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity()};
    for (const eval::RobotReport& r : report.robots) {
      if (r.samples.empty()) continue;
      info.first = std::min(info.first, r.samples.front().t);
      info.last = std::max(info.last, r.samples.back().t);
    }
    if (!std::isfinite(info.first))
      throw std::runtime_error(bag_file + ": no robot has " + actual + " samples under a plan");
    if (bag.reindexed) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "the report covers the part of the run that survived: "
                    "%ld messages, actual poses up to %.2f s after the epoch",
                    bag.messages, info.last);
      warnings.push_back(line);
    }
    fs::create_directories(dir);
    for (const eval::RobotReport& r : report.robots) writeRobotFiles(dir, r, info.epoch);
    writePairs(dir, report.audit.pair_distances);
    const std::optional<eval::ClosedLoopCheck> check =
        args.flag("--check") ? std::optional(eval::checkClosedLoop(sc, report, tolerance))
                             : std::nullopt;
    const auto writeSummaries = [&]() {
      report.warnings = warnings;
      eval::Json summary = summaryJson(sc, report, info, bag);
      if (check) summary["check"] = eval::checkJson(*check);
      std::ofstream(dir / "summary.json") << summary.dump(1) << "\n";
      std::ofstream(dir / "summary.md") << markdown(sc, report, info, tolerance);
    };
    writeSummaries();  // the plots read summary.json
    if (!args.flag("--no-plots")) {
      const size_t before = warnings.size();
      plot(dir, &warnings);
      if (warnings.size() != before) writeSummaries();
    }
    for (const std::string& w : warnings) warn(w);
    std::cout << markdown(sc, report, info, tolerance) << "\nreport: " << fs::absolute(dir).string()
              << "\n";
    if (check) {
      std::cout << "check: " << eval::checkLine(sc, *check) << "\n";
      if (!check->passed()) return 3;
    }
  } catch (const std::exception& e) {
    fs::remove_all(scratch);
    std::cerr << "rmse_report: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
