#include "mvpc_testbed/eval/safety.h"

namespace mvpc::eval {

PairDistance closestPair(const std::map<int, Eigen::Vector2d>& positions) {
  PairDistance closest;
  for (auto a = positions.begin(); a != positions.end(); ++a) {
    for (auto b = std::next(a); b != positions.end(); ++b) {
      const double d = (a->second - b->second).norm();
      if (d < closest.distance) closest = {a->first, b->first, d};
    }
  }
  return closest;
}

}  // namespace mvpc::eval
