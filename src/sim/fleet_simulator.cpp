#include "mvpc_testbed/sim/fleet_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mvpc::sim {
namespace {

// Wheel speeds closer to their target than this are set to it, so that a lag that has
// decayed stops counting as motion (the noise only acts while a wheel turns).
constexpr double kSettledWheelSpeed = 1e-9;  // rad/s
// advance() totals within this fraction of a step of a whole step count reach it, so
// that summing many short intervals does not lose a step to rounding.
constexpr double kStepCountTolerance = 1e-6;

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("FleetSimulator: " + what);
}

bool positiveFinite(double value) { return std::isfinite(value) && value > 0.0; }
bool nonNegativeFinite(double value) { return std::isfinite(value) && value >= 0.0; }

// sin(x) / x, without the cancellation near 0.
double sinc(double x) { return std::abs(x) < 1e-4 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }

}  // namespace

FleetSimulator::FleetSimulator(double integration_rate_hz, const DriveSettings& drive,
                               const NoiseSettings& noise, unsigned seed)
    : drive_(drive), noise_(noise), random_(seed) {
  require(std::isfinite(integration_rate_hz) && integration_rate_hz >= kMinIntegrationRate,
          "integration rate " + std::to_string(integration_rate_hz) + " Hz is below " +
              std::to_string(kMinIntegrationRate) + " Hz");
  require(positiveFinite(drive.wheel_base), "wheel_base must be > 0");
  require(positiveFinite(drive.wheel_radius), "wheel_radius must be > 0");
  require(positiveFinite(drive.max_wheel_speed), "max_wheel_speed must be > 0");
  require(positiveFinite(drive.max_wheel_acceleration), "max_wheel_acceleration must be > 0");
  require(nonNegativeFinite(drive.actuator_time_constant), "actuator_time_constant must be >= 0");
  require(nonNegativeFinite(noise.position_noise), "position_noise must be >= 0");
  require(nonNegativeFinite(noise.heading_noise), "heading_noise must be >= 0");
  rate_ = integration_rate_hz;
  step_ = 1.0 / integration_rate_hz;
  lag_decay_ =
      drive.actuator_time_constant > 0.0 ? std::exp(-step_ / drive.actuator_time_constant) : 0.0;
}

void FleetSimulator::addRobot(int id, const path::PlanarPose& initial, double speed_bias) {
  require(!hasRobot(id), "robot " + std::to_string(id) + " added twice");
  require(std::isfinite(initial.x) && std::isfinite(initial.y) && std::isfinite(initial.yaw),
          "robot " + std::to_string(id) + ": initial pose not finite");
  require(positiveFinite(speed_bias), "robot " + std::to_string(id) + ": speed bias must be > 0");
  Robot robot;
  robot.pose = initial;
  robot.pose.yaw = std::remainder(initial.yaw, 2.0 * M_PI);
  robot.speed_bias = speed_bias;
  robots_.emplace(id, robot);
}

void FleetSimulator::setCommand(int id, double v, double w) {
  Robot& robot = find(id);
  require(std::isfinite(v) && std::isfinite(w),
          "robot " + std::to_string(id) + ": command not finite");
  const double half_track = 0.5 * w * drive_.wheel_base;
  double left = (v - half_track) / drive_.wheel_radius;
  double right = (v + half_track) / drive_.wheel_radius;
  // Scaling both wheels by the same factor keeps the commanded curvature w / v.
  const double fastest = std::max(std::abs(left), std::abs(right));
  if (fastest > drive_.max_wheel_speed) {
    left *= drive_.max_wheel_speed / fastest;
    right *= drive_.max_wheel_speed / fastest;
  }
  robot.target_left = left;
  robot.target_right = right;
}

void FleetSimulator::setBlocked(int id, bool blocked) { find(id).blocked = blocked; }

void FleetSimulator::advance(double seconds) {
  require(nonNegativeFinite(seconds), "advance by " + std::to_string(seconds) + " s");
  requested_time_ += seconds;
  const auto target_steps =
      static_cast<long long>(std::floor(requested_time_ * rate_ + kStepCountTolerance));
  for (; steps_done_ < target_steps; ++steps_done_) {
    for (auto& entry : robots_) step(entry.second);
  }
}

double FleetSimulator::time() const { return static_cast<double>(steps_done_) / rate_; }

std::vector<int> FleetSimulator::robotIds() const {
  std::vector<int> ids;
  ids.reserve(robots_.size());
  for (const auto& entry : robots_) ids.push_back(entry.first);
  return ids;
}

path::PlanarPose FleetSimulator::pose(int id) const { return find(id).pose; }

double FleetSimulator::speed(int id) const {
  const Robot& robot = find(id);
  if (robot.blocked) return 0.0;
  return robot.speed_bias * drive_.wheel_radius * 0.5 * (robot.left + robot.right);
}

double FleetSimulator::turnRate(int id) const {
  const Robot& robot = find(id);
  if (robot.blocked) return 0.0;
  return robot.speed_bias * drive_.wheel_radius * (robot.right - robot.left) / drive_.wheel_base;
}

const FleetSimulator::Robot& FleetSimulator::find(int id) const {
  const auto it = robots_.find(id);
  if (it == robots_.end()) {
    throw std::out_of_range("FleetSimulator: no robot " + std::to_string(id));
  }
  return it->second;
}

FleetSimulator::Robot& FleetSimulator::find(int id) {
  return const_cast<Robot&>(static_cast<const FleetSimulator&>(*this).find(id));
}

double FleetSimulator::followTarget(double actual, double target) const {
  // The lag's exact response over one step, then the acceleration bound on the change.
  const double lagged = target + (actual - target) * lag_decay_;
  const double max_change = drive_.max_wheel_acceleration * step_;
  const double next = actual + std::clamp(lagged - actual, -max_change, max_change);
  return std::abs(next - target) < kSettledWheelSpeed ? target : next;
}

void FleetSimulator::step(Robot& robot) {
  const double left_before = robot.left, right_before = robot.right;
  robot.left = followTarget(robot.left, robot.target_left);
  robot.right = followTarget(robot.right, robot.target_right);
  if (robot.blocked) return;
  const bool moving =
      left_before != 0.0 || right_before != 0.0 || robot.left != 0.0 || robot.right != 0.0;
  if (!moving) return;

  // Mean wheel speeds over the step: exact for the linear ramps of the acceleration
  // limit, second order in the step for the lag.
  const double scale = 0.5 * robot.speed_bias * drive_.wheel_radius;
  const double left = scale * (left_before + robot.left);  // m/s at the wheel
  const double right = scale * (right_before + robot.right);
  const double v = 0.5 * (left + right);
  const double w = (right - left) / drive_.wheel_base;

  // Constant v and w over the step: the exact arc, as its chord from the start point.
  const double half_turn = 0.5 * w * step_;
  const double chord = v * step_ * sinc(half_turn);
  robot.pose.x += chord * std::cos(robot.pose.yaw + half_turn);
  robot.pose.y += chord * std::sin(robot.pose.yaw + half_turn);
  robot.pose.yaw += 2.0 * half_turn;

  const double root_step = std::sqrt(step_);
  robot.pose.x += root_step * noise_.position_noise * normal_(random_);
  robot.pose.y += root_step * noise_.position_noise * normal_(random_);
  robot.pose.yaw += root_step * noise_.heading_noise * normal_(random_);
  robot.pose.yaw = std::remainder(robot.pose.yaw, 2.0 * M_PI);
}

}  // namespace mvpc::sim
