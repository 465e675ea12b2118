// Live tuning's .cfg files against the settings tables they mirror: every .cfg parameter
// names a settings field and carries that field's bounds and default (so the server's
// clamp and the validator agree, and the .cfg default is the struct's); settings survive
// the trip through a generated config.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "live_settings.h"
#include "mvpc_testbed/FollowerConfig.h"
#include "mvpc_testbed/LocaliserConfig.h"
#include "mvpc_testbed/PlannerConfig.h"
#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "mvpc_testbed/planner/planner.h"

using mvpc::ros_adapters::fieldForCfg;
using mvpc::scenario::SettingField;

namespace {

template <typename Config, typename Settings>
void expectCfgMirrors(const std::vector<SettingField<Settings>>& fields, const Settings& defaults) {
  dynamic_reconfigure::Config min, max, dflt;
  Config::__getMin__().__toMessage__(min);
  Config::__getMax__().__toMessage__(max);
  Config::__getDefault__().__toMessage__(dflt);
  using mvpc::ros_adapters::cfgValues;
  const std::map<std::string, double> mins = cfgValues(min), maxes = cfgValues(max),
                                      defaults_cfg = cfgValues(dflt);
  ASSERT_FALSE(mins.empty());
  for (const auto& [name, cfg_min] : mins) {
    const SettingField<Settings>* field = fieldForCfg(fields, name);
    ASSERT_NE(field, nullptr) << name << " names no settings field";
    EXPECT_EQ(cfg_min, field->min) << name;
    EXPECT_EQ(maxes.at(name), field->max) << name;
    EXPECT_EQ(defaults_cfg.at(name), field->get(defaults)) << name;
  }
}

}  // namespace

TEST(LiveSettings, CfgNamesAreTheFieldNamesWithUnderscores) {
  EXPECT_EQ(mvpc::ros_adapters::cfgName("along/kp"), "along_kp");
  EXPECT_EQ(mvpc::ros_adapters::cfgName("detector.decimation"), "detector_decimation");
  EXPECT_EQ(mvpc::ros_adapters::cfgName("rate"), "rate");
}

TEST(LiveSettings, FollowerCfgMirrorsTheFollowerFields) {
  using mvpc::control::FollowerSettings;
  expectCfgMirrors<mvpc_testbed::FollowerConfig>(
      mvpc::control::followerSettingFields(mvpc::scenario::Limits()), FollowerSettings());
}

TEST(LiveSettings, FollowerSettingsSurviveTheConfig) {
  using mvpc::control::FollowerSettings;
  const auto fields = mvpc::control::followerSettingFields(mvpc::scenario::Limits());
  FollowerSettings tuned;
  tuned.rate = 40.0;
  tuned.gains.along_kp = 1.5;
  tuned.gains.cross_ki = 3.0;
  const auto config = mvpc::ros_adapters::toConfig<mvpc_testbed::FollowerConfig>(fields, tuned);
  EXPECT_EQ(config.along_kp, 1.5);
  EXPECT_EQ(config.rate, 40.0);
  const FollowerSettings back = mvpc::ros_adapters::fromConfig(fields, config, FollowerSettings());
  EXPECT_EQ(mvpc::scenario::describeChanges(fields, tuned, back), "");
}

TEST(LiveSettings, PlannerCfgMirrorsTheTimeBudgets) {
  expectCfgMirrors<mvpc_testbed::PlannerConfig>(mvpc::planner::timeBudgetFields(),
                                                mvpc::planner::PlannerOptions());
}

TEST(LiveSettings, LocaliserCfgMirrorsTheLocaliserFields) {
  expectCfgMirrors<mvpc_testbed::LocaliserConfig>(mvpc::localisation::localiserSettingFields(),
                                                  mvpc::localisation::LocaliserConfig());
}

TEST(LiveSettings, LocaliserIntsAndBoolsSurviveTheConfig) {
  const auto fields = mvpc::localisation::localiserSettingFields();
  mvpc::localisation::LocaliserConfig tuned;
  tuned.detector.threads = 3;
  tuned.detector.refine_edges = false;
  tuned.detector.decimation = 2.0;
  const auto config = mvpc::ros_adapters::toConfig<mvpc_testbed::LocaliserConfig>(fields, tuned);
  EXPECT_EQ(config.detector_threads, 3);
  EXPECT_FALSE(config.detector_refine_edges);
  const auto back =
      mvpc::ros_adapters::fromConfig(fields, config, mvpc::localisation::LocaliserConfig());
  EXPECT_EQ(mvpc::scenario::describeChanges(fields, tuned, back), "");
  EXPECT_EQ(back.detector.threads, 3);
  EXPECT_FALSE(back.detector.refine_edges);
}
