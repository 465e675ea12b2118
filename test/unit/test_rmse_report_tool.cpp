// rmse_report on bags written here with the rosbag API (no roscore): an intact bag gives
// the offsets put into it (worked out by hand) and the core's own numbers; a copy cut off
// at 60 % of its size is reported on as far as it goes, with a warning; the same run split
// into parts gives the same figures; a bag stored in test/data from before ScenarioInfo
// (/scenario as std_msgs/String) still gives its figures.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/Time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mvpc_testbed/eval/run_report.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "plan_conversions.h"
#include "pose_conversions.h"
#include "scenario_conversions.h"

namespace fs = std::filesystem;
using Eigen::Vector2d;
using mvpc::path::PlanarPose;

namespace {

const std::string kScenarioFile = MVPC_SOURCE_DIR "/config/scenarios/two_robots_crossing.yaml";
constexpr double kEpoch = 10.0;                        // s, bag clock
constexpr double kSeconds = 20.0;                      // s of run after the epoch
constexpr double kPoseRate = 30.0, kTruthRate = 50.0;  // Hz

// The synthetic run on two_robots_crossing.yaml (straight diagonal paths, dt 1 s, H 10):
// robot 1 is planned at 0.1 m/s from its start (u = 0.1 t; the plan of step k starts at
// u = 0.1 k; step 3's is marked a fallback), and its pose is the desired point 3 cm to the
// left of the path. Robot 2 is planned at rest at its start and its pose is 2 cm ahead
// along its path. Ground truth is the desired point itself. Robot 2 is marked virtual (a
// mixed run): the report names each robot's kind from the bag's /scenario.
mvpc::scenario::Scenario mixedScenario() {
  std::string text = mvpc::scenario::loadScenario(kScenarioFile).text;
  const std::string robot_2 = "  - id: 2\n";
  text.insert(text.find(robot_2) + robot_2.size(), "    virtual: true\n");
  return mvpc::scenario::parseScenario(text, kScenarioFile);
}

struct SyntheticRun {
  mvpc::scenario::Scenario scenario = mixedScenario();
  mvpc::eval::RunRecording recording;

  Vector2d desired(int id, double t) const {
    const auto& path = scenario.robot(id).path;
    return path.position(id == 1 ? 0.1 * std::max(0.0, t) : 0.0);
  }
  PlanarPose pose(int id, double t) const {
    const auto& path = scenario.robot(id).path;
    const double u = id == 1 ? 0.1 * std::max(0.0, t) : 0.0;
    const Vector2d tangent = path.tangent(u);
    const Vector2d offset =
        id == 1 ? Vector2d(0.03 * Vector2d(-tangent.y(), tangent.x())) : Vector2d(0.02 * tangent);
    const Vector2d p = path.position(u) + offset;
    return {p.x(), p.y(), path.heading(u)};
  }
  mvpc::plan::RobotPlan plan(int id, long step) const {
    mvpc::plan::RobotPlan plan;
    plan.robot_id = id;
    plan.step = step;
    plan.dt = 1.0;
    plan.start_u = id == 1 ? 0.1 * step : 0.0;
    plan.start_s = id == 1 ? 0.1 : 0.0;
    plan.speeds.assign(10, id == 1 ? 0.1 : 0.0);
    plan.links.assign(10, {id == 1 ? 2 : 1});
    plan.fallback = id == 1 && step == 3;
    plan.solve_path =
        plan.fallback ? mvpc::plan::SolvePath::kFallback : mvpc::plan::SolvePath::kFixedLinks;
    mvpc::plan::integrate(scenario.robot(id).path, &plan);
    return plan;
  }

  // Messages in time order, so that a cut-off copy holds a prefix of the run.
  void write(const std::string& file, uint32_t chunk_bytes) { writeParts({file}, chunk_bytes); }

