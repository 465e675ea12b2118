// generate_scenario --robots N [--seed S] [--horizon H] [--n-conn K] [--loop] [--out FILE]
// Writes a valid N-robot scenario (N <= 100) in a proportionally larger arena. The text
// is validated with the scenario loader before it is written.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

#include "cli.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {
void usage(std::ostream& out) {
  out << "usage: generate_scenario --robots N [--seed S] [--horizon H] [--n-conn K] [--loop]\n"
         "                         [--out FILE]\n"
         "Writes a valid N-robot scenario (1 <= N <= 100) to FILE or standard output.\n";
}

}  // namespace

int main(int argc, char** argv) {
  GeneratorSettings g;
  std::string out;
  bool have_robots = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    }
    if (arg == "--loop") {
      g.loop = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::cerr << "error: " << arg << " needs a value\n";
      usage(std::cerr);
      return 2;
    }
    const std::string value = argv[++i];
    long number = 0;
    if (arg == "--out") {
      out = value;
    } else if (arg == "--robots" || arg == "--seed" || arg == "--horizon" || arg == "--n-conn") {
      // Within int: a larger number must not wrap round to a small valid one.
      if (!mvpc::tools::parseLong(value, &number) || number < std::numeric_limits<int>::min() ||
          number > std::numeric_limits<int>::max()) {
        std::cerr << "error: " << arg << " expects an integer, got '" << value << "'\n";
        return 2;
      }
      const int v = static_cast<int>(number);
      if (arg == "--robots") g.robots = v, have_robots = true;
      if (arg == "--seed") g.seed = static_cast<unsigned>(v);
      if (arg == "--horizon") g.horizon = v;
      if (arg == "--n-conn") g.n_conn = v;
    } else {
      std::cerr << "error: unknown option " << arg << "\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (!have_robots) {
    std::cerr << "error: --robots N is required\n";
    usage(std::cerr);
    return 2;
  }
  std::string text;
  try {
    text = generateScenarioYaml(g);
    parseScenario(text, "generated");  // refuse to write anything the loader would refuse
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  if (out.empty()) {
    std::cout << text;
    return 0;
  }
  std::ofstream file(out);
  if (!(file << text)) {
    std::cerr << "error: cannot write " << out << "\n";
    return 1;
  }
  std::cerr << "wrote " << g.robots << "-robot scenario to " << out << "\n";
  return 0;
}
