// The scenario on /scenario: the message the planner latches gives back the scenario and
// its range in force; an old bag's std_msgs/String (header line + YAML) does too; the
// parts of one recording are told by their scenario, not the planner's settings.
#include <gtest/gtest.h>

#include "mvpc_testbed/scenario/scenario_loader.h"
#include "scenario_conversions.h"

namespace {

using mvpc::ros_adapters::fromLegacyScenarioString;
using mvpc::ros_adapters::fromMsg;
using mvpc::ros_adapters::RecordedScenario;
using mvpc::ros_adapters::scenarioOf;
using mvpc::ros_adapters::toScenarioInfo;

const std::string kFile = MVPC_SOURCE_DIR "/config/scenarios/two_robots_crossing.yaml";

TEST(ScenarioConversions, MessageCarriesTheScenarioItsRangeAndTheSettings) {
  const mvpc::scenario::Scenario sc = mvpc::scenario::loadScenario(kFile);
  const mvpc_testbed::ScenarioInfo msg = toScenarioInfo(sc, {{"pose_timeout", "0.3"}});
  EXPECT_EQ(msg.name, "two_robots_crossing");
  EXPECT_EQ(msg.source, kFile);
  EXPECT_EQ(msg.text, sc.text);
  EXPECT_EQ(msg.eta_d, 3.0);
  ASSERT_EQ(msg.settings.size(), 1u);
  EXPECT_EQ(msg.settings[0].key, "pose_timeout");
  EXPECT_EQ(msg.settings[0].value, "0.3");

  const RecordedScenario recorded = fromMsg(msg);
  std::vector<std::string> warnings;
  const mvpc::scenario::Scenario back = scenarioOf(recorded, "bag /scenario", &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(back.source, kFile);
  EXPECT_EQ(back.planner.eta_d, 3.0);
  EXPECT_EQ(back.robots.size(), 2u);
  EXPECT_EQ(recorded.settings, (mvpc::ros_adapters::SettingTexts{{"pose_timeout", "0.3"}}));
}

TEST(ScenarioConversions, RecordedRangeWinsOverTheTexts) {
  mvpc::scenario::Scenario sc = mvpc::scenario::loadScenario(kFile);
  sc.planner.eta_d = 2.25;  // as derived by the run's radio model
  std::vector<std::string> warnings;
  const mvpc::scenario::Scenario back = scenarioOf(fromMsg(toScenarioInfo(sc, {})), "x", &warnings);
  EXPECT_EQ(back.planner.eta_d, 2.25);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "the bag's /scenario announces eta_d 2.25 m, its text gives 3.000000 m: using the "
            "announced one");
}

TEST(ScenarioConversions, LegacyStringWithItsHeaderLine) {
  const std::string yaml = mvpc::scenario::loadScenario(kFile).text;
  const RecordedScenario recorded =
      fromLegacyScenarioString("# scenario /lab/crossing.yaml; eta_d: 2.07123 m\n" + yaml);
  EXPECT_EQ(recorded.source, "/lab/crossing.yaml");
  ASSERT_TRUE(recorded.eta_d);
  EXPECT_EQ(*recorded.eta_d, 2.07123);
  EXPECT_EQ(recorded.text, yaml);
  EXPECT_TRUE(recorded.settings.empty());
  std::vector<std::string> warnings;
  const mvpc::scenario::Scenario sc = scenarioOf(recorded, "old.bag /scenario", &warnings);
  EXPECT_EQ(sc.source, "/lab/crossing.yaml");
  EXPECT_EQ(sc.planner.eta_d, 2.07123);
  EXPECT_EQ(warnings.size(), 1u);
}

// The header printed eta_d to 6 significant digits: within that, the text's own value
// (all its digits) is kept, without a warning.
TEST(ScenarioConversions, LegacyHeaderWithinItsPrintedDigitsKeepsTheText) {
  const std::string yaml = mvpc::scenario::loadScenario(kFile).text;
  std::vector<std::string> warnings;
  const mvpc::scenario::Scenario sc = scenarioOf(
      fromLegacyScenarioString("# scenario a.yaml; eta_d: 3.000001 m\n" + yaml), "x", &warnings);
  EXPECT_EQ(sc.planner.eta_d, 3.0);
  EXPECT_TRUE(warnings.empty());
}

TEST(ScenarioConversions, LegacyStringWithoutAHeaderIsAllYaml) {
  const std::string yaml = mvpc::scenario::loadScenario(kFile).text;
  for (const std::string& data : {yaml, "# scenario a.yaml; eta_d: lots m\n" + yaml,
                                  "# scenario a.yaml; eta_d: 1e999 m\n" + yaml}) {
    const RecordedScenario recorded = fromLegacyScenarioString(data);
    EXPECT_EQ(recorded.text, data);
    EXPECT_FALSE(recorded.eta_d) << data.substr(0, 40);
    EXPECT_TRUE(recorded.source.empty());
    std::vector<std::string> warnings;
    EXPECT_EQ(scenarioOf(recorded, "x", &warnings).planner.eta_d, 3.0);
  }
}

}  // namespace

// The parts of one recording: the same scenario and range; a planner restarted mid-run
// may publish other settings.
TEST(ScenarioConversions, SameScenarioWhateverTheSettings) {
  const mvpc::scenario::Scenario sc = mvpc::scenario::loadScenario(kFile);
  const RecordedScenario first = fromMsg(toScenarioInfo(sc, {{"max_cpu_time", "0.1"}}));
  RecordedScenario restarted = fromMsg(toScenarioInfo(sc, {{"max_cpu_time", "0.2"}}));
  EXPECT_TRUE(mvpc::ros_adapters::sameScenario(first, restarted));
  restarted.eta_d = 2.0;
  EXPECT_FALSE(mvpc::ros_adapters::sameScenario(first, restarted));
  EXPECT_FALSE(mvpc::ros_adapters::sameScenario(first, fromLegacyScenarioString(sc.text)));
}
