#include "mvpc_testbed/scenario/coordination_diagram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "mvpc_testbed/check/check.h"
#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::scenario {
namespace {

// |dps/du| may exceed 1 by the path's unit-speed tolerance (and a little between its check
// points): the cell margin is widened by this factor so that a blocked cell stays sound.
constexpr double kArcSlack = 1e-6;

std::string metres(double v, int decimals = 2) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string range(double from, double to) {
  return "u in [" + metres(from) + ", " + metres(to) + "] m";
}

// A connected blocked region in cells (8-neighbourhood: two blocked cells meeting at a
// corner stop a right / up chain between them), with where it meets each edge.
struct Component {
  int a_min = 0, a_max = -1, b_min = 0, b_max = -1;  // empty until the first run
  // Cell ranges along the edge it touches (empty: from > to).
  int left_from = 1, left_to = 0;      // b range at a = 0        (i's start blocks j)
  int right_from = 1, right_to = 0;    // b range at a = last     (i's goal blocks j)
  int bottom_from = 1, bottom_to = 0;  // a range at b = 0        (j's start blocks i)
  int top_from = 1, top_to = 0;        // a range at b = last     (j's goal blocks i)

  bool touchesLeft() const { return left_from <= left_to; }
  bool touchesRight() const { return right_from <= right_to; }
  bool touchesBottom() const { return bottom_from <= bottom_to; }
  bool touchesTop() const { return top_from <= top_to; }
  Precedence forced() const {
    const bool i_first = touchesLeft() || touchesTop();
    const bool j_first = touchesRight() || touchesBottom();
    if (i_first && j_first) return Precedence::neither;
    if (i_first) return Precedence::i_first;
    return j_first ? Precedence::j_first : Precedence::either;
  }
};

void widen(int from, int to, int* lo, int* hi) {
  if (*lo > *hi) {
    *lo = from;
    *hi = to;
  } else {
    *lo = std::min(*lo, from);
    *hi = std::max(*hi, to);
  }
}

bool overlapsDiagonally(const BlockedRun& x, const BlockedRun& y) {
  return x.from <= y.to + 1 && y.from <= x.to + 1;
}

// The runs of a grid numbered row by row, and the component of each.
struct Labels {
  std::vector<int> first;  // index of the first run of each row (cells_i + 1 entries)
  std::vector<int> of;     // component of each run
  int at(int a, std::size_t k) const { return of[first[a] + static_cast<int>(k)]; }
};

int root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Labels the 8-connected blocked components (union-find over the runs of adjacent rows).
std::vector<Component> components(const DiagramGrid& g, Labels* labels) {
  labels->first.assign(g.cells_i + 1, 0);
  for (int a = 0; a < g.cells_i; ++a) {
    const int here = a < static_cast<int>(g.rows.size()) ? static_cast<int>(g.rows[a].size()) : 0;
    labels->first[a + 1] = labels->first[a] + here;
  }
  std::vector<int> parent(labels->first.back());
  std::iota(parent.begin(), parent.end(), 0);
  for (int a = 0; a + 1 < static_cast<int>(g.rows.size()); ++a) {
    const std::vector<BlockedRun>&lower = g.rows[a], &upper = g.rows[a + 1];
    for (std::size_t x = 0, y = 0; x < lower.size() && y < upper.size();) {
      if (overlapsDiagonally(lower[x], upper[y])) {
        parent[root(parent, labels->first[a] + static_cast<int>(x))] =
            root(parent, labels->first[a + 1] + static_cast<int>(y));
      }
      (lower[x].to < upper[y].to ? x : y)++;
    }
  }
  std::vector<Component> found;
  std::vector<int> component_of_root(parent.size(), -1);
  labels->of.assign(parent.size(), -1);
  for (int a = 0; a < static_cast<int>(g.rows.size()); ++a) {
    for (std::size_t k = 0; k < g.rows[a].size(); ++k) {
      const BlockedRun& run = g.rows[a][k];
      const int r = root(parent, labels->first[a] + static_cast<int>(k));
      if (component_of_root[r] < 0) {
        component_of_root[r] = static_cast<int>(found.size());
        found.emplace_back();
      }
      labels->of[labels->first[a] + static_cast<int>(k)] = component_of_root[r];
      Component& c = found[component_of_root[r]];
      widen(a, a, &c.a_min, &c.a_max);
      widen(run.from, run.to, &c.b_min, &c.b_max);
      if (a == 0) widen(run.from, run.to, &c.left_from, &c.left_to);
      if (a == g.cells_i - 1) widen(run.from, run.to, &c.right_from, &c.right_to);
      if (run.from == 0) widen(a, a, &c.bottom_from, &c.bottom_to);
      if (run.to == g.cells_j - 1) widen(a, a, &c.top_from, &c.top_to);
    }
  }
  return found;
}

const std::vector<BlockedRun>& rowOf(const DiagramGrid& g, int a) {
  static const std::vector<BlockedRun> kNone;
  return a < static_cast<int>(g.rows.size()) ? g.rows[a] : kNone;
}

// Per row, the cells reachable from cell (0, 0) by right / up steps through free cells, as
// runs: within a free run, a path that enters it at b can go on up to the run's end.
std::vector<std::vector<BlockedRun>> reachable(const DiagramGrid& g) {
  std::vector<std::vector<BlockedRun>> reach(g.cells_i);
  for (int a = 0; a < g.cells_i; ++a) {
    const std::vector<BlockedRun>& blocked = rowOf(g, a);
    const std::vector<BlockedRun>* below = a > 0 ? &reach[a - 1] : nullptr;
    std::size_t k = 0;  // first run of `below` that may still meet a free run
    int free_from = 0;
    for (std::size_t r = 0; r <= blocked.size(); ++r) {
      const int free_to = r < blocked.size() ? blocked[r].from - 1 : g.cells_j - 1;
      if (free_from <= free_to) {
        int entry = -1;  // lowest b of [free_from, free_to] reachable from the row below
        if (!below) {
          entry = free_from == 0 ? 0 : -1;
        } else {
          while (k < below->size() && (*below)[k].to < free_from) ++k;
          if (k < below->size() && (*below)[k].from <= free_to) {
            entry = std::max(free_from, (*below)[k].from);
          }
        }
        if (entry >= 0) reach[a].push_back({entry, free_to});
      }
      if (r < blocked.size()) free_from = blocked[r].to + 1;
    }
  }
  return reach;
}

// The words for one component, from robot ids and cell sizes.
class Describer {
 public:
  Describer(const DiagramGrid& g, int robot_i, int robot_j)
      : g_(g), i_("robot " + std::to_string(robot_i)), j_("robot " + std::to_string(robot_j)) {}

