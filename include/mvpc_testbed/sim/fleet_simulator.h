// Simulated two-wheeled differential-drive robots (seed 4.1-4.2): unicycle kinematics
// driven by each robot's commanded body speed and turn rate through wheel-speed
// saturation, an acceleration limit and a first-order actuator lag, with an optional
// per-robot speed bias and seeded process noise. Integrated at a fixed internal step,
// independent of how often commands arrive or advance() is called.
#pragma once

#include <map>
#include <random>
#include <vector>

#include "mvpc_testbed/path/planar_pose.h"

namespace mvpc::sim {

struct DriveSettings {
  double wheel_base = 0.16;              // m, distance between the wheels (> 0)
  double wheel_radius = 0.033;           // m (> 0)
  double max_wheel_speed = 10.0;         // rad/s (> 0)
  double max_wheel_acceleration = 15.0;  // rad/s^2 (> 0)
  double actuator_time_constant = 0.05;  // s, first-order lag of the wheel speeds (>= 0)
};

// Process noise: per internal step h, x and y each get sqrt(h) position_noise N(0, 1) and
// the heading sqrt(h) heading_noise N(0, 1). Only while a wheel turns and the robot is
// not blocked: a robot at rest does not drift.
struct NoiseSettings {
  double position_noise = 0.0;  // m/sqrt(s): random-walk density on x and y (>= 0)
  double heading_noise = 0.0;   // rad/sqrt(s) (>= 0)
};

class FleetSimulator {
 public:
  // Internal integration rates below this are refused: the wheel lag (50 ms) and the
  // acceleration ramp must be resolved by several steps.
  static constexpr double kMinIntegrationRate = 200.0;  // Hz

  // Throws std::invalid_argument when integration_rate_hz < kMinIntegrationRate or a
  // setting is out of its range (programming errors: the node validates first).
  FleetSimulator(double integration_rate_hz, const DriveSettings& drive, const NoiseSettings& noise,
                 unsigned seed);

  // A robot at rest at `initial`. speed_bias (> 0) multiplies the true wheel speeds
  // (1.03 = 3% fast, e.g. a wheel radius 3% larger than the controller assumes).
  // Throws std::invalid_argument for a duplicate id or a bad bias.
  void addRobot(int id, const path::PlanarPose& initial, double speed_bias = 1.0);

  // Body speed (m/s) and turn rate (rad/s); holds until the next command. Non-finite
  // values throw std::invalid_argument (the node rejects them before calling).
  void setCommand(int id, double v, double w);
  // Blocked: the wheels still follow the command but slip; the pose is frozen.
  void setBlocked(int id, bool blocked);

  // Integrates whole internal steps of 1/integration_rate_hz up to the requested total
  // time, carrying the remainder to the next call. seconds >= 0.
  void advance(double seconds);

  // s since construction: the instant the poses are at (a whole number of steps).
  double time() const;
  double integrationStep() const { return step_; }

  bool hasRobot(int id) const { return robots_.count(id) != 0; }
  std::vector<int> robotIds() const;  // ascending

  // Each throws std::out_of_range naming the id when it is unknown.
  path::PlanarPose pose(int id) const;  // true pose, yaw in [-pi, pi]
  double speed(int id) const;           // true body speed, m/s (0 while blocked)
  double turnRate(int id) const;        // true turn rate, rad/s (0 while blocked)

 private:
  struct Robot {
    path::PlanarPose pose;
    double speed_bias = 1.0;
    double target_left = 0.0, target_right = 0.0;  // rad/s, saturated command
    double left = 0.0, right = 0.0;                // rad/s, actual (before the bias)
    bool blocked = false;
  };

  Robot& find(int id);
  const Robot& find(int id) const;
  double followTarget(double actual, double target) const;
  void step(Robot& robot);

  double rate_;       // Hz, internal steps per second
  double step_;       // s
  double lag_decay_;  // exp(-step / actuator_time_constant): the lag over one step
  DriveSettings drive_;
  NoiseSettings noise_;
  std::mt19937 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::map<int, Robot> robots_;
  long long steps_done_ = 0;
  double requested_time_ = 0.0;  // s, sum of all advance() arguments
};

}  // namespace mvpc::sim
