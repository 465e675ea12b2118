#include "mvpc_testbed/scenario/scenario_generator.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "mvpc_testbed/scenario/safety_distance.h"

namespace mvpc::scenario {
namespace {

using Point = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kGroupSize = 5;            // tiles: robots per group (the five-robot experiment)
constexpr double kLeadIn = 0.7;          // m straight out of the start and into the goal
constexpr double kTravel = 3.5;          // m, tiles: from start row to goal row
constexpr double kGroupGap = 1.2;        // m between groups: no pair across groups interacts
constexpr double kLoopHalfWidth = 0.25;  // m, half the width of a loop path
constexpr double kMargin = 0.5;          // m between the paths' bounding box and the walls
constexpr double kMaxArenaSide = 100.0;  // m, the loader's bound
// Shared layouts: starts, goals and parallel lanes this many enforced safety distances
// apart, so the splines' bulges and the coordination checks keep room.
constexpr double kClearance = 1.3;
// eta_d at least this many times the largest n_conn-th-neighbour distance at the starts
// and goals: a robot that drifts a little from its formation keeps its neighbours.
constexpr double kRangeSlack = 1.1;
// Goal slot of each start slot in a group, as robots 1..5 of five_robots.yaml.
constexpr int kFiveRobotGoals[kGroupSize] = {3, 0, 2, 4, 1};

const std::vector<std::pair<GeneratorLayout, const char*>>& layoutTable() {
  static const std::vector<std::pair<GeneratorLayout, const char*>> table = {
      {GeneratorLayout::kTiles, "tiles"},
      {GeneratorLayout::kRowShuffle, "row_shuffle"},
      {GeneratorLayout::kLaneGrid, "lane_grid"},
      {GeneratorLayout::kCircle, "circle"},
      {GeneratorLayout::kCorridor, "corridor"},
      {GeneratorLayout::kCorridorOneWay, "corridor_oneway"}};
  return table;
}

struct RobotSpec {
  std::vector<Point> waypoints;
  bool loop = false;
};

// The robots' paths and the arena they need (paths in arena coordinates).
struct Layout {
  std::vector<RobotSpec> robots;
  double width = 0.0, height = 0.0;
};

// Geometry every shared layout derives from the settings.
struct SharedGeometry {
  double clear = 0.0;    // m, least distance between starts, goals and parallel lanes
  double spacing = 0.0;  // m, between neighbouring starts (goals)
  double lead = 0.0;     // m, straight stretch out of each start and into each goal
};

SharedGeometry sharedGeometry(const GeneratorSettings& g) {
  PlannerSettings planner;
  planner.d_safe = g.d_safe;
  planner.dt = g.dt;
  Limits fastest;
  fastest.s_max = g.fast_fraction > 0.0 ? std::max(g.s_max, g.fast_s_max) : g.s_max;
  // Rounded up to the centimetre: a change of the safety distance by a fraction of a
  // millimetre (a planning margin) leaves the layouts, and the shipped suite, as they are.
  const auto centimetres = [](double m) { return std::ceil(100.0 * m - 1e-9) / 100.0; };
  SharedGeometry geo;
  geo.clear = centimetres(kClearance * enforcedSafeDistance(planner, fastest, fastest));
  geo.spacing = std::max(g.spacing, geo.clear);
  geo.lead = std::max(kLeadIn, centimetres(1.5 * geo.clear));
  return geo;
}

// Moves the paths so their bounding box sits kMargin from the walls; sizes the arena.
Layout framed(std::vector<RobotSpec> robots) {
  Point lo = robots.front().waypoints.front(), hi = lo;
  for (const RobotSpec& r : robots) {
    for (const Point& p : r.waypoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Point shift = Point(kMargin, kMargin) - lo;
  for (RobotSpec& r : robots) {
    for (Point& p : r.waypoints) p += shift;
  }
  Layout layout;
  layout.robots = std::move(robots);
  // Rounded up to the centimetre: the written text is never smaller than the paths.
  layout.width = std::ceil(100.0 * (hi.x() - lo.x() + 2.0 * kMargin)) / 100.0;
  layout.height = std::ceil(100.0 * (hi.y() - lo.y() + 2.0 * kMargin)) / 100.0;
  return layout;
}

Layout tiles(const GeneratorSettings& g, std::mt19937& rng) {
  // Robots come in groups of five, each like the five-robot experiment: starts on a row,
  // goals on a row kTravel above, paths leaving and entering straight and crossing their
  // neighbours' in between. Loops side by side need lanes wide enough that neighbouring
  // loops keep d_safe plus the between-steps margin (~5 cm at these speeds), and narrow
  // enough that the two nearest lanes stay within eta_d.
  const double lane =
      g.loop ? std::min(0.49 * g.eta_d, std::max(g.spacing, 2.0 * kLoopHalfWidth + g.d_safe + 0.08))
             : g.spacing;
  const int n = g.robots;
  const int groups = (n + kGroupSize - 1) / kGroupSize;
  const int group_cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(groups))));
  const int group_rows = (groups + group_cols - 1) / group_cols;
  const double group_w = (std::min(n, kGroupSize) - 1) * lane + kGroupGap;
  const double group_h = kTravel + kGroupGap;
  const double needed_w = group_cols * group_w - kGroupGap + 2.0 * kMargin;
  const double needed_h = group_rows * group_h - kGroupGap + 2.0 * kMargin;
  // Square, at least 4.5 m * sqrt(N / 5) (the five-robot arena's area per robot), rounded
  // up to the centimetre so the written text is never smaller than the rule.
  const double side =
      std::ceil(100.0 * std::max({4.5 * std::sqrt(n / 5.0), needed_w, needed_h})) / 100.0;
  const double x0 = 0.5 * (side - needed_w) + kMargin;
  const double y0 = 0.5 * (side - needed_h) + kMargin;

