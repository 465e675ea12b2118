// Writes valid N-robot scenarios for tests and benchmarks: robots start on a grid in
// the lower half of a square arena whose area grows with N (as the five-robot arena's
// per-robot area), and drive up to a grid in the upper half; within each block of three
// columns the paths are mirrored so neighbours cross, with a seeded random bend.
#pragma once

#include <string>

namespace mvpc::scenario {

struct GeneratorSettings {
  int robots = 5;             // N, 1..100
  unsigned seed = 1;          // bends of the paths
  double spacing = 0.75;      // m, between neighbouring starts (and goals)
  double d_safe = 0.4;        // m
  double eta_d = 2.0;         // m; >= spacing * sqrt(2) keeps grid neighbours in range
  int n_conn = 2;             // clipped to N - 1
  int horizon = 10;           // H
  double dt = 1.0;            // s
  double s_max = 0.15;        // m/s
  bool loop = false;          // closed paths: out to the goal grid and back
};

// YAML text of the scenario (loadable by parseScenario). Throws std::invalid_argument on
// settings that cannot give a valid scenario, naming the setting.
std::string generateScenarioYaml(const GeneratorSettings& settings);

}  // namespace mvpc::scenario
