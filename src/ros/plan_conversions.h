// RobotPlan: core struct <-> message. Messages from the network are validated before use:
// a malformed plan is rejected with a reason, never turned into a robot command.
#pragma once

#include <ros/time.h>

#include <string>

#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/planner/robot_plan.h"

namespace mvpc::ros_adapters {

// stamp: the instant the plan takes effect (run epoch + step * dt); it expires at stamp +
// its lifetime, or at its horizon's end if that is sooner.
mvpc_testbed::RobotPlan toMsg(const planner::RobotPlan& plan, const ros::Time& stamp);

// False (and *error says why) when the message is not a usable plan: sizes that differ,
// non-finite, negative or absurd values (dt outside [1 ms, 1000 s], speeds over 100 m/s,
// lengths or coordinates beyond 1e6 m), an empty horizon, a zero stamp, an expiry not
// after the stamp.
bool fromMsg(const mvpc_testbed::RobotPlan& msg, planner::RobotPlan* plan, std::string* error);

}  // namespace mvpc::ros_adapters
