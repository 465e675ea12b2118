#include "mvpc_testbed/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mvpc::scenario {

namespace {
const std::vector<std::pair<OrderPolicy, std::string>> kOrderPolicies = {
    {OrderPolicy::kGiven, "given"},
    {OrderPolicy::kRandom, "random"},
    {OrderPolicy::kDistanceToGo, "distance_to_go"},
    {OrderPolicy::kLeastSlack, "least_slack"},
    {OrderPolicy::kReorderAfterFallback, "reorder_after_fallback"},
};
}  // namespace

std::string orderPolicyName(OrderPolicy policy) {
  for (const auto& [p, name] : kOrderPolicies)
    if (p == policy) return name;
  throw std::logic_error("order policy without a name");
}

std::string orderPolicyList() {
  std::string list;
  for (const auto& entry : kOrderPolicies) list += (list.empty() ? "" : ", ") + entry.second;
  return list;
}

std::optional<OrderPolicy> orderPolicyNamed(const std::string& name) {
  for (const auto& [policy, n] : kOrderPolicies)
    if (n == name) return policy;
  return std::nullopt;
}

const Robot& Scenario::robot(int id) const {
  for (const Robot& r : robots) {
    if (r.id == id) return r;
  }
  throw std::out_of_range("scenario '" + name + "' has no robot with id " + std::to_string(id));
}

bool Scenario::hasRobot(int id) const {
  return std::any_of(robots.begin(), robots.end(), [id](const Robot& r) { return r.id == id; });
}

std::vector<int> Scenario::robotIds() const {
  std::vector<int> ids;
  for (const Robot& r : robots) ids.push_back(r.id);
  return ids;
}

std::vector<TurnLimitedStretch> turnLimitedStretches(const path::SplinePath& path,
                                                     const Limits& limits) {
  std::vector<TurnLimitedStretch> stretches;
  const double step = 0.005;  // m; far finer than any stretch worth reporting
  const int samples = static_cast<int>(std::ceil(path.length() / step));
  bool inside = false;
  for (int k = 0; k <= samples; ++k) {
    const double u = std::min(path.length(), k * step);
    const double kappa = std::abs(path.curvature(u));
    const bool limited = limits.s_max * kappa > limits.omega_max;
    if (limited && !inside) stretches.push_back({u, u, kappa});
    if (limited) {
      stretches.back().to = u;
      stretches.back().max_abs_curvature = std::max(stretches.back().max_abs_curvature, kappa);
    }
    inside = limited;
  }
  return stretches;
}

}  // namespace mvpc::scenario