  std::uniform_real_distribution<double> bend(-0.05, 0.05);
  Layout layout;
  layout.width = layout.height = side;
  for (int k = 0; k < n; ++k) {
    const int group = k / kGroupSize, member = k % kGroupSize;
    const int size = std::min(kGroupSize, n - group * kGroupSize);
    const double gx = x0 + (group % group_cols) * group_w;
    const double gy = y0 + (group / group_cols) * group_h;
    // A full group crosses as in five_robots.yaml (each crossing between two robots at a
    // steep enough angle to be driven through within a horizon); a smaller last group
    // drives straight.
    const bool crossing = size == kGroupSize && !g.loop;
    const int goal_member = crossing ? kFiveRobotGoals[member] : member;
    const double sx = gx + member * lane, sy = gy;
    const double ex = gx + goal_member * lane, ey = gy + kTravel;
    RobotSpec r;
    if (g.loop) {
      // Up one side of the lane and down the other.
      const double my = 0.5 * (sy + ey);
      r.waypoints = {
          {sx, sy}, {sx + kLoopHalfWidth, my}, {ex, ey}, {sx - kLoopHalfWidth, my}, {sx, sy}};
      r.loop = true;
    } else {
      const double s_bend = crossing && member == 2 ? 0.45 : 0.0;  // the S-curve of robot 3
      const double mx = 0.5 * (sx + ex) + s_bend + bend(rng), my = 0.5 * (sy + ey) + bend(rng);
      r.waypoints = {{sx, sy}, {sx, sy + kLeadIn}, {mx, my}, {ex, ey - kLeadIn}, {ex, ey}};
    }
    layout.robots.push_back(r);
  }
  return layout;
}

Layout rowShuffle(const GeneratorSettings& g, const SharedGeometry& geo, std::mt19937& rng) {
  const int n = g.robots;
  std::vector<int> goal_slot(n);
  // A shuffle in which every robot crosses some other's path (an inversion with it): no
  // robot drives alone. Redrawn until so (few draws: most shuffles of N >= 2 qualify).
  const auto everyone_crosses = [&goal_slot, n] {
    for (int i = 0; i < n; ++i) {
      bool crosses = false;
      for (int j = 0; j < n && !crosses; ++j) crosses = (i < j) != (goal_slot[i] < goal_slot[j]);
      if (!crosses) return false;
    }
    return true;
  };
  std::iota(goal_slot.begin(), goal_slot.end(), 0);
  for (int draw = 0; draw < 1000 && (draw == 0 || !everyone_crosses()); ++draw) {
    std::shuffle(goal_slot.begin(), goal_slot.end(), rng);
  }
  // The goal row far enough above that a robot crossing the whole row does so at no
  // more than ~63 degrees from the vertical.
  const double width = (n - 1) * geo.spacing;
  const double travel = std::max(kTravel, 2.0 * geo.lead + 0.5 * width);
  std::vector<RobotSpec> robots;
  for (int k = 0; k < n; ++k) {
    const double sx = k * geo.spacing, ex = goal_slot[k] * geo.spacing;
    RobotSpec r;
    r.waypoints = {{sx, 0.0}, {sx, geo.lead}, {ex, travel - geo.lead}, {ex, travel}};
    robots.push_back(r);
  }
  return framed(std::move(robots));
}

Layout laneGrid(const GeneratorSettings& g, const SharedGeometry& geo, std::mt19937& rng) {
  // Horizontal lanes y = gap + i spacing, vertical lanes x = gap + j spacing; each path
  // spans the grid with `gap` to spare at both ends, so that no start or goal lies near a
  // crossing lane.
  const int rows = (g.robots + 1) / 2, columns = g.robots / 2;
  const double gap = std::max(1.0, 2.0 * geo.clear);
  const double x_end = 2.0 * gap + std::max(0, columns - 1) * geo.spacing;
  const double y_end = 2.0 * gap + std::max(0, rows - 1) * geo.spacing;
  std::bernoulli_distribution forward(0.5);
  std::vector<RobotSpec> robots;
  for (int k = 0; k < g.robots; ++k) {
    const bool horizontal = k % 2 == 0;
    const int lane = k / 2;
    const double at = gap + lane * geo.spacing;
    Point from = horizontal ? Point(0.0, at) : Point(at, 0.0);
    Point to = horizontal ? Point(x_end, at) : Point(at, y_end);
    if (!forward(rng)) std::swap(from, to);
    RobotSpec r;
    r.waypoints = {from, 0.5 * (from + to), to};
    robots.push_back(r);
  }
  return framed(std::move(robots));
}

Layout circle(const GeneratorSettings& g, const SharedGeometry& geo, std::mt19937& rng) {
  const int n = g.robots;
  const double slot = 2.0 * kPi / n;
  // A goal sits half a slot from the nearest start and its path leaves the rim radially:
  // R sin(slot / 2) keeps every goal `clear` from the neighbouring paths' radial stubs.
  const double radius =
      std::max({1.5, geo.clear / std::sin(std::min(0.5 * slot, 0.5 * kPi)), 2.0 * geo.lead});
  const double keep_right = std::max(geo.clear, 0.35 * radius);  // m off the centre
  // Goals half a slot off the opposite start (N even: back, the side the keep-right
  // offset turns away from; N odd: opposite), rotated by -1, 0 or +1 slots.
  // (Few robots: unrotated, or their paths could miss each other altogether.)
  const int shift = n >= 6 ? std::uniform_int_distribution<int>(-1, 1)(rng) : 0;
  const auto rim = [radius](double angle, double r) {
    return Point(radius + r * std::cos(angle), radius + r * std::sin(angle));
  };
  std::vector<RobotSpec> robots;
  for (int k = 0; k < n; ++k) {
    const double a = k * slot, b = a + (n >= 2 ? ((n + 1) / 2 - 0.5 + shift) * slot : kPi);
    const Point start = rim(a, radius), goal = rim(b, radius);
    const Point d = (goal - start).normalized();
    const Point centre(radius, radius);
    const Point mid = centre + keep_right * Point(d.y(), -d.x());  // right of the direction
    RobotSpec r;
    r.waypoints = {start, rim(a, radius - geo.lead), mid, rim(b, radius - geo.lead), goal};
    robots.push_back(r);
  }
  return framed(std::move(robots));
}

Layout corridor(const GeneratorSettings& g, const SharedGeometry& geo, bool both_ways,
                std::mt19937& rng) {
  // Two columns of slots, x = 0 and x = 2 fan + length; the corridor between them, its
  // lanes at mid-height. Left to right robots start in the left column and end in the
  // right one; the others the other way; which slot is whose is drawn at random.
  const int n = g.robots;
  const int rightward = both_ways ? (n + 1) / 2 : n;
  const double column = (n - 1) * geo.spacing;
  const double length = 2.0;                                  // m of shared corridor
  const double fan = geo.lead + std::max(1.5, 0.5 * column);  // m, column to corridor
  const double x_end = 2.0 * fan + length;
  const double lane_gap = both_ways ? 1.5 * geo.clear : 0.0;
  const double y_right = 0.5 * (column - lane_gap);  // keep right: -y when heading +x
  const double y_left = 0.5 * (column + lane_gap);
  // Both ways, the left to right robots take the even slots of both columns and the
  // others the odd ones: every start keeps neighbours two slots away.
  const auto slots = [&](std::mt19937& draw) {
    std::vector<int> even, odd;
    for (int i = 0; i < n; ++i) (both_ways && i % 2 ? odd : even).push_back(i);
    std::shuffle(even.begin(), even.end(), draw);
    std::shuffle(odd.begin(), odd.end(), draw);
    even.insert(even.end(), odd.begin(), odd.end());
    return even;
  };
  const std::vector<int> left_slots = slots(rng), right_slots = slots(rng);
  std::vector<RobotSpec> robots;
  for (int k = 0; k < n; ++k) {
    const bool to_right = k < rightward;
    const double ya = left_slots[k] * geo.spacing, yb = right_slots[k] * geo.spacing;
    const double lane = to_right ? y_right : y_left;
    // Straight into and along the corridor, with a point before each mouth so the spline
    // is already in its lane there.
    std::vector<Point> w = {{0.0, ya},
                            {geo.lead, ya},
                            {fan - 0.5, lane},
                            {fan, lane},
                            {fan + length, lane},
                            {fan + length + 0.5, lane},
                            {x_end - geo.lead, yb},
                            {x_end, yb}};
    if (!to_right) std::reverse(w.begin(), w.end());
    RobotSpec r;
    r.waypoints = w;
    robots.push_back(r);
  }
  return framed(std::move(robots));
}

// Distance from robot i's point to its n-th nearest other point (n >= 1), or 0.
double nthNeighbourDistance(const std::vector<Point>& points, std::size_t i, int n) {
  std::vector<double> d;
  for (std::size_t j = 0; j < points.size(); ++j) {
    if (j != i) d.push_back((points[i] - points[j]).norm());
  }
  if (n < 1 || d.size() < static_cast<std::size_t>(n)) return 0.0;
  std::nth_element(d.begin(), d.begin() + (n - 1), d.end());
  return d[n - 1];
}

// Least eta_d (m) that gives every robot n_conn neighbours at the starts and the goals.
double rangeForNeighbours(const std::vector<RobotSpec>& robots, int n_conn) {
  std::vector<Point> starts, goals;
  for (const RobotSpec& r : robots) {
    starts.push_back(r.waypoints.front());
    goals.push_back(r.waypoints.back());
  }
  double needed = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    needed = std::max(
        {needed, nthNeighbourDistance(starts, i, n_conn), nthNeighbourDistance(goals, i, n_conn)});
  }
  return needed;
}

