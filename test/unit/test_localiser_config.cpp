// The localiser's settings files: the shipped ones load with the values they state; every
// malformed one in test/data/bad/settings_* is refused with a message naming the file and
// the field.
#include <gtest/gtest.h>

#include <string>

#include "expect_refused.h"
#include "mvpc_testbed/localisation/localiser_config.h"

using namespace mvpc::localisation;

namespace {
const std::string kSource = MVPC_SOURCE_DIR;

using mvpc::test::expectRefused;
using BadSettings = mvpc::test::BadFile;
}  // namespace

TEST(LocaliserConfig, ShippedSettingsLoad) {
  const LocaliserConfig c = loadLocaliserConfig(kSource + "/config/localiser.yaml");
  EXPECT_EQ(c.detector.family, "tag36h11");
  EXPECT_EQ(c.detector.threads, 2);
  EXPECT_DOUBLE_EQ(c.tracking.window_margin, 10.0);
  EXPECT_DOUBLE_EQ(c.fusion.max_age, 0.05);
  EXPECT_DOUBLE_EQ(c.lost_after, 1.0);
  const std::vector<CameraConfig> cameras = loadCameraList(kSource + "/config/sim_cameras.yaml");
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0].name, "overhead");
  EXPECT_EQ(cameras[0].intrinsics_file, kSource + "/calibration/overhead_intrinsics.yaml");
  EXPECT_DOUBLE_EQ(cameras[0].rate, 15.0);
  EXPECT_FALSE(cameras[0].compressed);
}

class BadLocaliserSettings : public testing::TestWithParam<BadSettings> {};

TEST_P(BadLocaliserSettings, IsRefusedNamingFileAndField) {
  expectRefused(GetParam(), loadLocaliserConfig);
}

INSTANTIATE_TEST_SUITE_P(
    SettingsFiles, BadLocaliserSettings,
    testing::Values(
        BadSettings{"settings_localiser_not_yaml.yaml", "(file)", "not valid YAML"},
        BadSettings{"settings_localiser_unknown_section.yaml", "detection", "unknown field"},
        BadSettings{"settings_localiser_decimation_zero.yaml", "detector.decimation",
                    "0 is outside [1, 8]"},
        BadSettings{"settings_localiser_threads_fraction.yaml", "detector.threads",
                    "expected an integer, got '2.5'"},
        BadSettings{"settings_localiser_unknown_family.yaml", "detector.family",
                    "unknown AprilTag family 'tag99h99'"},
        BadSettings{"settings_localiser_refine_edges_not_bool.yaml", "detector.refine_edges",
                    "expected true or false, got 'sometimes'"},
        BadSettings{"settings_localiser_tracking_not_a_map.yaml", "tracking",
                    "expected a map of fields"},
        BadSettings{"settings_localiser_max_age_negative.yaml", "fusion.max_age",
                    "-0.05 is outside [0.001, 10]"},
        BadSettings{"settings_localiser_nan_lost_after.yaml", "lost_after", "must be finite"},
        BadSettings{"no_such_settings.yaml", "(file)", "cannot be opened"}));

class BadCameraList : public testing::TestWithParam<BadSettings> {};

TEST_P(BadCameraList, IsRefusedNamingFileAndField) { expectRefused(GetParam(), loadCameraList); }

INSTANTIATE_TEST_SUITE_P(
    CameraLists, BadCameraList,
    testing::Values(
        BadSettings{"settings_cameras_empty_list.yaml", "cameras",
                    "a non-empty list of cameras is required"},
        BadSettings{"settings_cameras_entry_not_map.yaml", "cameras[0]", "must be a map"},
        BadSettings{"settings_cameras_missing_intrinsics.yaml", "cameras[0].intrinsics", "missing"},
        BadSettings{"settings_cameras_duplicate_name.yaml", "cameras[1].name",
                    "camera 'overhead' listed twice"},
        BadSettings{"settings_cameras_name_with_slash.yaml", "cameras[0].name",
                    "without '/' or spaces"},
        BadSettings{"settings_cameras_rate_zero.yaml", "cameras[0].rate",
                    "0 is outside [0.1, 1000]"},
        BadSettings{"settings_cameras_bad_transport.yaml", "cameras[0].transport",
                    "'jpeg': expected raw or compressed"},
        BadSettings{"settings_cameras_unknown_field.yaml", "cameras[0].fps", "unknown field"},
        BadSettings{"settings_cameras_key_not_a_name.yaml", "cameras[0]",
                    "a key must be a plain name"},
        BadSettings{"no_such_cameras.yaml", "(file)", "cannot be opened"}));

// The validator the loader runs is the one live tuning runs: it names the field as the
// settings file does.
TEST(LocaliserConfig, CheckNamesTheField) {
  mvpc::localisation::LocaliserConfig c;
  EXPECT_FALSE(mvpc::localisation::checkLocaliserConfig(c));
  c.detector.decimation = 0.5;
  auto problem = mvpc::localisation::checkLocaliserConfig(c);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "detector.decimation = 0.5 is outside [1, 8]");
  c = mvpc::localisation::LocaliserConfig();
  c.tracking.threads = 65;
  problem = mvpc::localisation::checkLocaliserConfig(c);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->text(), "tracking.threads = 65 is outside [1, 64]");
  c = mvpc::localisation::LocaliserConfig();
  c.fusion.max_age = 0.1;
  c.detector.refine_edges = false;
  EXPECT_EQ(mvpc::scenario::describeChanges(mvpc::localisation::localiserSettingFields(),
                                            mvpc::localisation::LocaliserConfig(), c),
            "detector.refine_edges 1 -> 0, fusion.max_age 0.05 -> 0.1");
}
