// Writes valid N-robot scenarios for tests, benchmarks and the shared-arena suite, seeded.
//
// Layouts (GeneratorLayout):
// - tiles: groups of five robots, each laid out like the five-robot experiment (a start
//   row, a goal row 3.5 m above, paths that leave and arrive straight and cross their
//   neighbours' in between, with a seeded random bend), tiled over a square arena whose
//   area grows with N at least as the five-robot arena's area per robot. Groups are far
//   enough apart not to interact. The only layout with closed paths (`loop`).
// - row_shuffle: one row of starts to a row of goals above it in a random order: every
//   robot whose goal lies past another's crosses that robot's path.
// - lane_grid: robots on horizontal lanes and on vertical lanes, each lane's direction
//   drawn at random: every horizontal path crosses every vertical one.
// - circle: starts on a circle, goals nearly opposite (rotated by a random whole slot and
//   half a slot, so that no goal is another robot's start); every path keeps right of the
//   centre, so that the paths meet pairwise around a roundabout instead of in one point.
// - corridor: robots pass between two columns through one shared narrow corridor, half of
//   them each way on two lanes (keep right) one safety distance and a half apart.
// - corridor_oneway: the same, all robots left to right in one lane.
// Shared layouts put every robot in one problem: no goal or start lies within the safety
// distance of another robot's path (they are spaced by the largest enforced safety
// distance of any pair, with slack), and eta_d is raised where needed so that every
// robot has n_conn neighbours within it at the starts and at the goals. A share of the
// robots (`fast_fraction`) may get a higher s_max (a per-robot `limits:` override).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mvpc::scenario {

enum class GeneratorLayout { kTiles, kRowShuffle, kLaneGrid, kCircle, kCorridor, kCorridorOneWay };

// "tiles", "row_shuffle", ...: the names the tools take.
std::string layoutName(GeneratorLayout layout);
std::optional<GeneratorLayout> parseLayout(const std::string& name);
std::vector<GeneratorLayout> allLayouts();

struct GeneratorSettings {
  GeneratorLayout layout = GeneratorLayout::kTiles;  // tiles: what the soak and the
                                                     // planner benchmark's figures use
  int robots = 5;                                    // N, 1..100
  unsigned seed = 1;           // everything random in the layout (bends, orders, directions)
  double spacing = 0.75;       // m, between neighbouring starts (and goals); shared layouts
                               // widen it to the largest enforced safety distance with slack
  double d_safe = 0.4;         // m
  double eta_d = 2.0;          // m; tiles: >= 2 spacing (two neighbours each); shared layouts:
                               // the least, raised so n_conn holds at the starts and goals
  int n_conn = 2;              // clipped to N - 1
  int horizon = 10;            // H
  double dt = 1.0;             // s
  double s_max = 0.15;         // m/s, every robot but the fast ones
  double fast_fraction = 0.0;  // share of the robots, rounded, given fast_s_max
  double fast_s_max = 0.25;    // m/s, > s_max
  bool loop = false;           // tiles only: closed paths, up to the goal row and back
};

// YAML text of the scenario (loadable by parseScenario); its first line names the
// command that makes it (generatorCommand). Throws std::invalid_argument on settings that
// cannot give a valid scenario, naming the setting.
std::string generateScenarioYaml(const GeneratorSettings& settings);

// The generate_scenario command line that makes these settings' scenario (the options
// that differ from the defaults), e.g. "generate_scenario --layout circle --robots 8".
std::string generatorCommand(const GeneratorSettings& settings);

}  // namespace mvpc::scenario