void validate(const GeneratorSettings& g) {
  if (g.robots < 1 || g.robots > 100) throw std::invalid_argument("robots: must be in [1, 100]");
  if (!(g.d_safe > 0.0)) throw std::invalid_argument("d_safe: must be > 0");
  if (!(g.spacing > g.d_safe)) throw std::invalid_argument("spacing: must exceed d_safe");
  if (g.layout == GeneratorLayout::kTiles && !(g.eta_d >= 2.0 * g.spacing)) {
    throw std::invalid_argument("eta_d: must be >= 2 spacing so each robot has two neighbours");
  }
  if (!(g.eta_d > g.d_safe)) throw std::invalid_argument("eta_d: must exceed d_safe");
  if (g.n_conn < 0) throw std::invalid_argument("n_conn: must be >= 0");
  if (g.horizon < 1) throw std::invalid_argument("horizon: must be >= 1");
  if (!(g.dt > 0.0)) throw std::invalid_argument("dt: must be > 0");
  if (!(g.s_max > 0.0)) throw std::invalid_argument("s_max: must be > 0");
  if (!(g.fast_fraction >= 0.0 && g.fast_fraction <= 1.0)) {
    throw std::invalid_argument("fast_fraction: must be in [0, 1]");
  }
  if (g.fast_fraction > 0.0 && !(g.fast_s_max > g.s_max)) {
    throw std::invalid_argument("fast_s_max: must exceed s_max when fast_fraction > 0");
  }
  if (g.loop && g.layout != GeneratorLayout::kTiles) {
    throw std::invalid_argument("loop: only the tiles layout has closed paths");
  }
}

}  // namespace

