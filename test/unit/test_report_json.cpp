// The reports' JSON (eval/report_json.h): a missing or non-finite figure is null with a
// reason beside it, never inf or nan; summary.json's figures and units; plan_scenario
// --json on a one-robot run (no pair: no distance, no inf), with every count of the audit.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "mvpc_testbed/eval/report_json.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

namespace fs = std::filesystem;
using mvpc::eval::Json;
using mvpc::eval::putNumber;

namespace {

TEST(ReportJson, FiniteNumbersAsTheyAreOthersNullWithAReason) {
  Json j;
  putNumber(&j, "a", 1.5, "unused");
  putNumber(&j, "b", std::numeric_limits<double>::infinity(), "no pair");
  putNumber(&j, "c", std::nan(""));
  putNumber(&j, "d", std::nullopt, "not measured");
  EXPECT_EQ(j.dump(), R"({"a":1.5,"b":null,"b_reason":"no pair","c":null,)"
                      R"("c_reason":"not a finite number","d":null,"d_reason":"not measured"})");
}

TEST(ReportJson, RunReportFiguresUnitsAndReasons) {
  mvpc::scenario::Scenario sc =
      mvpc::scenario::loadScenario(MVPC_SOURCE_DIR "/config/scenarios/two_robots_crossing.yaml");
  sc.robots.at(1).is_virtual = true;  // robot 2: simulated beside the real robot 1
  mvpc::eval::RunReport report;
  mvpc::eval::RobotReport one, two;
  one.robot_id = 1;  // no samples: every error summary at its -1
  two.robot_id = 2;
  two.position = {3, 0.02, 0.03};
  two.heading = {3, 0.1, 0.2};  // rad
  two.arrival = 12.5;
  report.robots = {one, two};
  report.audit.audited = true;
  report.audit.measured.min_pair_distance = 0.8;
  report.audit.worst_link_gap = -std::numeric_limits<double>::infinity();
  report.warnings = {"a warning"};
  const Json j = mvpc::eval::runReportJson(sc, report, {{"run.bag"}, "pose", 10.0, 0.0, 20.0});

  EXPECT_EQ(j.at("bag"), "run.bag");
  EXPECT_EQ(j.at("eta_d"), 3.0);
  const Json& r1 = j.at("robots").at(0);
  EXPECT_EQ(r1.at("kind"), "real");
  EXPECT_EQ(j.at("robots").at(1).at("kind"), "virtual");
  EXPECT_TRUE(r1.at("position_rmse").is_null());
  EXPECT_EQ(r1.at("position_rmse_reason"), "no pose samples under a plan");
  EXPECT_TRUE(r1.at("arrival").is_null());
  EXPECT_EQ(r1.at("arrival_reason"), "not seen at rest at its goal");
  EXPECT_TRUE(r1.at("localisation_rmse").is_null());
  const Json& r2 = j.at("robots").at(1);
  EXPECT_EQ(r2.at("arrival"), 12.5);
  EXPECT_FALSE(r2.contains("arrival_reason"));
  EXPECT_EQ(r2.at("position_rmse"), 0.02);
  EXPECT_EQ(r2.at("position_max"), 0.03);
  EXPECT_NEAR(r2.at("heading_rmse_deg").get<double>(), 5.7295779513, 1e-9);  // 0.1 rad
  // Robot 2's path from (2.5, 0.5) to (0.5, 2.5), 2 sqrt2 m: a point every 2 cm or less,
  // ceil(141.42) + 1 = 143 of them, to 0.1 mm.
  const Json& path = r2.at("path");
  ASSERT_EQ(path.size(), 143u);
  EXPECT_EQ(path.front(), Json::parse("[2.5, 0.5]"));
  EXPECT_EQ(path.back(), Json::parse("[0.5, 2.5]"));
  const Json& audit = j.at("audit");
  EXPECT_EQ(audit.at("min_pair_distance"), 0.8);
  EXPECT_TRUE(audit.at("worst_link_gap").is_null());
  EXPECT_EQ(audit.at("worst_link_gap_reason"), "n_conn is 0: no link is needed");
  EXPECT_EQ(j.at("warnings"), Json::parse(R"(["a warning"])"));
}

// One straight 2 m path, s_max 0.2 m/s, a_max 0.1 m/s^2, dt 1 s, ending at rest: 0.05 and
// 0.15 m while speeding up to 0.2 m/s, the same slowing down, 1.6 m at 0.2 m/s in 8 steps
// between: 12 s.
TEST(ReportJson, PlanScenarioSoloRunHasNoPairDistance) {
  const fs::path dir = fs::temp_directory_path() / ("test_report_json_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path tool = fs::canonical("/proc/self/exe").parent_path() / "plan_scenario";
  const std::string command = tool.string() + " " MVPC_SOURCE_DIR "/test/data/solo_straight.yaml" +
                              " --quiet --json " + (dir / "solo.json").string() + " > /dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(dir / "solo.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* bad : {": inf", ": -inf", ": nan", "Infinity", "NaN"})
    EXPECT_EQ(text.find(bad), std::string::npos) << bad << " in\n" << text;
  const Json j = Json::parse(text);
  EXPECT_EQ(j.at("scenario"), "solo");
  EXPECT_EQ(j.at("outcome"), "complete");
  EXPECT_EQ(j.at("completion_time"), 12.0);
  EXPECT_EQ(j.at("arrival_times"), Json::parse(R"({"1": 12.0})"));
  EXPECT_TRUE(j.at("min_pair_distance").is_null());
  EXPECT_EQ(j.at("min_pair_distance_reason"), "fewer than two robots");
  // A straight path driven within its limits, nothing to fall back from or wait for.
  for (const char* key :
       {"safety_violations", "connectivity_violations", "speed_violations",
        "acceleration_violations", "turn_rate_violations", "goal_overrun_violations", "fallbacks",
        "fallbacks_out_of_time", "fallbacks_infeasible", "deadlocks_detected"})
    EXPECT_EQ(j.at(key), 0) << key;
  EXPECT_NEAR(j.at("worst").at("speed").at("ratio").get<double>(), 1.0, 1e-6);  // cruising
  EXPECT_LT(j.at("worst").at("turn_rate").at("ratio").get<double>(), 1e-9);     // straight
  fs::remove_all(dir);
}

}  // namespace