  std::string region(const Component& c) const {
    return range(c.a_min * g_.cell_i, (c.a_max + 1) * g_.cell_i) + " of " + i_ + "'s path and " +
           range(c.b_min * g_.cell_j, (c.b_max + 1) * g_.cell_j) + " of " + j_ + "'s";
  }
  // Why i must go first (empty when nothing says so).
  std::string iFirst(const Component& c) const {
    if (c.touchesLeft()) return blocks(i_ + "'s start", j_, c.left_from, c.left_to, g_.cell_j, i_);
    if (c.touchesTop()) return blocks(j_ + "'s goal", i_, c.top_from, c.top_to, g_.cell_i, i_);
    return "";
  }
  std::string jFirst(const Component& c) const {
    if (c.touchesBottom()) {
      return blocks(j_ + "'s start", i_, c.bottom_from, c.bottom_to, g_.cell_i, j_);
    }
    if (c.touchesRight()) {
      return blocks(i_ + "'s goal", j_, c.right_from, c.right_to, g_.cell_j, j_);
    }
    return "";
  }
  const std::string& i() const { return i_; }
  const std::string& j() const { return j_; }

 private:
  static std::string blocks(const std::string& what, const std::string& whom, int from, int to,
                            double cell, const std::string& first) {
    return what + " blocks " + whom + "'s path at " + range(from * cell, (to + 1) * cell) +
           ", so " + first + " must go first";
  }

