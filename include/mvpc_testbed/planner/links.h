// A plan's connectivity choices and the binaries C_j(k) the planner decides them by.
#pragma once

#include <cstddef>
#include <vector>

namespace mvpc::planner {

// links[k-1]: ids of the robots counted on at step k (their C_j(k) = 1).
using Links = std::vector<std::vector<int>>;

// A binary C_j(k) left to the solver: robot `id`, the request's neighbour n, at step k.
struct Binary {
  int k = 0;
  std::size_t n = 0;
  int id = -1;
};

// A branch-and-bound node: node[b] = 0 or 1 fixes binary b, -1 leaves it in [0, 1].
using Node = std::vector<signed char>;

// sum of C(binaries) >= rhs at one step (4.15): indices into the list of Binary.
struct LinkCountRow {
  std::vector<int> binaries;
  double rhs = 0.0;
};

}  // namespace mvpc::planner
