// The nodes' check for unknown private parameters, without a roscore: which names of the
// node's namespace are covered by its settings, and what dynamic_reconfigure leaves there.
#include <gtest/gtest.h>

#include <algorithm>

#include "mvpc_testbed/FollowerConfig.h"
#include "mvpc_testbed/PlannerConfig.h"
#include "node_params.h"

namespace {

using mvpc::ros_adapters::reconfigureParamNames;
using mvpc::ros_adapters::unknownParamNames;
using Names = std::vector<std::string>;

TEST(UnknownParams, ATypoIsUnknown) {
  EXPECT_EQ(unknownParamNames({"pose_timout", "pose_timeout", "rate"}, {"pose_timeout", "rate"}),
            Names{"pose_timout"});
  EXPECT_EQ(unknownParamNames({}, {"rate"}), Names{});
  EXPECT_EQ(unknownParamNames({"rate"}, {}), Names{"rate"});
}

// A known name covers its map's entries (speed_bias/3), never a name it only begins
// (speed_biased), nor a name above it.
TEST(UnknownParams, AKnownNameCoversWhatIsUnderIt) {
  const Names known = {"speed_bias", "camera_render/blur_sigma"};
  EXPECT_EQ(unknownParamNames({"speed_bias", "speed_bias/3", "speed_bias/4/x"}, known), Names{});
  EXPECT_EQ(unknownParamNames({"speed_biased", "speed_bia", "camera_render/blur_sigm",
                               "camera_render/blur_sigma", "camera_render"},
                              known),
            (Names{"speed_biased", "speed_bia", "camera_render/blur_sigm", "camera_render"}));
}

// What a respawned node finds from its previous life's reconfigure server: one entry per
// .cfg parameter, by its .cfg name (along/kp is along_kp there).
TEST(UnknownParams, ReconfigureServersCopiesAreTheCfgNames) {
  const Names planner = reconfigureParamNames<mvpc_testbed::PlannerConfig>();
  std::vector<std::string> sorted = planner;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (Names{"max_cpu_time", "robot_time_budget", "round_time_budget"}));
  const Names follower = reconfigureParamNames<mvpc_testbed::FollowerConfig>();
  EXPECT_NE(std::find(follower.begin(), follower.end(), "along_kp"), follower.end());
  EXPECT_EQ(std::find(follower.begin(), follower.end(), "along/kp"), follower.end());
}

}  // namespace