  const DiagramGrid& g_;
  std::string i_, j_;
};

std::string cutReason(const Describer& say, const Component& c, double safe_distance) {
  return say.i() + " and " + say.j() + " cannot pass each other: they would come closer than " +
         "the enforced safety distance " + metres(safe_distance, 3) + " m in a region spanning " +
         say.region(c) + ", and it cuts every order of passing: " + say.iFirst(c) + ", yet " +
         say.jFirst(c);
}

// No single region cuts, but the monotone paths are trapped: name the regions that stop
// the furthest ones (the blocked cells right of or above a reachable cell).
std::string trapReason(const Describer& say, const DiagramGrid& g,
                       const std::vector<Component>& found, const Labels& labels,
                       const std::vector<std::vector<BlockedRun>>& reach, double safe_distance) {
  std::vector<int> stopping;
  for (int a = 0; a < g.cells_i; ++a) {
    const std::vector<BlockedRun>&here = rowOf(g, a), &next = rowOf(g, a + 1);
    for (const BlockedRun& r : reach[a]) {
      // Above: a reachable run ends where a blocked one begins (or at the edge).
      for (std::size_t k = 0; k < here.size(); ++k) {
        if (here[k].from == r.to + 1) stopping.push_back(labels.at(a, k));
      }
      // Right: the next row's blocked runs beside it.
      for (std::size_t k = 0; a + 1 < g.cells_i && k < next.size(); ++k) {
        if (next[k].from <= r.to && r.from <= next[k].to) stopping.push_back(labels.at(a + 1, k));
      }
    }
  }
  std::sort(stopping.begin(), stopping.end());
  stopping.erase(std::unique(stopping.begin(), stopping.end()), stopping.end());
  std::string text = say.i() + " and " + say.j() +
                     " cannot pass each other: every order of passing comes closer than the "
                     "enforced safety distance " +
                     metres(safe_distance, 3) + " m, stopped by";
  for (std::size_t k = 0; k < stopping.size(); ++k) {
    const Component& c = found[stopping[k]];
    std::string why = say.iFirst(c);
    if (why.empty()) why = say.jFirst(c);
    text += std::string(k == 0 ? " " : "; and by ") + "the region spanning " + say.region(c) +
            (why.empty() ? "" : " (" + why + ")");
  }
  return text;
}

}  // namespace

const char* toString(Precedence p) {
  switch (p) {
    case Precedence::either:
      return "either";
    case Precedence::i_first:
      return "i_first";
    case Precedence::j_first:
      return "j_first";
    case Precedence::neither:
      return "neither";
  }
  return "?";
}

PathCells pathCells(const path::SplinePath& path) {
  PathCells cells;
  const int n = std::clamp(static_cast<int>(std::ceil(path.length() / PathCells::kCellTarget)), 1,
                           PathCells::kMaxCells);
  cells.cell = path.length() / n;
  for (int k = 0; k < n; ++k) {
    cells.centres.push_back(path.position((k + 0.5) * cells.cell));
    cells.box.extend(cells.centres.back());
  }
  return cells;
}

bool DiagramGrid::isBlocked(int a, int b) const {
  for (const BlockedRun& r : rowOf(*this, a)) {
    if (r.from <= b && b <= r.to) return true;
  }
  return false;
}

bool DiagramGrid::blockedAt(double u_i, double u_j) const {
  const int a = std::clamp(static_cast<int>(std::floor(u_i / cell_i)), 0, cells_i - 1);
  const int b = std::clamp(static_cast<int>(std::floor(u_j / cell_j)), 0, cells_j - 1);
  return isBlocked(a, b);
}

