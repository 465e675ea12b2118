// The closest pair of robots among measured positions: what the safety monitor watches.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>

namespace mvpc::eval {

struct PairDistance {
  int a = -1, b = -1;  // robot ids, a < b; -1 when fewer than two robots
  double distance = std::numeric_limits<double>::infinity();  // m
};

PairDistance closestPair(const std::map<int, Eigen::Vector2d>& positions);

}  // namespace mvpc::eval
