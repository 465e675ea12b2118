// The generator's scenarios pass the loader's full validation for every N up to 100,
// in an arena whose area grows in proportion to N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/safety_distance.h"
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

// --- shared-arena layouts ---

namespace {

// Least distance from point p to robot r's path, sampled every centimetre.
double distanceToPath(const Eigen::Vector2d& p, const Robot& r) {
  double best = 1e9;
  for (double u = 0.0; u <= r.path.length(); u += 0.01) {
    best = std::min(best, (r.path.position(u) - p).norm());
  }
  return std::min(best, (r.path.position(r.path.length()) - p).norm());
}

// Whether the two paths come within d of each other anywhere (10 cm samples).
bool pathsWithin(const Robot& a, const Robot& b, double d) {
  std::vector<Eigen::Vector2d> on_b;
  for (double u = 0.0; u <= b.path.length(); u += 0.1) on_b.push_back(b.path.position(u));
  for (double u = 0.0; u <= a.path.length(); u += 0.1) {
    const Eigen::Vector2d p = a.path.position(u);
    for (const Eigen::Vector2d& q : on_b) {
      if ((p - q).norm() < d) return true;
    }
  }
  return false;
}

struct SharedCase {
  GeneratorLayout layout;
  int robots;
  int n_conn;
};

std::string caseName(const ::testing::TestParamInfo<SharedCase>& info) {
  return layoutName(info.param.layout) + "_" + std::to_string(info.param.robots) + "_conn" +
         std::to_string(info.param.n_conn);
}

std::vector<SharedCase> sharedCases() {
  std::vector<SharedCase> cases;
  for (const GeneratorLayout l : allLayouts()) {
    if (l == GeneratorLayout::kTiles) continue;
    // n_conn only moves eta_d: one value per size, all three over the sizes.
    for (const int n : {1, 2, 4, 7, 12, 20}) cases.push_back({l, n, n % 3});
  }
  return cases;
}

}  // namespace

class SharedLayout : public ::testing::TestWithParam<SharedCase> {};

// Over ten seeds: the scenario loads; no start or goal lies within 1.1 times the pair's
// enforced safety distance of another robot's path (so that no robot parked there blocks
// the other); the robots share the arena (at least N / 2 pairs of paths come within that
// distance of each other somewhere), yet every pair can pass (the coordination
// diagrams, coordination_diagram.h); the fast share has the fast s_max.
TEST_P(SharedLayout, LoadsWithStartsAndGoalsClearOfOtherPaths) {
  const SharedCase c = GetParam();
  for (unsigned seed = 1; seed <= 10; ++seed) {
    GeneratorSettings g;
    g.layout = c.layout;
    g.robots = c.robots;
    g.n_conn = c.n_conn;
    g.seed = seed;
    g.fast_fraction = 0.25;
    const Scenario s = parseScenario(generateScenarioYaml(g), "generated");
    ASSERT_EQ(static_cast<int>(s.robots.size()), c.robots);
    EXPECT_EQ(s.planner.n_conn, std::min(c.n_conn, c.robots - 1));
    EXPECT_NO_THROW(requireCoordination(s)) << "seed " << seed;
    int fast = 0, interacting = 0;
    for (const Robot& a : s.robots) {
      fast += a.limits.s_max == g.fast_s_max ? 1 : 0;
      for (const Robot& b : s.robots) {
        if (a.id == b.id) continue;
        const double d = enforcedSafeDistance(s.planner, a.limits, b.limits);
        EXPECT_GT(distanceToPath(a.start(), b), 1.1 * d)
            << "seed " << seed << ": robot " << a.id << "'s start on robot " << b.id << "'s path";
        EXPECT_GT(distanceToPath(a.goal(), b), 1.1 * d)
            << "seed " << seed << ": robot " << a.id << "'s goal on robot " << b.id << "'s path";
        if (a.id < b.id) interacting += pathsWithin(a, b, d) ? 1 : 0;
      }
    }
    EXPECT_EQ(fast, static_cast<int>(std::lround(0.25 * c.robots))) << "seed " << seed;
    if (c.robots >= 4) {
      EXPECT_GE(interacting, c.robots / 2) << "seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, SharedLayout, ::testing::ValuesIn(sharedCases()), caseName);

// Crossing lane grids: every horizontal path crosses every vertical one, and no two
// parallel lanes come within the enforced safety distance.
TEST(SharedLayout, LaneGridCrossesEveryPerpendicularPair) {
  GeneratorSettings g;
  g.layout = GeneratorLayout::kLaneGrid;
  g.robots = 6;
  const Scenario s = parseScenario(generateScenarioYaml(g), "generated");
  for (const Robot& a : s.robots) {
    for (const Robot& b : s.robots) {
      if (a.id >= b.id) continue;
      const bool a_horizontal = a.start().y() == a.goal().y();
      const bool b_horizontal = b.start().y() == b.goal().y();
      const double lane_gap = a_horizontal ? std::abs(a.start().y() - b.start().y())
                                           : std::abs(a.start().x() - b.start().x());
      if (a_horizontal == b_horizontal) {
        EXPECT_GT(lane_gap, enforcedSafeDistance(s.planner, a.limits, b.limits));
      } else {
        EXPECT_TRUE(pathsWithin(a, b, 0.1)) << a.id << " and " << b.id << " do not cross";
      }
    }
  }
}

// Circle: goals nearly opposite the starts (the path's chord within a slot and a half of
// a diameter), and no path through the centre (the keep-right offset).
TEST(SharedLayout, CircleKeepsRightOfTheCentre) {
  GeneratorSettings g;
  g.layout = GeneratorLayout::kCircle;
  g.robots = 8;
  const Scenario s = parseScenario(generateScenarioYaml(g), "generated");
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Robot& r : s.robots) centre += r.start() / 8.0;
  const double radius = (s.robots.front().start() - centre).norm();
  for (const Robot& r : s.robots) {
    EXPECT_NEAR((r.start() - centre).norm(), radius, 1e-6);
    // A chord of 2 R cos(1.5 slot / 2) or longer: at most a slot and a half off opposite.
    EXPECT_GT((r.goal() - r.start()).norm(), 2.0 * radius * std::cos(0.75 * 2.0 * M_PI / 8) - 1e-9);
    EXPECT_GT(distanceToPath(centre, r), 0.3 * radius) << r.id;
  }
}

TEST(SharedLayout, RefusesWhatItCannotMake) {
  GeneratorSettings g;
  g.layout = GeneratorLayout::kRowShuffle;
  g.loop = true;
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);  // loops: tiles only
  g.loop = false;
  g.fast_fraction = 1.5;
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);
  g.fast_fraction = 0.5;
  g.fast_s_max = 0.1;  // not faster than s_max
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);
  g.fast_s_max = 0.25;
  g.layout = GeneratorLayout::kCorridor;
  g.robots = 100;
  g.spacing = 1.2;  // a 119 m column
  EXPECT_THROW(generateScenarioYaml(g), std::invalid_argument);
}