DiagramGrid diagramGrid(const PathCells& i, const PathCells& j, double safe_distance) {
  MVPC_CHECK(!i.centres.empty() && !j.centres.empty());
  DiagramGrid g;
  g.cells_i = static_cast<int>(i.centres.size());
  g.cells_j = static_cast<int>(j.centres.size());
  g.cell_i = i.cell;
  g.cell_j = j.cell;
  // Blocked only if the farthest two points of the cells can be are closer than D.
  const double within = safe_distance - 0.5 * (i.cell + j.cell) * (1.0 + kArcSlack);
  if (within <= 0.0 || i.box.exteriorDistance(j.box) >= within) return g;
  // Along j's path the centres move at most `step` per cell: from one centre's distance d,
  // the next (d - within) / step cells are surely free (d > within) or the next
  // (within - d) / step surely blocked (d < within), so a row costs a few evaluations.
  const double step = j.cell * (1.0 + kArcSlack);
  g.rows.resize(g.cells_i);
  for (int a = 0; a < g.cells_i; ++a) {
    const Eigen::Vector2d& p = i.centres[a];
    if (j.box.exteriorDistance(p) >= within) continue;
    std::vector<BlockedRun>& row = g.rows[a];
    for (int b = 0; b < g.cells_j;) {
      const double d = (p - j.centres[b]).norm();
      if (d >= within) {
        b += std::max(1, static_cast<int>(std::floor((d - within) / step)));
        continue;
      }
      const int last = std::min(
          g.cells_j - 1, b + std::max(0, static_cast<int>(std::ceil((within - d) / step)) - 1));
      if (!row.empty() && row.back().to + 1 >= b) {
        row.back().to = last;
      } else {
        row.push_back({b, last});
      }
      b = last + 1;
    }
  }
  return g;
}

PairDiagram analyseDiagram(const DiagramGrid& grid, int robot_i, int robot_j,
                           double safe_distance) {
  PairDiagram d;
  d.robot_i = robot_i;
  d.robot_j = robot_j;
  d.safe_distance = safe_distance;
  Labels labels;
  const std::vector<Component> found = components(grid, &labels);
  if (found.empty()) return d;
  for (const Component& c : found) {
    d.obstacles.push_back({c.a_min * grid.cell_i, (c.a_max + 1) * grid.cell_i,
                           c.b_min * grid.cell_j, (c.b_max + 1) * grid.cell_j, c.forced()});
  }
  std::sort(d.obstacles.begin(), d.obstacles.end(),
            [](const Obstacle& x, const Obstacle& y) { return x.i_from < y.i_from; });

  const std::vector<std::vector<BlockedRun>> reach = reachable(grid);
  d.passable = !reach.back().empty() && reach.back().back().to == grid.cells_j - 1;
  if (d.passable) return d;
  const Describer say(grid, robot_i, robot_j);
  const auto cut = std::find_if(found.begin(), found.end(), [](const Component& c) {
    return c.forced() == Precedence::neither;
  });
  d.reason = cut != found.end() ? cutReason(say, *cut, safe_distance)
                                : trapReason(say, grid, found, labels, reach, safe_distance);
  return d;
}

std::vector<PairDiagram> coordinationDiagrams(const Scenario& scenario) {
  std::vector<PathCells> cells;
  for (const Robot& r : scenario.robots) {
    cells.push_back(r.loop ? PathCells() : pathCells(r.path));
  }
  std::vector<PairDiagram> pairs;
  const std::size_t n = scenario.robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Robot& ri = scenario.robots[i];
    if (ri.loop) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Robot& rj = scenario.robots[j];
      if (rj.loop) continue;
      const double safe = enforcedSafeDistance(scenario.planner, ri.limits, rj.limits);
      pairs.push_back(analyseDiagram(diagramGrid(cells[i], cells[j], safe), ri.id, rj.id, safe));
    }
  }
  return pairs;
}

void requireCoordination(const Scenario& scenario) {
  for (const PairDiagram& d : coordinationDiagrams(scenario)) {
    if (d.passable) continue;
    throw ScenarioError(scenario.source,
                        "robots[id=" + std::to_string(d.robot_i) +
                            "], robots[id=" + std::to_string(d.robot_j) + "]",
                        d.reason);
  }
}

}  // namespace mvpc::scenario
