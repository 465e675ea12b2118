// A scenario: the arena, the robots with their tags and fixed paths, the motion limits
// and the planner's problem settings. One YAML file describes it (scenario_loader.h);
// every node and tool reads the same file. Robots are identified by their integer `id`
// everywhere, never by their position in the list.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mvpc_testbed/comm/radio_model.h"
#include "mvpc_testbed/path/spline_path.h"
#include "mvpc_testbed/scenario/file_error.h"

namespace mvpc::scenario {

// Motion limits of a robot along its path (SI units).
struct Limits {
  double s_min = 0.0;      // m/s; must be 0: every robot must be able to stop
  double s_max = 0.2;      // m/s
  double a_min = -0.1;     // m/s^2, < 0 (braking)
  double a_max = 0.1;      // m/s^2, > 0
  double omega_max = 1.0;  // rad/s, turn-rate bound; caps speed where the path curves
};

// The robot's AprilTag and where it sits on the robot.
struct TagMount {
  int id = -1;           // AprilTag id (tag36h11 by default)
  double size = 0.12;    // m, edge of the black square
  double height = 0.15;  // m, tag plane above the floor
  double x = 0.0;        // m, tag centre in base_link
  double y = 0.0;        // m
  double yaw = 0.0;      // rad, tag x axis relative to base_link x
};

struct Robot {
  int id = -1;  // the one identity: robot_<id> everywhere
  TagMount tag;
  std::vector<Eigen::Vector2d> waypoints;
  double start_speed = 0.0;  // m/s along the path at t0
  bool loop = false;         // closed path driven round and round
  Limits limits;             // the scenario's limits, with per-robot overrides
  bool is_virtual = false;   // `virtual: true`: no physical robot; in a mixed run
                             // (launch/mixed.launch) a sim_node simulates it and publishes
                             // its pose, and the localiser does not look for its tag
  path::SplinePath path;

  Eigen::Vector2d start() const { return path.position(0.0); }
  // Where the robot ends and stays; a loop robot has no goal but its start.
  Eigen::Vector2d goal() const { return loop ? start() : path.position(path.length()); }
};

// "virtual" or "real": a robot's kind, as reports name it.
inline const char* kindName(const Robot& robot) { return robot.is_virtual ? "virtual" : "real"; }

// How the decision order (who solves first in a sequential round) is chosen each step.
// Only the solve order: right of way stays `ids` whatever the policy (docs/planner.md).
enum class OrderPolicy {
  kGiven,                 // `ids`, every step (an explicit list in the file is binding)
  kRandom,                // a fresh random permutation each step, from `seed`
  kDistanceToGo,          // most path left to drive first
  kLeastSlack,            // least slack first: the longest time still to go at s_max
  kReorderAfterFallback,  // `ids`, with the robots whose latest plan is a fallback first
};

// The names the scenario's `order:` (and the tools' --order) spell the policies with.
std::string orderPolicyName(OrderPolicy policy);
std::optional<OrderPolicy> orderPolicyNamed(const std::string& name);
// "given, random, ...": every policy name, for messages that refuse another.
std::string orderPolicyList();

struct DecisionOrder {
  OrderPolicy policy = OrderPolicy::kGiven;  // a file without `order:` gets kRandom
  unsigned seed = 0;                         // kRandom's
  std::vector<int> ids;  // right of way, and the given order (robot ids): the file's list,
                         // else the robots in the order they are listed
};

struct PlannerSettings {
  double dt = 1.0;      // s, RH step
  int horizon = 10;     // H, steps
  double d_safe = 0.3;  // m, minimum distance between any two robots
  double eta_d = 0.0;   // m, communication range (given, or derived from `radio`)
  std::optional<comm::RadioParameters> radio;  // set when eta_d was derived
  int n_conn = 1;                              // neighbours within eta_d each robot must keep
  int safety_subsamples = 2;  // instants per step where the safety distance is enforced
                              // (safety_distance.h); 2: measured in docs/planner.md
  DecisionOrder order;
};

struct Arena {
  double width = 4.5;   // m, along x from the origin corner
  double height = 4.5;  // m, along y
};

struct Scenario {
  std::string name;
  std::string source;  // file path (or a label) it was read from
  std::string text;    // the file's text, so a recording can describe its own run
  Arena arena;
  Limits limits;  // scenario-wide defaults
  PlannerSettings planner;
  std::vector<Robot> robots;
  std::vector<std::string> warnings;  // non-fatal findings (e.g. turn-rate-limited stretches)

  // The robot with this id; throws std::out_of_range naming the id.
  const Robot& robot(int id) const;
  bool hasRobot(int id) const;
  std::vector<int> robotIds() const;
};

// A scenario that cannot work: names the file, the field and what is wrong.
class ScenarioError : public FileFieldError {
 public:
  using FileFieldError::FileFieldError;
};

// Stretches of a path where s_max * |kappa(u)| > omega_max, as [from, to] arc lengths.
struct TurnLimitedStretch {
  double from = 0.0, to = 0.0, max_abs_curvature = 0.0;
};
std::vector<TurnLimitedStretch> turnLimitedStretches(const path::SplinePath& path,
                                                     const Limits& limits);

}  // namespace mvpc::scenario
