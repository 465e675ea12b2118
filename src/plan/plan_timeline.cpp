#include "mvpc_testbed/plan/plan_timeline.h"

#include <cmath>
#include <iterator>

#include "mvpc_testbed/check/check.h"

namespace mvpc::plan {

void PlanTimeline::add(const ScheduledPlan& scheduled) {
  MVPC_CHECK(std::isfinite(scheduled.effective));
  plans_.insert_or_assign(scheduled.effective, scheduled);
}

const ScheduledPlan* PlanTimeline::inForce(double t) const {
  const auto next = plans_.upper_bound(t);  // first plan not yet in force
  return next == plans_.begin() ? nullptr : &std::prev(next)->second;
}

const ScheduledPlan* PlanTimeline::advanceTo(double t) {
  const auto next = plans_.upper_bound(t);
  if (next == plans_.begin()) return nullptr;
  const auto current = std::prev(next);
  plans_.erase(plans_.begin(), current);  // superseded for good
  return &current->second;
}

}  // namespace mvpc::plan
