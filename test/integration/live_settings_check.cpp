// rostest checker of a node's live-tuning server (planner_reconfigure.test,
// localiser_reconfigure.test), through its dynamic_reconfigure service as dynparam uses it:
//   1. ~loaded {name: value}: the server starts from the node's loaded settings (chosen
//      unlike the .cfg defaults), not from the defaults;
//   2. ~accepted {name: value}: a change within the bounds is accepted: the reply holds it;
//   3. ~rejected {name: value}: a change the node's validator refuses is rejected whole:
//      the reply still holds the accepted values (a .test without one filters this out).
// ~node names the node (e.g. /planner). Whether an accepted change takes effect is the
// core's unit tests' part (SequentialPlanner / Localiser::setSettings).
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <map>
#include <string>
#include <vector>

#include "live_settings.h"

namespace {

using Values = std::map<std::string, double>;

struct Check {
  std::string node;
  Values loaded, accepted, rejected;
};
Check g_check;  // read in main, after ros::init

template <typename Param>
bool lists(const std::vector<Param>& params, const std::string& name) {
  for (const Param& p : params)
    if (p.name == name) return true;
  return false;
}

template <typename Param, typename Value>
void add(std::vector<Param>* params, const std::string& name, Value value) {
  Param p;
  p.name = name;
  p.value = value;
  params->push_back(p);
}

// Asks for `changes` and returns the reply; each change is sent with the type the server
// holds the parameter as (in `current`). An empty request changes nothing: the reply is
// the current config.
dynamic_reconfigure::Config reconfigure(const Values& changes,
                                        const dynamic_reconfigure::Config& current = {}) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::Config& request = srv.request.config;
  for (const auto& [name, value] : changes) {
    if (lists(current.ints, name))
      add(&request.ints, name, static_cast<int>(value));
    else if (lists(current.bools, name))
      add(&request.bools, name, value != 0.0);
    else
      add(&request.doubles, name, value);
  }
  const std::string service = g_check.node + "/set_parameters";
  EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(30.0))) << service;
  EXPECT_TRUE(ros::service::call(service, srv)) << service;
  return srv.response.config;
}

void expectHolds(const dynamic_reconfigure::Config& reply_msg, const Values& expected) {
  const Values reply = mvpc::ros_adapters::cfgValues(reply_msg);
  for (const auto& [name, value] : expected) {
    ASSERT_TRUE(reply.count(name)) << name << " not in the reply";
    EXPECT_EQ(reply.at(name), value) << name;
  }
}

TEST(LiveSettingsServer, StartsFromTheLoadedSettings) {
  ASSERT_FALSE(g_check.loaded.empty());
  expectHolds(reconfigure({}), g_check.loaded);
}

TEST(LiveSettingsServer, AcceptsAChangeWithinTheBounds) {
  ASSERT_FALSE(g_check.accepted.empty());
  expectHolds(reconfigure(g_check.accepted, reconfigure({})), g_check.accepted);
}

TEST(LiveSettingsServer, RejectsAChangeTheValidatorRefuses) {
  ASSERT_FALSE(g_check.rejected.empty());
  expectHolds(reconfigure(g_check.rejected, reconfigure({})), g_check.accepted);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "live_settings_check");
  ros::NodeHandle private_nh("~");
  private_nh.getParam("node", g_check.node);
  private_nh.getParam("loaded", g_check.loaded);
  private_nh.getParam("accepted", g_check.accepted);
  private_nh.getParam("rejected", g_check.rejected);
  return RUN_ALL_TESTS();
}