TEST(SharedLayout, LayoutNamesRoundTrip) {
  for (const GeneratorLayout l : allLayouts()) EXPECT_EQ(parseLayout(layoutName(l)), l);
  EXPECT_FALSE(parseLayout("spiral").has_value());
  GeneratorSettings g;
  g.layout = GeneratorLayout::kCircle;
  g.robots = 8;
  g.seed = 4;
  g.fast_fraction = 0.25;
  EXPECT_EQ(generatorCommand(g),
            "generate_scenario --layout circle --robots 8 --seed 4 --fast-fraction 0.25");
}

// The shipped suite (config/scenarios/suite/, scripts/make_suite): at least 30 shared-
// arena scenarios of N = 4 to 20 over every shared layout and n_conn 0, 1, 2, each one
// exactly what the command in its first line writes.
TEST(ShippedSuite, ReproducedByTheCommandInEachHeader) {
  const std::string dir = std::string(MVPC_SOURCE_DIR) + "/config/scenarios/suite";
  std::set<std::string> layouts;
  std::set<int> n_conn;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string prefix = "# Generated by generate_scenario";
    ASSERT_EQ(text.rfind(prefix, 0), 0u) << entry.path();
    std::istringstream command(text.substr(prefix.size(), text.find('\n') - prefix.size()));
    GeneratorSettings g;
    for (std::string option, value; command >> option >> value;) {
      if (option == "--layout") g.layout = *parseLayout(value);
      if (option == "--robots") g.robots = std::stoi(value);
      if (option == "--seed") g.seed = static_cast<unsigned>(std::stoul(value));
      if (option == "--n-conn") g.n_conn = std::stoi(value);
      if (option == "--fast-fraction") g.fast_fraction = std::stod(value);
    }
    EXPECT_EQ(generateScenarioYaml(g), text) << entry.path();
    const Scenario s = parseScenario(text, entry.path().string());
    EXPECT_GE(s.robots.size(), 4u);
    EXPECT_LE(s.robots.size(), 20u);
    layouts.insert(layoutName(g.layout));
    n_conn.insert(s.planner.n_conn);
  }
  EXPECT_GE(files, 30);
  EXPECT_EQ(layouts.size(), allLayouts().size() - 1);  // every layout but tiles
  EXPECT_EQ(n_conn, (std::set<int>{0, 1, 2}));
}
