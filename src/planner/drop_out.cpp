#include "mvpc_testbed/planner/drop_out.h"

#include <cmath>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::planner {

double dropGrowth(const scenario::Limits& limits, double pose_timeout) {
  MVPC_CHECK(pose_timeout >= 0.0 && limits.a_min < 0.0);
  return limits.s_max * pose_timeout + limits.s_max * limits.s_max / (2.0 * -limits.a_min);
}

double dropClearance(const scenario::PlannerSettings& settings, const scenario::Limits& mine,
                     double growth) {
  MVPC_CHECK(growth >= 0.0);
  scenario::PlannerSettings grown = settings;
  grown.d_safe += growth;
  scenario::Limits still;  // a fixed point: no speed, no acceleration, no turning
  still.s_max = still.a_max = still.omega_max = 0.0;
  still.a_min = 0.0;
  return scenario::enforcedSafeDistance(grown, mine, still);
}

std::vector<int> shortOfNeighbours(const std::map<int, Eigen::Vector2d>& at, int n_conn,
                                   double range) {
  std::vector<int> short_of;
  for (const auto& [id, p] : at) {
    int in_range = 0;
    for (const auto& [other, q] : at)
      if (other != id && (p - q).norm() <= range) ++in_range;
    if (in_range < n_conn) short_of.push_back(id);
  }
  return short_of;
}

DropWatch::DropWatch(double drop_timeout) : drop_timeout_(drop_timeout) {
  MVPC_CHECK(drop_timeout > 0.0);
}

DropWatch::Verdict DropWatch::update(int id, double now, double last_pose) {
  const auto out = out_.find(id);
  if (out != out_.end()) {
    if (last_pose > out->second && now - last_pose <= drop_timeout_ &&
        seen_again_.insert(id).second)
      return Verdict::kSeenAgain;
    return Verdict::kOut;
  }
  if (last_pose < 0.0 || now - last_pose <= drop_timeout_) return Verdict::kIn;
  out_.emplace(id, last_pose);
  return Verdict::kDrops;
}

}  // namespace mvpc::planner
