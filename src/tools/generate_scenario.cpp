// generate_scenario --robots N [--layout L] [--seed S] [--horizon H] [--n-conn K]
//                   [--fast-fraction F] [--fast-s-max V] [--s-max V] [--spacing M]
//                   [--d-safe M] [--eta-d M] [--dt S] [--loop] [--out FILE]
// Writes a valid N-robot scenario (N <= 100) of one of the generator's layouts
// (scenario_generator.h). The text is validated with the scenario loader before it is
// written; its first line names the command that makes it.
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>

#include "cli.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {

std::string layoutList() {
  std::string names;
  for (const GeneratorLayout l : allLayouts()) names += (names.empty() ? "" : ", ") + layoutName(l);
  return names;
}

void usage(std::ostream& out) {
  out << "usage: generate_scenario --robots N [--layout L] [--seed S] [--horizon H] [--n-conn K]\n"
         "                         [--fast-fraction F] [--fast-s-max V] [--s-max V]\n"
         "                         [--spacing M] [--d-safe M] [--eta-d M] [--dt S] [--loop]\n"
         "                         [--out FILE]\n"
         "Writes a valid N-robot scenario (1 <= N <= 100) to FILE or standard output.\n"
         "Layouts: "
      << layoutList()
      << " (default tiles: independent groups of five;\n"
         "the others put every robot in one shared arena). --fast-fraction F gives that share\n"
         "of the robots s_max = --fast-s-max (0.25 m/s). --loop: closed paths (tiles only).\n";
}

}  // namespace

int main(int argc, char** argv) {
  GeneratorSettings g;
  std::string out;
  bool have_robots = false;
  const std::map<std::string, int*> integers = {
      {"--robots", &g.robots}, {"--horizon", &g.horizon}, {"--n-conn", &g.n_conn}};
  const std::map<std::string, double*> numbers = {{"--fast-fraction", &g.fast_fraction},
                                                  {"--fast-s-max", &g.fast_s_max},
                                                  {"--s-max", &g.s_max},
                                                  {"--spacing", &g.spacing},
                                                  {"--d-safe", &g.d_safe},
                                                  {"--eta-d", &g.eta_d},
                                                  {"--dt", &g.dt}};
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
    const bool known = arg == "--out" || arg == "--layout" || arg == "--seed" ||
                       integers.count(arg) > 0 || numbers.count(arg) > 0;
    if (!known) {
      std::cerr << "error: unknown option " << arg << "\n";
      usage(std::cerr);
      return 2;
    }
    if (i + 1 >= argc) {
      std::cerr << "error: " << arg << " needs a value\n";
      usage(std::cerr);
      return 2;
    }
    const std::string value = argv[++i];
    long integer = 0;
    if (arg == "--out") {
      out = value;
    } else if (arg == "--layout") {
      const auto layout = parseLayout(value);
      if (!layout) {
        std::cerr << "error: --layout expects one of " << layoutList() << ", got '" << value
                  << "'\n";
        return 2;
      }
      g.layout = *layout;
    } else if (arg == "--seed") {
      if (!mvpc::tools::parseLong(value, &integer) || integer < 0 ||
          integer > static_cast<long>(std::numeric_limits<unsigned>::max())) {
        std::cerr << "error: --seed expects an integer in [0, "
                  << std::numeric_limits<unsigned>::max() << "], got '" << value << "'\n";
        return 2;
      }
      g.seed = static_cast<unsigned>(integer);
    } else if (integers.count(arg)) {
      // Within int: a larger number must not wrap round to a small valid one.
      if (!mvpc::tools::parseLong(value, &integer) || integer < std::numeric_limits<int>::min() ||
          integer > std::numeric_limits<int>::max()) {
        std::cerr << "error: " << arg << " expects an integer, got '" << value << "'\n";
        return 2;
      }
      *integers.at(arg) = static_cast<int>(integer);
      have_robots |= arg == "--robots";
    } else if (!mvpc::tools::parseDouble(value, numbers.at(arg))) {
      std::cerr << "error: " << arg << " expects a number, got '" << value << "'\n";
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
  std::cerr << "wrote " << g.robots << "-robot " << layoutName(g.layout) << " scenario to " << out
            << "\n";
  return 0;
}
