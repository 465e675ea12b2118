// One robot's plans by the instant each takes effect, and the one in force at a time
// (DESIGN.md "Time"): the latest whose instant has passed. The follower, the visualiser
// and the run report (rmse_report) all read plans through this one lookup.
#pragma once

#include <limits>
#include <map>

#include "mvpc_testbed/plan/robot_plan.h"

namespace mvpc::plan {

// A plan and when it is in force: from `effective` (its stamp, s on the run's clock) until
// a later plan takes effect, and never after `expires` (s; the planner promises a newer
// plan by then, so an older one means the planner is gone: a transport matter, not the
// plan's). Infinite: until the end of its horizon.
struct ScheduledPlan {
  RobotPlan plan;
  double effective = 0.0;
  double expires = std::numeric_limits<double>::infinity();
};

class PlanTimeline {
 public:
  // Adds a plan; one taking effect at the same instant as a known one replaces it (the
  // newer wins). `effective` must be finite (callers validate what they receive).
  void add(const ScheduledPlan& scheduled);

  // The plan in force at t: the latest with effective <= t; null before the first.
  const ScheduledPlan* inForce(double t) const;
  // inForce(t), forgetting the plans it supersedes: for a live consumer, whose clock only
  // moves on. Later calls with an earlier t see no plan older than this one.
  const ScheduledPlan* advanceTo(double t);

  bool empty() const { return plans_.empty(); }
  std::size_t size() const { return plans_.size(); }

 private:
  std::map<double, ScheduledPlan> plans_;  // by effective time
};

}  // namespace mvpc::plan
