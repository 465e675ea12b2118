// A robot that drops out of a run (issue 18 item 2): its pose lost for longer than a
// setting, or removed by the operator. It stops (its follower's safe stop on a stale pose
// or plan) and, for everyone else's safety, becomes a fixed obstacle at its last pose grown
// by what it can still travel; it no longer counts for anyone's connectivity. Here: the
// numbers and verdicts of that, without the planner (SequentialPlanner::dropOut applies
// them) and without ROS (planner_node's MeasuredFleet feeds DropWatch its poses' stamps).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner {

// m a robot with `limits` may still travel after its last pose: at top speed until its
// follower's pose timeout stops it, `pose_timeout` s, then braking from s_max at a_min:
// s_max pose_timeout + s_max^2 / (2 |a_min|).
double dropGrowth(const scenario::Limits& limits, double pose_timeout);

// The distance a robot with limits `mine` keeps, at each of the planner's checked instants,
// from the last pose of a dropped robot grown by `growth`: the pair-safety distance
// (scenario::enforcedSafeDistance) for d_safe + growth against a point that does not move.
double dropClearance(const scenario::PlannerSettings& settings, const scenario::Limits& mine,
                     double growth);

// A dropped robot as the others see it: a disc they keep out of.
struct DroppedRobot {
  int robot = -1;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // its last pose
  double growth = 0.0;                           // m, dropGrowth
};

// The robots (keys of `at`) that have fewer than `n_conn` of the others within `range` of
// where they stand: the fleet left by a drop cannot keep n_conn for them.
std::vector<int> shortOfNeighbours(const std::map<int, Eigen::Vector2d>& at, int n_conn,
                                   double range);

// When a robot whose pose is stale drops out: after `drop_timeout` s without a pose. A
// dropped robot stays out when it is seen again (rejoining is a join, issue 18 item 3).
class DropWatch {
 public:
  enum class Verdict {
    kIn,         // in the fleet (its pose fresh or stale, not for long)
    kDrops,      // its pose lost for longer than drop_timeout: it drops out now
    kOut,        // dropped earlier, not seen since
    kSeenAgain,  // dropped earlier and seen again now (said once): it stays out
  };
  explicit DropWatch(double drop_timeout);
  // Robot `id` at time `now` (s), its latest pose stamped `last_pose` (s; < 0: none yet —
  // a robot never seen is not dropped: the run does not start without it).
  Verdict update(int id, double now, double last_pose);
  // The operator removes robot `id`: out from now; update says kOut for good (its tag,
  // still seen, is no news).
  void remove(int id) { out_.emplace(id, std::numeric_limits<double>::infinity()); }
  bool out(int id) const { return out_.count(id) > 0; }

 private:
  double drop_timeout_;
  std::map<int, double> out_;  // dropped robots: the stamp of the last pose before the drop
  std::set<int> seen_again_;
};

}  // namespace mvpc::planner
