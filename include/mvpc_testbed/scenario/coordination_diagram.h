// Path-coordination diagrams (O'Donnell & Lozano-Perez, 1989): refuses, before anything
// runs, a scenario in which two robots cannot both reach their goals.
//
// For robots i and j on open paths, the diagram is the rectangle [0, U_i] x [0, U_j] of
// arc-length pairs (u_i, u_j), and its blocked set is where the two would be closer than
// D = enforcedSafeDistance(settings, limits_i, limits_j) (safety_distance.h), the distance
// the planner enforces at its checked instants, at rest included. Robots never reverse
// (s_min = 0), so any run of the pair traces a monotone curve (non-decreasing in both u)
// from (0, 0) to (U_i, U_j); when every such curve meets the blocked set, the pair cannot
// both arrive, whatever the planner does.
//
// The diagram is a grid of cells of about 1 cm of arc length per side (h_i, h_j; stored as
// runs of blocked cells per row, found with jumps: pairs whose paths' bounding boxes are D
// apart cost nothing, 50 crossing robots well under a second). Within a cell each robot
// moves at most h / 2 from the cell's centre (u is arc length), so a cell is marked blocked
// only when its centres are closer than D - (h_i + h_j) / 2: every point of a blocked cell
// is truly blocked. A monotone curve through free points touches only
// free cells, and those form a chain of right / up steps; so when dynamic programming finds
// no such chain from the first cell to the last, no monotone curve exists. The refusal is
// SOUND: a refused pair is certainly unable to reach both goals keeping D at every instant.
// (The planner checks D only at its safety_subsamples instants per step and d_safe in
// between, so it could in principle cross a sliver of the blocked set thinner than one
// step's motion; a refusal is exact for the one safety distance, not for that sampling. A
// head-on band is 2 D wide in u_i + u_j, more than the (s_i + s_j) dt / m of a step.)
// The converse does not hold: "passable" means no cut was found at the grid's resolution
// (it can miss blocked regions thinner than about a cell), not that the planner will succeed.
//
// Robots on closed paths (loop: true) have no goal, so no pair with one has a corner
// (U_i, U_j) to reach: such pairs are left out of the diagrams (their starts are still
// checked by the loader against the same distance, scenario_loader.cpp).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mvpc_testbed/path/spline_path.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::scenario {

// Which robot must get through an obstacle of the diagram first, as far as the obstacle's
// contact with the diagram's edges decides it.
enum class Precedence {
  either,   // touches no deciding edge: the pair may pass it either way round
  i_first,  // touches u_i = 0 (i's start blocks j) or u_j = U_j (j's goal blocks i)
  j_first,  // touches u_i = U_i (i's goal blocks j) or u_j = 0 (j's start blocks i)
  neither,  // touches both kinds: it cuts every monotone path (the pair is not passable)
};
const char* toString(Precedence p);

// One connected blocked region ("obstacle") of a pair's diagram, by the arc-length ranges
// of its blocked cells on both paths: while robot i is in [i_from, i_to] and robot j in
// [j_from, j_to] they may be too close (the region inside that box). An inner
// approximation: the true region extends up to about one cell further.
struct Obstacle {
  double i_from = 0.0, i_to = 0.0;  // m of arc length along robot i's path
  double j_from = 0.0, j_to = 0.0;  // m along robot j's
  Precedence forced = Precedence::either;
};

struct PairDiagram {
  int robot_i = -1, robot_j = -1;   // robot ids; i is listed before j in the scenario
  double safe_distance = 0.0;       // D of the pair, m
  bool passable = true;             // some monotone path joins (0, 0) to (U_i, U_j)
  std::vector<Obstacle> obstacles;  // by increasing i_from; empty when never within D
  std::string reason;               // when not passable: who blocks whom, where (for a user)
};

// Every pair of robots on open paths (loop robots are left out, see above), in scenario
// order. Pairs whose paths never come within D have no obstacles.
std::vector<PairDiagram> coordinationDiagrams(const Scenario& scenario);

// Throws ScenarioError (file: the scenario's source, field: both robots) with the reason
// of the first pair that is not passable. Run by the planner and the tools after loading.
void requireCoordination(const Scenario& scenario);

// --- The grid, exposed for tests and tools ---------------------------------------------

// A path cut into cells of equal arc length, each described by the position at its centre.
struct PathCells {
  // Cell side aimed at (m): the grid misses blocked slivers thinner than about a cell, so
  // it stays well below the safety distance (late_braking's sliver is 2.7 cm wide).
  static constexpr double kCellTarget = 0.01;
  // At most this many cells per path: longer paths get longer cells (still sound).
  static constexpr int kMaxCells = 1000;

  double cell = 0.0;                     // m of arc length per cell
  std::vector<Eigen::Vector2d> centres;  // position at u = (k + 1/2) cell
  Eigen::AlignedBox2d box;               // of the centres
};
PathCells pathCells(const path::SplinePath& path);

// Blocked cells b in [from, to] (both included) along robot j's path.
struct BlockedRun {
  int from = 0, to = 0;
};

// The diagram as rows of blocked runs: few per row, however fine the cells.
struct DiagramGrid {
  int cells_i = 0, cells_j = 0;
  double cell_i = 0.0, cell_j = 0.0;  // m of arc length per cell along each path
  // rows[a]: the blocked cells (a, b) of cell a along robot i's path, by increasing b,
  // disjoint. Empty rows (or no rows at all) where nothing is blocked.
  std::vector<std::vector<BlockedRun>> rows;

  bool isBlocked(int a, int b) const;
  // The cell holding (u_i, u_j), clamped to the diagram.
  bool blockedAt(double u_i, double u_j) const;
};
DiagramGrid diagramGrid(const PathCells& i, const PathCells& j, double safe_distance);

// The verdict, obstacles and reason of one pair's grid.
PairDiagram analyseDiagram(const DiagramGrid& grid, int robot_i, int robot_j, double safe_distance);

}  // namespace mvpc::scenario