  // The run split into equal spans of time, one bag each, as rosbag record --split
  // --repeat-latched writes it: every part after the first starts, at its own start time,
  // with the first message recorded on each latched topic (/scenario, /run_epoch and each
  // robot's step-0 plan).
  void writeParts(const std::vector<std::string>& files, uint32_t chunk_bytes) {
    const ros::Time start(kEpoch - 1.0);
    const mvpc_testbed::ScenarioInfo info = mvpc::ros_adapters::toScenarioInfo(
        scenario, {{"pose_timeout", "0.5"}, {"mode", "\"centralised\""}});
    std_msgs::Time epoch;
    epoch.data = ros::Time(kEpoch);
    recording.epoch = kEpoch;
    rosbag::Bag bag;
    size_t part = files.size();
    long next_plan = 0, next_pose = 0, next_truth = 0;
    for (;;) {
      const double t_plan = next_plan, t_pose = next_pose / kPoseRate - 1.0,
                   t_truth = next_truth / kTruthRate - 1.0;
      const double t = std::min({t_plan, t_pose, t_truth});
      if (t > kSeconds + 1e-9) break;
      const size_t part_now = std::min(
          files.size() - 1, static_cast<size_t>((t + 1.0) / (kSeconds + 1.0) * files.size()));
      if (part_now != part) {
        part = part_now;
        bag.close();
        bag.open(files[part], rosbag::bagmode::Write);
        bag.setChunkThreshold(chunk_bytes);
        const ros::Time part_start = part == 0 ? start : ros::Time(kEpoch + t);
        bag.write("/scenario", part_start, info);
        bag.write("/run_epoch", part_start, epoch);
        for (int id : {1, 2})
          if (part > 0)
            bag.write("/robot_" + std::to_string(id) + "/plan", part_start,
                      mvpc::ros_adapters::toMsg(plan(id, 0), ros::Time(kEpoch)));
      }
      const ros::Time stamp(kEpoch + t);
      for (int id : {1, 2}) {
        const std::string ns = "/robot_" + std::to_string(id) + "/";
        auto& rec = recording.robots[id];
        if (t == t_plan) {
          const auto p = plan(id, next_plan);
          bag.write(ns + "plan", stamp, mvpc::ros_adapters::toMsg(p, stamp));
          rec.plans.push_back({stamp.toSec(), stamp.toSec(), p});
        }
        if (t == t_pose) {
          bag.write(ns + "pose", stamp, mvpc::ros_adapters::toPoseMsg(pose(id, t), stamp));
          rec.pose.push_back({stamp.toSec(), pose(id, t)});
        }
        if (t == t_truth) {
          const Vector2d p = desired(id, t);
          const PlanarPose truth{p.x(), p.y(), pose(id, t).yaw};
          bag.write(ns + "ground_truth", stamp, mvpc::ros_adapters::toPoseMsg(truth, stamp));
          rec.ground_truth.push_back({stamp.toSec(), truth});
        }
      }
      next_plan += t == t_plan;
      next_pose += t == t_pose;
      next_truth += t == t_truth;
    }
    bag.close();
  }
};

struct ToolRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun runTool(const std::string& arguments, const fs::path& logs) {
  const std::string tool = (fs::canonical("/proc/self/exe").parent_path() / "rmse_report").string();
  const std::string command = tool + " " + arguments + " > " + (logs / "out.txt").string() +
                              " 2> " + (logs / "err.txt").string();
  ToolRun run;
  const int raw = std::system(command.c_str());
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = slurp(logs / "out.txt");
  run.err = slurp(logs / "err.txt");
  return run;
}

using Json = nlohmann::json;

Json readJson(const fs::path& file) {
  std::ifstream in(file);
  return Json::parse(in);
}

// summary.json's entry of robot `id`.
const Json& robot(const Json& summary, int id) {
  for (const Json& r : summary.at("robots"))
    if (r.at("id") == id) return r;
  throw std::runtime_error("no robot " + std::to_string(id) + " in summary.json");
}

// A number of summary.json: in robot `id`'s entry when id > 0, in the audit when id < 0,
// else at the top.
double number(const Json& summary, const std::string& key, int id = 0) {
  const Json& object = id > 0 ? robot(summary, id) : id < 0 ? summary.at("audit") : summary;
  return object.at(key).get<double>();
}

class RmseReportTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("test_rmse_report_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(RmseReportTool, IntactBagGivesTheOffsetsAndTheCoresNumbers) {
  SyntheticRun run;
  const fs::path bag = dir_ / "run.bag";
  run.write(bag.string(), 768 * 1024);
  const ToolRun tool = runTool(bag.string() + " --no-plots", dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  EXPECT_EQ(tool.err.find("warning"), std::string::npos) << tool.err;
  const fs::path out = dir_ / "run_report";  // the default: next to the bag
  EXPECT_NE(tool.out.find("report: " + out.string()), std::string::npos) << tool.out;
  const Json json = readJson(out / "summary.json");
  // By hand: robot 1 is 3 cm left of its desired point at every pose (all cross-track),
  // robot 2 2 cm ahead (along-track desired - actual = -0.02); both poses are that far
  // from the ground truth. Poses at 30 Hz over [0, 20] s under a plan: 601 each.
  EXPECT_NEAR(number(json, "position_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "cross_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "along_rmse", 1), 0.0, 1e-6);
  EXPECT_NEAR(number(json, "position_rmse", 2), 0.02, 1e-6);
  EXPECT_NEAR(number(json, "along_rmse", 2), 0.02, 1e-6);
  EXPECT_NEAR(number(json, "localisation_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "localisation_rmse", 2), 0.02, 1e-6);
  EXPECT_EQ(number(json, "samples", 1), 601);
  EXPECT_EQ(number(json, "fallbacks", 1), 1);
  EXPECT_EQ(number(json, "fallbacks", -1), 1);
  EXPECT_EQ(number(json, "plans", -1), 42);  // 21 steps (0..20) for each robot
  // Robot 2's point (2.5, 0.5) + 0.02 (-1, 1)/sqrt2 from robot 1's line, shifted 3 cm to
  // its left (y = x + 0.06/sqrt2): |2.485858 - 0.514142 + 0.042426| / sqrt2 = 1.424214 m,
  // at robot 1's u = 2/sqrt2 = 1.414214, t = 14.14 s.
  EXPECT_NEAR(number(json, "min_pair_distance", -1), 1.424214, 1e-5);
  EXPECT_NEAR(number(json, "closest_time", -1), 14.14, 0.02);
  EXPECT_EQ(number(json, "step_instants_short", -1), 0);

  // The core on the recording the test wrote gives the same figures.
  const auto core = mvpc::eval::makeRunReport(run.scenario, run.recording);
  for (const auto& r : core.robots) {
    EXPECT_NEAR(number(json, "position_rmse", r.robot_id), r.position.rms, 1e-8);
    EXPECT_NEAR(number(json, "position_max", r.robot_id), r.position.max, 1e-8);
    EXPECT_NEAR(number(json, "along_rmse", r.robot_id), r.along.rms, 1e-8);
    EXPECT_NEAR(number(json, "cross_rmse", r.robot_id), r.cross.rms, 1e-8);
    EXPECT_NEAR(number(json, "heading_rmse_deg", r.robot_id), r.heading.rms * 180 / M_PI, 1e-6);
    EXPECT_NEAR(number(json, "localisation_rmse", r.robot_id), r.localisation_position.rms, 1e-8);
  }
  EXPECT_NEAR(number(json, "min_pair_distance", -1), core.audit.measured.min_pair_distance, 1e-8);
  // The scenario and the planner's settings from the bag's /scenario.
  EXPECT_EQ(json.at("scenario"), "two_robots_crossing");
  EXPECT_EQ(number(json, "eta_d"), 3.0);
  EXPECT_EQ(json.at("planner_settings"),
            Json::parse(R"({"pose_timeout": 0.5, "mode": "centralised"})"));

  // Files: one CSV row and one TUM line per sample; the table in summary.md.
  for (int id : {1, 2}) {
    const std::string stem = "robot_" + std::to_string(id);
    const auto lines = [](const std::string& text) {
      return std::count(text.begin(), text.end(), '\n');
    };
    EXPECT_EQ(lines(slurp(out / (stem + ".csv"))), 602);
    EXPECT_EQ(lines(slurp(out / (stem + "_desired.tum"))), 601);
    EXPECT_EQ(lines(slurp(out / (stem + "_actual.tum"))), 601);
  }
  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("| 1 | real | — | 0.0300 | 0.0300 | 0.0000 | 0.0300 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 2 | virtual | — | 0.0200 | 0.0200 | 0.0200 | 0.0000 |"), std::string::npos)
      << md;
  EXPECT_NE(tool.out.find("| 1 | real | — | 0.0300"), std::string::npos);  // the table is printed
  EXPECT_EQ(json.at("robots").at(0).at("kind"), "real");
  EXPECT_EQ(json.at("robots").at(1).at("kind"), "virtual");
  EXPECT_GT(fs::file_size(out / "pairs.csv"), 0u);

  // Against the ground truth instead, the robots track exactly.
  const ToolRun truth = runTool(
      bag.string() + " --actual ground_truth --no-plots --out " + (dir_ / "truth").string(), dir_);
  ASSERT_EQ(truth.status, 0) << truth.err;
  const Json truth_json = readJson(dir_ / "truth" / "summary.json");
  EXPECT_NEAR(number(truth_json, "position_rmse", 1), 0.0, 1e-6);
  EXPECT_NEAR(number(truth_json, "position_rmse", 2), 0.0, 1e-6);

  // --check: neither robot is seen at rest at its goal (the run stops mid-path), the pair
  // never comes closer than 1.42 m (d_safe 0.5 m), the link is never short: it fails on
  // the arrivals alone, exit status 3, and says so in its last line and summary.json.
  const ToolRun checked =
      runTool(bag.string() + " --actual ground_truth --check --tolerance 0.05 " +
                  "--no-plots --out " + (dir_ / "checked").string(),
              dir_);
  EXPECT_EQ(checked.status, 3) << checked.err;
  EXPECT_NE(checked.out.find("\ncheck: FAIL  arrived 0/2 (not: 1,2)  safety 0 pair(s) < d_safe "
                             "0.500 - 0.050 m"),
            std::string::npos)
      << checked.out;
  EXPECT_NE(checked.out.find("connectivity 0 shortfall(s)"), std::string::npos) << checked.out;
  const Json check = readJson(dir_ / "checked" / "summary.json").at("check");
  EXPECT_FALSE(check.at("passed").get<bool>());
  EXPECT_EQ(check.at("not_arrived"), Json::parse("[1, 2]"));
  EXPECT_EQ(check.at("safety_tolerance"), 0.05);
  EXPECT_FALSE(readJson(dir_ / "truth" / "summary.json").contains("check"));
}

TEST_F(RmseReportTool, TruncatedBagIsReportedAsFarAsItGoes) {
  SyntheticRun run;
  const fs::path bag = dir_ / "run.bag", cut = dir_ / "cut.bag";
  run.write(bag.string(), 16 * 1024);  // small chunks, as a long recording has many
  const auto size = fs::file_size(bag);
  {
    std::ifstream in(bag, std::ios::binary);
    std::string bytes(static_cast<size_t>(0.6 * size), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(cut, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const ToolRun tool = runTool(cut.string() + " --no-plots", dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  EXPECT_NE(tool.err.find("warning"), std::string::npos) << tool.err;
  EXPECT_NE(tool.err.find("reindexed copy"), std::string::npos) << tool.err;
  const fs::path out = dir_ / "cut_report";
  const Json json = readJson(out / "summary.json");
  // Messages were written in time order: the surviving part covers a prefix of the
  // 21 s, roughly 60 % of it, less the chunk that was cut through.
  const double covered = number(json, "actual_to");
  EXPECT_GT(covered, 5.0) << json;
  EXPECT_LT(covered, 0.7 * (kSeconds + 1.0)) << json;
  EXPECT_NEAR(number(json, "position_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "position_rmse", 2), 0.02, 1e-6);
  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("| 1 | real | — | 0.0300"), std::string::npos) << md;
  EXPECT_NE(md.find("Warnings:"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(cut));  // the original is left as it was
  EXPECT_EQ(fs::file_size(cut), static_cast<uintmax_t>(0.6 * size));
}

// A recording split into three parts, given out of order, is the intact run's report:
// the same figures worked out by hand for the single bag above.
TEST_F(RmseReportTool, SplitRecordingIsReportedAsOneRun) {
  SyntheticRun run;
  const std::vector<std::string> parts = {
      (dir_ / "run_0.bag").string(), (dir_ / "run_1.bag").string(), (dir_ / "run_2.bag").string()};
  run.writeParts(parts, 768 * 1024);
  for (const auto& part : parts) ASSERT_GT(fs::file_size(part), 0u) << part;
  const ToolRun tool = runTool(parts[2] + " " + parts[0] + " " + parts[1] + " --no-plots", dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  EXPECT_EQ(tool.err.find("warning"), std::string::npos) << tool.err;
  const fs::path out = dir_ / "run_report";  // the split suffix is dropped
  const Json json = readJson(out / "summary.json");
  EXPECT_NEAR(number(json, "position_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "cross_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "along_rmse", 2), 0.02, 1e-6);
  EXPECT_EQ(number(json, "samples", 1), 601);
  EXPECT_EQ(number(json, "samples", 2), 601);
  EXPECT_EQ(number(json, "plans", -1), 42);  // the repeated step-0 plans are not counted
  EXPECT_EQ(number(json, "late_plans", -1), 0);
  EXPECT_EQ(number(json, "fallbacks", -1), 1);
  EXPECT_NEAR(number(json, "min_pair_distance", -1), 1.424214, 1e-5);
  EXPECT_NEAR(number(json, "actual_from"), 0.0, 1e-9);
  EXPECT_NEAR(number(json, "actual_to"), kSeconds, 1e-9);
  EXPECT_NE(slurp(out / "summary.md").find("(run_2.bag and 2 more part(s))"), std::string::npos);

  // A part of another run (another epoch) is refused, naming both files.
  const fs::path other = dir_ / "other.bag";
  {
    rosbag::Bag b(other.string(), rosbag::bagmode::Write);
    std_msgs::Time epoch;
    epoch.data = ros::Time(kEpoch + 100.0);
    b.write("/run_epoch", ros::Time(kEpoch + 100.0), epoch);
  }
  const ToolRun mixed = runTool(parts[0] + " " + other.string() + " --no-plots", dir_);
  EXPECT_EQ(mixed.status, 1);
  EXPECT_NE(mixed.err.find(parts[0] + " and " + other.string() +
                           " are not parts of one recording: their /run_epoch messages differ"),
            std::string::npos)
      << mixed.err;
}

TEST_F(RmseReportTool, BagWithoutScenarioNeedsTheOption) {
  SyntheticRun run;
  const fs::path bag = dir_ / "bare.bag";
  {
    rosbag::Bag b(bag.string(), rosbag::bagmode::Write);
    for (int n = 0; n <= 30; ++n) {
      const ros::Time stamp(kEpoch + 0.1 * n);
      if (n % 10 == 0)
        b.write("/robot_1/plan", stamp, mvpc::ros_adapters::toMsg(run.plan(1, n / 10), stamp));
      b.write("/robot_1/pose", stamp, mvpc::ros_adapters::toPoseMsg(run.pose(1, 0.1 * n), stamp));
    }
  }
  const ToolRun refused = runTool(bag.string() + " --no-plots", dir_);
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("has no /scenario message: give --scenario FILE"), std::string::npos)
      << refused.err;
  const ToolRun given = runTool(bag.string() + " --no-plots --scenario " + kScenarioFile, dir_);
  ASSERT_EQ(given.status, 0) << given.err;
  // No /run_epoch: taken from the plans (step k at t0 + k); robot 2 has nothing.
  EXPECT_NE(given.err.find("no /run_epoch"), std::string::npos) << given.err;
  const Json json = readJson(dir_ / "bare_report" / "summary.json");
  EXPECT_NEAR(number(json, "epoch"), kEpoch, 1e-9);
  EXPECT_NEAR(number(json, "position_rmse", 1), 0.03, 1e-6);
}

TEST_F(RmseReportTool, PlotsWhenMatplotlibIsThere) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib is not installed";
  SyntheticRun run;
  const fs::path bag = dir_ / "run.bag";
  run.write(bag.string(), 768 * 1024);
  const ToolRun tool = runTool(bag.string() + " --out " + (dir_ / "out").string(), dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  EXPECT_EQ(tool.err.find("warning"), std::string::npos) << tool.err;
  for (const char* png : {"paths.png", "speeds.png", "errors.png", "pair_distances.png"}) {
    ASSERT_TRUE(fs::exists(dir_ / "out" / png)) << png << "\n" << tool.err;
    EXPECT_GT(fs::file_size(dir_ / "out" / png), 1000u) << png;
  }
}

// test/data/old_scenario_string.bag: the recording format up to ce688f1, /scenario a
// std_msgs/String "# scenario SOURCE; eta_d: X m" + the YAML text. Written once by that
// commit's SyntheticRun above, shortened: 4 s after the epoch (10 s), poses and ground
// truth at 10 Hz from t0 - 1 s, a plan per robot per step 0..4 (robot 1's step 3 a
// fallback); its header announces eta_d 2.5 m where the text gives 3 m, as a range
// derived by an older radio model would: the announced one is the run's.
TEST_F(RmseReportTool, BagRecordedBeforeScenarioInfoIsReported) {
  const std::string bag = MVPC_SOURCE_DIR "/test/data/old_scenario_string.bag";
  const ToolRun tool = runTool(bag + " --no-plots --out " + (dir_ / "old").string(), dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  EXPECT_NE(tool.err.find("announces eta_d 2.5 m, its text gives 3.000000 m: using the "
                          "announced one"),
            std::string::npos)
      << tool.err;
  const Json json = readJson(dir_ / "old" / "summary.json");
  EXPECT_EQ(json.at("scenario"), "two_robots_crossing");
  EXPECT_EQ(number(json, "eta_d"), 2.5);
  EXPECT_EQ(number(json, "d_safe"), 0.5);
  EXPECT_FALSE(json.contains("planner_settings"));
  // Poses at t = 0, 0.1, ..., 4 s under a plan: 41 per robot; 3 cm left of the path
  // (robot 1) and 2 cm ahead (robot 2), as above.
  for (int id : {1, 2}) EXPECT_EQ(number(json, "samples", id), 41);
  EXPECT_NEAR(number(json, "position_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "cross_rmse", 1), 0.03, 1e-6);
  EXPECT_NEAR(number(json, "position_rmse", 2), 0.02, 1e-6);
  EXPECT_NEAR(number(json, "along_rmse", 2), 0.02, 1e-6);
  EXPECT_NEAR(number(json, "localisation_rmse", 2), 0.02, 1e-6);
  EXPECT_EQ(number(json, "plans", -1), 10);
  EXPECT_EQ(number(json, "fallbacks", -1), 1);
  // Closest at the end, t = 4 s: robot 1 at u = 0.4 on y = x from (0.5, 0.5), 3 cm to the
  // left: (0.5 + 0.37/sqrt2, 0.5 + 0.43/sqrt2); robot 2 at (2.5, 0.5) + 0.02 (-1, 1)/sqrt2:
  // 1.748432 m apart. Farthest at t = 0: (0.5 - 0.03/sqrt2, 0.5 + 0.03/sqrt2) to robot 2,
  // 2.007084 m, so robot 1's only neighbour is 0.492916 m inside the announced 2.5 m.
  EXPECT_NEAR(number(json, "min_pair_distance", -1), 1.748432, 1e-5);
  EXPECT_NEAR(number(json, "closest_time", -1), 4.0, 1e-9);
  EXPECT_NEAR(number(json, "worst_link_gap", -1), 2.007084 - 2.5, 1e-5);
  EXPECT_EQ(number(json, "time_short", -1), 0.0);
}

// A figure the report does not have is null with a reason, never inf or nan: with n_conn 0
// no link is needed, so there is no worst link gap; neither robot reached its goal.
TEST_F(RmseReportTool, MissingFiguresAreNullWithAReason) {
  SyntheticRun run;
  const fs::path bag = dir_ / "run.bag";
  run.write(bag.string(), 768 * 1024);
  const fs::path scenario = dir_ / "no_links.yaml";
  {
    std::string text = run.scenario.text;
    const std::string from = "n_conn: 1";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "n_conn: 0");
    std::ofstream(scenario) << text;
  }
  const ToolRun tool = runTool(bag.string() + " --no-plots --scenario " + scenario.string(), dir_);
  ASSERT_EQ(tool.status, 0) << tool.err;
  // It parses, so it holds no inf or nan (JSON has neither).
  const Json json = readJson(dir_ / "run_report" / "summary.json");
  EXPECT_EQ(json.at("n_conn"), 0);
  EXPECT_TRUE(json.at("audit").at("worst_link_gap").is_null());
  EXPECT_EQ(json.at("audit").at("worst_link_gap_reason"), "n_conn is 0: no link is needed");
  EXPECT_TRUE(robot(json, 1).at("arrival").is_null());
  EXPECT_EQ(robot(json, 1).at("arrival_reason"), "not seen at rest at its goal");
}
