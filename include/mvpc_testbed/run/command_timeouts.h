// The simulator's command watchdog (sim_node), without ROS: a robot whose last moving
// command is older than the timeout stops, as robot drivers do. Times are seconds of sim
// time, passed in. The caller integrates no further than nextTimeout() at a time, so a
// robot stops at the instant its command expires, not at the end of a longer step.
#pragma once

#include <limits>
#include <map>
#include <vector>

namespace mvpc::run {

class CommandTimeouts {
 public:
  explicit CommandTimeouts(double timeout);  // s, > 0

  // A command for `robot_id` arrived at `t`; moving: not a stop (v or w non-zero).
  void command(int robot_id, bool moving, double t);
  // The robot was stopped without a command (one rejected): nothing left to time out.
  void cancel(int robot_id);

  // The earliest instant a moving command times out (infinity: none is watched).
  double nextTimeout() const;
  // The robots whose moving command has timed out by `t` (command + timeout <= t), in id
  // order: each is counted and no longer watched; the caller stops them.
  std::vector<int> expire(double t);

  // Whether the robot's last command was a moving one still watched.
  bool moving(int robot_id) const;
  // When the robot's last command arrived (s; 0 before any).
  double lastCommand(int robot_id) const;
  // How often the robot was stopped for want of a fresh command.
  long timeouts(int robot_id) const;

 private:
  struct Robot {
    bool moving = false;
    double command_time = 0.0;
    long timeouts = 0;
  };
  const Robot* find(int robot_id) const;

  double timeout_;
  std::map<int, Robot> robots_;
};

}  // namespace mvpc::run
