// Writes valid N-robot scenarios for tests and benchmarks: groups of five robots, each
// laid out like the five-robot experiment (a start row, a goal row 3.5 m above, paths
// that leave and arrive straight and cross their neighbours' in between, with a seeded
// random bend), tiled over a square arena whose area grows with N at least as the
// five-robot arena's area per robot. Groups are far enough apart not to interact.
#pragma once

#include <string>

namespace mvpc::scenario {

struct GeneratorSettings {
  int robots = 5;         // N, 1..100
  unsigned seed = 1;      // bends of the paths
  double spacing = 0.75;  // m, between neighbouring starts (and goals)
  double d_safe = 0.4;    // m
  double eta_d = 2.0;     // m; >= 2 spacing: each robot starts with two neighbours
  int n_conn = 2;         // clipped to N - 1
  int horizon = 10;       // H
  double dt = 1.0;        // s
  double s_max = 0.15;    // m/s
  bool loop = false;      // closed paths: up to the goal row and back, wider lanes
};

// YAML text of the scenario (loadable by parseScenario). Throws std::invalid_argument on
// settings that cannot give a valid scenario, naming the setting.
std::string generateScenarioYaml(const GeneratorSettings& settings);

}  // namespace mvpc::scenario
