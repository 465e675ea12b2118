#include "mvpc_testbed/run/command_timeouts.h"

#include <algorithm>

#include "mvpc_testbed/check/check.h"

namespace mvpc::run {

CommandTimeouts::CommandTimeouts(double timeout) : timeout_(timeout) { MVPC_CHECK(timeout > 0.0); }

void CommandTimeouts::command(int robot_id, bool moving, double t) {
  Robot& robot = robots_[robot_id];
  robot.moving = moving;
  robot.command_time = t;
}

void CommandTimeouts::cancel(int robot_id) { robots_[robot_id].moving = false; }

double CommandTimeouts::nextTimeout() const {
  double next = std::numeric_limits<double>::infinity();
  for (const auto& [id, robot] : robots_)
    if (robot.moving) next = std::min(next, robot.command_time + timeout_);
  return next;
}

std::vector<int> CommandTimeouts::expire(double t) {
  std::vector<int> expired;
  for (auto& [id, robot] : robots_) {
    if (!robot.moving || robot.command_time + timeout_ > t) continue;
    robot.moving = false;
    ++robot.timeouts;
    expired.push_back(id);
  }
  return expired;
}

const CommandTimeouts::Robot* CommandTimeouts::find(int robot_id) const {
  const auto robot = robots_.find(robot_id);
  return robot == robots_.end() ? nullptr : &robot->second;
}

bool CommandTimeouts::moving(int robot_id) const {
  const Robot* robot = find(robot_id);
  return robot && robot->moving;
}

double CommandTimeouts::lastCommand(int robot_id) const {
  const Robot* robot = find(robot_id);
  return robot ? robot->command_time : 0.0;
}

long CommandTimeouts::timeouts(int robot_id) const {
  const Robot* robot = find(robot_id);
  return robot ? robot->timeouts : 0;
}

}  // namespace mvpc::run
