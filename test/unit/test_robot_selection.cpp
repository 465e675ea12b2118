// Choosing the robots a node handles (~robots of sim_node and localiser_node): all, the
// real or the virtual ones, or listed ids, in the scenario's order; a selection of no robot
// or of a stranger is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mvpc_testbed/scenario/robot_selection.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {

// good_three_robots.yaml (ids 1, 2, 3) with `virtual: true` on the robots `virtual_ids`.
Scenario threeRobots(const std::vector<int>& virtual_ids) {
  std::ifstream f(std::string(MVPC_SOURCE_DIR) + "/test/data/good_three_robots.yaml");
  std::stringstream text;
  text << f.rdbuf();
  std::string yaml = text.str();
  for (int id : virtual_ids) {
    const std::string line = "  - id: " + std::to_string(id) + "\n";
    yaml.insert(yaml.find(line) + line.size(), "    virtual: true\n");
  }
  return parseScenario(yaml, "three.yaml");
}

RobotSelection named(const std::string& name) {
  const auto selection = robotSelectionNamed(name);
  EXPECT_TRUE(selection) << name;
  return selection.value_or(RobotSelection{});
}

std::string refusal(const Scenario& scenario, const RobotSelection& selection) {
  try {
    selectRobots(scenario, selection);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RobotSelection, ByKind) {
  const Scenario s = threeRobots({1, 3});
  EXPECT_EQ(selectRobots(s, named("all")), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(selectRobots(s, named("real")), (std::vector<int>{2}));
  EXPECT_EQ(selectRobots(s, named("virtual")), (std::vector<int>{1, 3}));
  EXPECT_FALSE(robotSelectionNamed("simulated"));
  EXPECT_EQ(describe(named("virtual")), "virtual");
}

TEST(RobotSelection, ByIdsInTheScenariosOrder) {
  const Scenario s = threeRobots({});
  const RobotSelection listed{RobotSelection::Kind::kIds, {3, 1}};
  EXPECT_EQ(selectRobots(s, listed), (std::vector<int>{1, 3}));
  EXPECT_EQ(describe(listed), "[3, 1]");
}

TEST(RobotSelection, RefusesStrangersRepeatsAndNothing) {
  const Scenario s = threeRobots({});
  EXPECT_NE(refusal(s, {RobotSelection::Kind::kIds, {2, 7}}).find("robot 7 is not in scenario"),
            std::string::npos);
  EXPECT_NE(refusal(s, {RobotSelection::Kind::kIds, {2, 2}}).find("robot 2 is listed twice"),
            std::string::npos);
  EXPECT_NE(refusal(s, {RobotSelection::Kind::kIds, {}}).find("selects no robot"),
            std::string::npos);
  EXPECT_NE(refusal(s, named("virtual")).find("no robot is marked virtual"), std::string::npos);
  EXPECT_NE(refusal(threeRobots({1, 2, 3}), named("real")).find("every robot is marked virtual"),
            std::string::npos);
}

TEST(RobotSelection, OnlyRobotsKeepsThoseAndTheRest) {
  const Scenario s = threeRobots({2});
  const Scenario part = onlyRobots(s, {3, 2});
  EXPECT_EQ(part.robotIds(), (std::vector<int>{2, 3}));
  EXPECT_TRUE(part.robot(2).is_virtual);
  EXPECT_EQ(part.robot(3).tag.id, 2);
  EXPECT_DOUBLE_EQ(part.planner.d_safe, 0.4);
  EXPECT_DOUBLE_EQ(part.arena.width, 4.0);
}
