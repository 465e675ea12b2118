// bench_coordination [--robots N] [--seed S] [--repeat R]
// Times the coordination diagrams (coordination_diagram.h) of N robots sharing one arena,
// on two layouts where every path meets many others: "circle" (N starts on a circle, each
// driving across it to a point near the opposite side: every pair crosses near the
// centre) and "lattice" (starts on a square lattice, 1 m apart, goals on the lattice
// shifted by half a cell and shuffled), and generate_scenario's layout. Prints, per layout, the
// pairs, the pairs with obstacles, the refused pairs (and why) and the best of R wall times of
// coordinationDiagrams.
// Built with the project, never run as a test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../src/tools/cli.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

void usage(std::ostream& out) {
  out << "usage: bench_coordination [--robots N] [--seed S] [--repeat R]\n"
         "Times the coordination diagrams of N robots (default 50) in one shared arena.\n";
}

struct Segment {
  double x0, y0, x1, y1;
};

std::string scenarioYaml(const std::vector<Segment>& paths, double side) {
  std::ostringstream y;
  y << "name: bench\narena: {width: " << side << ", height: " << side << "}\n"
    << "limits: {s_min: 0.0, s_max: 0.15, a_min: -0.1, a_max: 0.1, omega_max: 1.0}\n"
    << "planner: {dt: 1.0, horizon: 10, d_safe: 0.4, eta_d: " << 2 * side << ", n_conn: 1}\n"
    << "robots:\n";
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const Segment& p = paths[k];
    y << "  - {id: " << k + 1 << ", tag: {id: " << k << "}, waypoints: [[" << p.x0 << ", " << p.y0
      << "], [" << p.x1 << ", " << p.y1 << "]]}\n";
  }
  return y.str();
}

// Radius such that neighbouring starts are 0.9 m apart; goals 0.3 rad past the antipode.
std::string circle(int n) {
  const double radius = std::max(1.5, 0.9 * n / (2 * M_PI)), centre = radius + 0.5;
  std::vector<Segment> paths;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n, b = a + M_PI + 0.3;
    paths.push_back({centre + radius * std::cos(a), centre + radius * std::sin(a),
                     centre + 0.8 * radius * std::cos(b), centre + 0.8 * radius * std::sin(b)});
  }
  return scenarioYaml(paths, 2 * centre);
}

std::string lattice(int n, unsigned seed) {
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  std::vector<int> goal(n);
  std::iota(goal.begin(), goal.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(goal.begin(), goal.end(), rng);
  std::vector<Segment> paths;
  for (int k = 0; k < n; ++k) {
    paths.push_back({0.5 + k % side, 0.5 + k / side, 1.0 + goal[k] % side, 1.0 + goal[k] / side});
  }
  return scenarioYaml(paths, side + 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed =
      tools::parseCommandLine(argc, argv, {"--robots", "--seed", "--repeat"}, {}, &args, &error);
  if (const int status = tools::commandLineExit(parsed, args, error, usage); status >= 0)
    return status;
  long robots = 50, seed = 1, repeat = 3;
  for (auto [name, value] : {std::pair{"--robots", &robots}, std::pair{"--seed", &seed},
                             std::pair{"--repeat", &repeat}}) {
    if (args.has(name) && (!tools::parseLong(args.value(name), value) || *value < 1)) {
      std::cerr << "error: " << name << " expects a positive integer\n";
      return 2;
    }
  }
  std::printf("%-9s %6s %6s %10s %8s %10s\n", "layout", "robots", "pairs", "obstacled", "refused",
              "best_ms");
  scenario::GeneratorSettings generated;
  generated.robots = static_cast<int>(robots);
  generated.seed = static_cast<unsigned>(seed);
  for (const auto& [name, text] :
       {std::pair{"circle", circle(static_cast<int>(robots))},
        std::pair{"lattice", lattice(static_cast<int>(robots), static_cast<unsigned>(seed))},
        std::pair{"generated", scenario::generateScenarioYaml(generated)}}) {
    const scenario::Scenario sc = scenario::parseScenario(text, name);
    double best_ms = INFINITY;
    std::vector<scenario::PairDiagram> pairs;
    for (long r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      pairs = scenario::coordinationDiagrams(sc);
      best_ms = std::min(
          best_ms,
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    const auto count = [&](auto pred) { return std::count_if(pairs.begin(), pairs.end(), pred); };
    std::printf("%-9s %6ld %6zu %10ld %8ld %10.1f\n", name, robots, pairs.size(),
                count([](const auto& d) { return !d.obstacles.empty(); }),
                count([](const auto& d) { return !d.passable; }), best_ms);
    for (const scenario::PairDiagram& d : pairs) {
      if (!d.passable) std::printf("  refused: %s\n", d.reason.c_str());
    }
  }
  return 0;
}
