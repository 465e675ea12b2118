// Scenario loading: the shipped scenarios load with the values they state; every
// validation rule refuses its bad file with a message naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {
const std::string kSource = MVPC_SOURCE_DIR;
std::string dataFile(const std::string& name) { return kSource + "/test/data/" + name; }
std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(Scenario, LoadsTheSmallReference) {
  const Scenario s = loadScenario(dataFile("good_three_robots.yaml"));
  EXPECT_EQ(s.name, "three_robots");
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robotIds(), (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(s.arena.width, 4.0);
  EXPECT_DOUBLE_EQ(s.limits.s_max, 0.2);
  EXPECT_DOUBLE_EQ(s.planner.eta_d, 1.5);
  EXPECT_FALSE(s.planner.radio.has_value());
  EXPECT_EQ(s.planner.horizon, 8);
  EXPECT_EQ(s.planner.order.ids, (std::vector<int>{1, 2, 3}));
  // Robot 2 goes (1.5, 0.5) -> (1.0, 3.5): a straight segment of length sqrt(0.25 + 9).
  const Robot& r2 = s.robot(2);
  EXPECT_NEAR(r2.path.length(), std::sqrt(9.25), 1e-9);
  EXPECT_NEAR((r2.goal() - Eigen::Vector2d(1.0, 3.5)).norm(), 0.0, 1e-9);
  EXPECT_EQ(r2.tag.id, 1);
  EXPECT_DOUBLE_EQ(r2.tag.size, TagMount().size);  // defaults apply
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_THROW(s.robot(7), std::out_of_range);
  EXPECT_NE(s.text.find("three_robots"), std::string::npos);
}

TEST(Scenario, ShippedScenariosLoad) {
  const Scenario five = loadScenario(kSource + "/config/scenarios/five_robots.yaml");
  ASSERT_EQ(five.robots.size(), 5u);
  ASSERT_TRUE(five.planner.radio.has_value());
  // eta_d derived by the radio model: 2.0679 m worked out in test_radio_model (set A).
  EXPECT_NEAR(five.planner.eta_d, 2.0679, 1e-3);
  EXPECT_DOUBLE_EQ(five.robot(3).limits.s_max, 0.25);  // per-robot override
  EXPECT_DOUBLE_EQ(five.robot(3).limits.a_max, 0.1);   // the rest inherited
  EXPECT_DOUBLE_EQ(five.robot(2).limits.s_max, 0.15);
  const Scenario two = loadScenario(kSource + "/config/scenarios/two_robots_crossing.yaml");
  ASSERT_EQ(two.robots.size(), 2u);
  // Both straight diagonals of length 2 sqrt(2), crossing at (1.5, 1.5).
  EXPECT_NEAR(two.robot(1).path.length(), 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR((two.robot(2).path.position(std::sqrt(2.0)) - Eigen::Vector2d(1.5, 1.5)).norm(), 0.0,
              1e-9);
}

TEST(Scenario, RandomOrderAndLoop) {
  std::string text = readFile(dataFile("good_three_robots.yaml"));
  text.replace(text.find("order: [1, 2, 3]"), 16, "order: random, order_seed: 7");
  text.replace(text.find("    waypoints: [[1.5, 0.5], [1.0, 3.5]]"), 39,
               "    waypoints: [[1.5, 0.5], [2.0, 2.0], [1.2, 3.0], [1.5, 0.5]]\n    loop: true");
  const Scenario s = parseScenario(text, "inline");
  EXPECT_EQ(s.planner.order.policy, OrderPolicy::kRandom);
  EXPECT_EQ(s.planner.order.ids, (std::vector<int>{1, 2, 3}));  // right of way: as listed
  EXPECT_EQ(s.planner.order.seed, 7u);
  EXPECT_TRUE(s.robot(2).loop);
  EXPECT_TRUE(s.robot(2).path.closed());
  EXPECT_NEAR((s.robot(2).goal() - s.robot(2).start()).norm(), 0.0, 1e-12);
  EXPECT_FALSE(s.robot(1).loop);
}

// `virtual: true` marks a robot simulated beside real ones; unmarked robots are real.
TEST(Scenario, VirtualRobots) {
  std::string text = readFile(dataFile("good_three_robots.yaml"));
  text.replace(text.find("    waypoints: [[1.5, 0.5], [1.0, 3.5]]"), 39,
               "    waypoints: [[1.5, 0.5], [1.0, 3.5]]\n    virtual: true");
  const Scenario s = parseScenario(text, "inline");
  EXPECT_FALSE(s.robot(1).is_virtual);
  EXPECT_TRUE(s.robot(2).is_virtual);
  EXPECT_FALSE(s.robot(3).is_virtual);
  EXPECT_STREQ(kindName(s.robot(1)), "real");
  EXPECT_STREQ(kindName(s.robot(2)), "virtual");
}

// A tight turn at full speed: the scenario loads, with a warning naming robot and stretch.
TEST(Scenario, WarnsWhereTurnRateLimitsSpeed) {
  std::string text = readFile(dataFile("good_three_robots.yaml"));
  text.replace(text.find("omega_max: 1.0"), 14, "omega_max: 0.05");
  text.replace(text.find("[[0.5, 0.5], [2.0, 3.5]]"), 24, "[[0.5, 0.5], [0.9, 2.0], [2.0, 3.5]]");
  const Scenario s = parseScenario(text, "inline.yaml");
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.front().find("robots[id=1].waypoints"), std::string::npos);
  EXPECT_NE(s.warnings.front().find("omega_max"), std::string::npos);
  EXPECT_NE(s.warnings.front().find("u in ["), std::string::npos);
  // The straight robots are not mentioned.
  for (const std::string& w : s.warnings) EXPECT_EQ(w.find("robots[id=2]"), std::string::npos);
  // And the stretch is where the curvature really exceeds omega_max / s_max = 0.25 1/m.
  const auto stretches = turnLimitedStretches(s.robot(1).path, s.robot(1).limits);
  ASSERT_FALSE(stretches.empty());
  for (const auto& t : stretches) {
    EXPECT_GT(std::abs(s.robot(1).path.curvature(0.5 * (t.from + t.to))), 0.25);
  }
}

TEST(Scenario, UnreadableFile) {
  try {
    loadScenario("/nonexistent/scenario.yaml");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scenario.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos);
  }
}

