// The generator's scenarios pass the loader's full validation for every N up to 100,
// in an arena whose area grows in proportion to N.
#include <gtest/gtest.h>

#include <cmath>

#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

class GeneratedScenario : public ::testing::TestWithParam<int> {};

TEST_P(GeneratedScenario, ValidAndScaled) {
  GeneratorSettings g;
  g.robots = GetParam();
  const Scenario s = parseScenario(generateScenarioYaml(g), "generated");
  ASSERT_EQ(static_cast<int>(s.robots.size()), g.robots);
  // Area per robot no smaller than the five-robot arena's 4.5^2 / 5 m^2.
  EXPECT_GE(s.arena.width * s.arena.height, 4.5 * 4.5 / 5.0 * g.robots * (1.0 - 1e-9));
  EXPECT_EQ(s.planner.n_conn, std::min(2, g.robots - 1));
  // In every full group of five, paths cross (a pair on one row whose left-right order
  // flips between start and goal).
  if (g.robots >= 5) {
    bool crossing = false;
    for (const Robot& a : s.robots) {
      for (const Robot& b : s.robots) {
        crossing |= a.start().y() == b.start().y() && a.start().x() < b.start().x() &&
                    a.goal().x() > b.goal().x();
      }
    }
    EXPECT_TRUE(crossing);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, GeneratedScenario,
                         ::testing::Values(1, 2, 3, 5, 10, 20, 37, 50, 100));

TEST(GeneratedScenario, LoopPathsAreClosed) {
  GeneratorSettings g;
  g.robots = 20;
  g.loop = true;
  const Scenario s = parseScenario(generateScenarioYaml(g), "generated");
  for (const Robot& r : s.robots) EXPECT_TRUE(r.path.closed()) << r.id;
}

TEST(GeneratedScenario, RefusesImpossibleSettings) {
  GeneratorSettings g;
  g.robots = 101;
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);
  g.robots = 5;
  g.spacing = 0.3;  // below d_safe
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);
}
