// RobotPlan: core struct <-> message. Messages from the network are validated before use:
// a malformed plan is rejected with a reason, never turned into a robot command.
#pragma once

#include <ros/time.h>

#include <string>

#include "mvpc_testbed/RobotPlan.h"
#include "mvpc_testbed/plan/plan_timeline.h"

namespace mvpc::ros_adapters {

// stamp: the instant the plan takes effect (run epoch + step * dt); expires: when a
// follower stops acting on it, at the latest (and by default) its horizon's end. The solver's
// telemetry fields are left zero (the planner node fills them: solve_stats_conversions.h).
mvpc_testbed::RobotPlan toMsg(const plan::RobotPlan& plan, const ros::Time& stamp,
                              const ros::Time& expires = ros::TIME_MAX);

// False (and *error says why) when the message is not a usable plan: sizes that differ,
// non-finite, negative or absurd values (dt outside [1 ms, 1000 s], speeds over 100 m/s,
// lengths or coordinates beyond 1e6 m), an empty horizon, a zero stamp, an expiry not
// after the stamp. Times in *scheduled are the message's stamps in seconds.
bool fromMsg(const mvpc_testbed::RobotPlan& msg, plan::ScheduledPlan* scheduled,
             std::string* error);

}  // namespace mvpc::ros_adapters