std::string layoutName(GeneratorLayout layout) {
  for (const auto& [l, name] : layoutTable()) {
    if (l == layout) return name;
  }
  return "unknown";
}

std::optional<GeneratorLayout> parseLayout(const std::string& name) {
  for (const auto& [l, n] : layoutTable()) {
    if (name == n) return l;
  }
  return std::nullopt;
}

std::vector<GeneratorLayout> allLayouts() {
  std::vector<GeneratorLayout> out;
  for (const auto& entry : layoutTable()) out.push_back(entry.first);
  return out;
}

std::string generatorCommand(const GeneratorSettings& g) {
  const GeneratorSettings d;
  std::ostringstream c;
  c << "generate_scenario";
  if (g.layout != d.layout) c << " --layout " << layoutName(g.layout);
  c << " --robots " << g.robots << " --seed " << g.seed;
  const auto number = [&c](const char* option, double value, double fallback) {
    if (value != fallback) c << " " << option << " " << value;
  };
  number("--n-conn", g.n_conn, d.n_conn);
  number("--horizon", g.horizon, d.horizon);
  number("--fast-fraction", g.fast_fraction, d.fast_fraction);
  number("--fast-s-max", g.fast_s_max, d.fast_s_max);
  number("--s-max", g.s_max, d.s_max);
  number("--spacing", g.spacing, d.spacing);
  number("--d-safe", g.d_safe, d.d_safe);
  number("--eta-d", g.eta_d, d.eta_d);
  number("--dt", g.dt, d.dt);
  if (g.loop) c << " --loop";
  return c.str();
}