// One bad file per validation rule, and the field its message must name.
struct BadCase {
  const char* file;
  const char* field;
  const char* says;  // a phrase the message must contain
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, RefusedNamingFileAndField) {
  const BadCase& c = GetParam();
  const std::string path = dataFile(std::string("bad/scenario_") + c.file + ".yaml");
  try {
    loadScenario(path);
    FAIL() << path << " loaded, but it must be refused";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field(), c.field) << what;
    EXPECT_EQ(what.rfind(path + ": " + c.field + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(c.says), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BadScenario,
    ::testing::Values(
        BadCase{"missing_arena", "arena", "missing"},
        BadCase{"missing_d_safe", "planner.d_safe", "missing"},
        BadCase{"mistyped_s_max", "limits.s_max", "expected a number, got 'fast'"},
        BadCase{"mistyped_horizon", "planner.horizon", "expected an integer"},
        BadCase{"nan_s_max", "limits.s_max", "finite"},
        BadCase{"one_waypoint", "robots[id=2].waypoints", "at least 2 points, got 1"},
        BadCase{"malformed_waypoint", "robots[id=1].waypoints[1]", "[x, y]"},
        BadCase{"duplicate_robot_id", "robots[2].id", "duplicate robot id 2"},
        BadCase{"duplicate_tag_id", "robots[id=3].tag.id", "tag id 1"},
        BadCase{"s_min_nonzero", "limits.s_min", "must be 0"},
        BadCase{"robot_s_min_nonzero", "robots[id=2].limits.s_min", "must be 0"},
        BadCase{"s_max_zero", "limits.s_max", "must be > 0"},
        BadCase{"a_min_positive", "limits.a_min", "must be < 0"},
        BadCase{"a_max_zero", "limits.a_max", "must be > 0"},
        BadCase{"n_conn_too_large", "planner.n_conn", "number of other robots"},
        BadCase{"starts_too_close", "robots[id=2].waypoints[0]",
                "closer than the enforced safety distance"},
        BadCase{"goals_too_close", "robots[id=2].waypoints[1]",
                "closer than the enforced safety distance"},
        BadCase{"start_disconnected", "robots[id=3].waypoints[0]", "fewer than n_conn"},
        BadCase{"goal_disconnected", "robots[id=3].waypoints[1]", "fewer than n_conn"},
        BadCase{"path_leaves_arena", "robots[id=1].waypoints", "leaves the arena"},
        BadCase{"loop_not_closed", "robots[id=1].waypoints", "ends must meet"},
        BadCase{"unknown_field", "limits.s_maks", "unknown field"},
        BadCase{"key_not_a_name", "limits", "a key must be a plain name"},
        BadCase{"waypoint_far_outside", "robots[id=2].waypoints",
                "leaves the arena (4 x 4 m) at waypoint 1 (1, 410)"},
        BadCase{"arena_too_large", "arena.height", "must be in (0, 100] m, got 1e+09"},
        BadCase{"not_yaml", "(file)", "not valid YAML"},
        BadCase{"eta_d_and_radio", "planner.eta_d", "not both"},
        BadCase{"radio_bad_outage", "planner.radio.outage_threshold", "(0, 1)"},
        BadCase{"order_unknown_id", "planner.order", "robot id 7 is not in robots"},
        BadCase{"order_incomplete", "planner.order", "every robot exactly once"},
        BadCase{"start_speed_too_high", "robots[id=1].start_speed", "s_max"},
        BadCase{"dt_negative", "planner.dt", "must be > 0"},
        BadCase{"eta_d_below_d_safe", "planner.eta_d", "not beyond d_safe"},
        BadCase{"missing_tag", "robots[id=1].tag", "missing"},
        BadCase{"empty_robots", "robots", "non-empty"},
        BadCase{"missing_robot_id", "robots[0].id", "missing"},
        BadCase{"virtual_not_bool", "robots[id=2].virtual",
                "expected true or false, got 'simulated'"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.file); });