std::string generateScenarioYaml(const GeneratorSettings& g) {
  validate(g);
  std::mt19937 rng(g.seed);
  const SharedGeometry geo = sharedGeometry(g);
  Layout layout;
  switch (g.layout) {
    case GeneratorLayout::kTiles:
      layout = tiles(g, rng);
      break;
    case GeneratorLayout::kRowShuffle:
      layout = rowShuffle(g, geo, rng);
      break;
    case GeneratorLayout::kLaneGrid:
      layout = laneGrid(g, geo, rng);
      break;
    case GeneratorLayout::kCircle:
      layout = circle(g, geo, rng);
      break;
    case GeneratorLayout::kCorridor:
      layout = corridor(g, geo, true, rng);
      break;
    case GeneratorLayout::kCorridorOneWay:
      layout = corridor(g, geo, false, rng);
      break;
  }
  const int n = g.robots;
  if (layout.width > kMaxArenaSide || layout.height > kMaxArenaSide) {
    std::ostringstream e;
    e << "robots: " << n << " robots in layout " << layoutName(g.layout) << " need a "
      << layout.width << " x " << layout.height << " m arena, beyond the loader's 100 m";
    throw std::invalid_argument(e.str());
  }
  const int n_conn = std::min(g.n_conn, n - 1);
  // Tiles keep the given range (two neighbours at the lane spacing); shared layouts raise
  // it where their formations need more, rounded up to the centimetre.
  const double eta_d =
      g.layout == GeneratorLayout::kTiles
          ? g.eta_d
          : std::max(
                g.eta_d,
                std::ceil(100.0 * kRangeSlack * rangeForNeighbours(layout.robots, n_conn)) / 100.0);
  // Fast robots: a seeded choice of round(fast_fraction N) of them.
  std::vector<char> fast(n, 0);
  const int fast_count = static_cast<int>(std::lround(g.fast_fraction * n));
  if (fast_count > 0) {
    std::vector<int> ids(n);
    std::iota(ids.begin(), ids.end(), 0);
    std::shuffle(ids.begin(), ids.end(), rng);
    for (int i = 0; i < fast_count; ++i) fast[ids[i]] = 1;
  }

  std::ostringstream y;
  y.precision(6);
  y << std::fixed;
  y << "# Generated by " << generatorCommand(g) << "\n";
  y << "name: generated_" << (g.layout == GeneratorLayout::kTiles ? "" : layoutName(g.layout) + "_")
    << n << (g.loop ? "_loop" : "") << "\n";
  y << "arena: {width: " << layout.width << ", height: " << layout.height << "}\n";
  y << "limits: {s_min: 0.0, s_max: " << g.s_max << ", a_min: -0.1, a_max: 0.1, omega_max: 1.5}\n";
  y << "planner:\n  dt: " << g.dt << "\n  horizon: " << g.horizon << "\n  d_safe: " << g.d_safe
    << "\n  eta_d: " << eta_d << "\n  n_conn: " << n_conn << "\n";
  y << "robots:\n";
  for (int k = 0; k < n; ++k) {
    const RobotSpec& r = layout.robots[k];
    y << "  - id: " << k + 1 << "\n    tag: {id: " << k << ", size: 0.12, height: 0.15}\n";
    if (fast[k]) y << "    limits: {s_max: " << g.fast_s_max << "}\n";
    y << "    waypoints: [";
    for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
      y << (i ? ", " : "") << "[" << r.waypoints[i].x() << ", " << r.waypoints[i].y() << "]";
    }
    y << "]\n";
    if (r.loop) y << "    loop: true\n";
  }
  return y.str();
}

}  // namespace mvpc::scenario
