// bench_planner [--robots 2,5,10,...] [--horizons 5,10,...] [--max-steps N] [--seed S]
//               [--linear-solver dense|mumps] [--deterministic]
// Benchmarks the receding-horizon planner on generated scenarios: for every (N, H) it
// runs the whole scenario offline (runOffline, default PlannerOptions but for
// --linear-solver, Ipopt's solver of its KKT systems, and --deterministic, which replaces
// the wall-clock budgets by iteration and node limits) and prints one table row: per-robot
// solve time (median, p99; every solve of a robot not at its goal),
// full-round time (median, p99), Ipopt iterations per solve (median), fallbacks,
// completion time (audited from the executed motion) and steps run.
// Built with the project, never run as a test.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../src/tools/cli.h"
#include "mvpc_testbed/eval/audit.h"
#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using mvpc::eval::percentile;
using mvpc::tools::parseLong;

namespace {

void usage(std::ostream& out) {
  out << "usage: bench_planner [--robots N,N,...] [--horizons H,H,...] [--max-steps N] [--seed S]\n"
         "                     [--linear-solver dense|mumps] [--deterministic]\n"
         "Times the receding-horizon planner on generated scenarios (defaults: robots\n"
         "2,5,10,20,50; horizons 5,10,20; max-steps 400; seed 1; linear solver dense).\n"
         "--deterministic: iteration and node limits only, no wall-clock budget.\n";
}

// "2,5,10" -> {2, 5, 10}; every item an integer in [lo, hi].
bool parseList(const std::string& text, long lo, long hi, std::vector<int>* out) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    long v = 0;
    if (!parseLong(item, &v) || v < lo || v > hi) return false;
    values.push_back(static_cast<int>(v));
  }
  if (values.empty() || text.back() == ',') return false;
  *out = values;
  return true;
}

const char* buildNote() {
#if defined(NDEBUG) && defined(__OPTIMIZE__)
  return "optimized, NDEBUG (Release-like)";
#elif defined(__OPTIMIZE__)
  return "optimized, assertions ON (not NDEBUG)";
#elif defined(NDEBUG)
  return "NOT optimized (no -O), NDEBUG";
#else
  return "NOT optimized, assertions ON (Debug-like) - timings not representative";
#endif
}

struct CaseResult {
  int robots = 0, horizon = 0;
  std::size_t solves = 0;
  double solve_med = 0.0, solve_p99 = 0.0;
  double round_med = 0.0, round_p99 = 0.0;
  double iter_med = 0.0;
  int fallbacks = 0;
  double completion = -1.0;  // s, -1: not complete
  long steps = 0;
  double case_s = 0.0;  // wall time of the whole case (generation, run, audit)
  std::string error;    // set when the case could not run
};

CaseResult runCase(int robots, int horizon, unsigned seed, long max_steps,
                   const planner::PlannerOptions& options) {
  CaseResult c;
  c.robots = robots;
  c.horizon = horizon;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    scenario::GeneratorSettings gen;
    gen.robots = robots;
    gen.horizon = horizon;
    gen.seed = seed;
    const std::string label = "generated(N=" + std::to_string(robots) +
                              ",H=" + std::to_string(horizon) + ",seed=" + std::to_string(seed) +
                              ")";
    const scenario::Scenario sc =
        scenario::parseScenario(scenario::generateScenarioYaml(gen), label);
    scenario::requireCoordination(sc);

    const planner::OfflineRun run = planner::runOffline(sc, options, max_steps);

    std::vector<double> solve_ms, iterations, round_ms;
    for (const planner::OfflineStep& row : run.rows) {
      if (row.solve_path == plan::SolvePath::kAtGoal) continue;
      solve_ms.push_back(row.stats.wall_ms);
      iterations.push_back(static_cast<double>(row.stats.ipopt_iterations));
      c.fallbacks += row.fallback ? 1 : 0;
    }
    for (const planner::RoundReport& r : run.rounds) round_ms.push_back(r.wall_ms);

    std::vector<eval::ExecutedTrajectory> executed;
    for (std::size_t i = 0; i < run.robot_ids.size(); ++i) {
      executed.push_back({run.robot_ids[i], run.u[i], run.s[i]});
    }
    const eval::AuditResult a = eval::audit(sc, executed);

    c.solves = solve_ms.size();
    c.solve_med = percentile(solve_ms, 0.5);
    c.solve_p99 = percentile(solve_ms, 0.99);
    c.round_med = percentile(round_ms, 0.5);
    c.round_p99 = percentile(round_ms, 0.99);
    c.iter_med = percentile(iterations, 0.5);
    c.completion = a.completion_time;
    c.steps = run.steps;
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  c.case_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

void printHeader() {
  std::printf("%4s %3s %7s %11s %11s %11s %11s %9s %9s %10s %6s\n", "N", "H", "solves", "solve_med",
              "solve_p99", "round_med", "round_p99", "ipopt_it", "fallbacks", "complete", "steps");
  std::printf("%4s %3s %7s %11s %11s %11s %11s %9s %9s %10s %6s\n", "", "", "", "ms", "ms", "ms",
              "ms", "median", "", "s", "");
}

void printRow(const CaseResult& c) {
  if (!c.error.empty()) {
    std::printf("%4d %3d  error: %s\n", c.robots, c.horizon, c.error.c_str());
    return;
  }
  char completion[32];
  if (c.completion >= 0.0) {
    std::snprintf(completion, sizeof completion, "%.1f", c.completion);
  } else {
    std::snprintf(completion, sizeof completion, "-");
  }
  std::printf("%4d %3d %7zu %11.2f %11.2f %11.2f %11.2f %9.1f %9d %10s %6ld\n", c.robots, c.horizon,
              c.solves, c.solve_med, c.solve_p99, c.round_med, c.round_p99, c.iter_med, c.fallbacks,
              completion, c.steps);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> robots = {2, 5, 10, 20, 50};
  std::vector<int> horizons = {5, 10, 20};
  long max_steps = 400;
  long seed = 1;
  planner::PlannerOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    }
    if (arg == "--deterministic") {
      options.deterministic = true;
      continue;
    }
    if (arg != "--robots" && arg != "--horizons" && arg != "--max-steps" && arg != "--seed" &&
        arg != "--linear-solver") {
      std::cerr << "error: unknown argument '" << arg << "'\n";
      usage(std::cerr);
      return 2;
    }
    if (i + 1 >= argc) {
      std::cerr << "error: " << arg << " needs a value\n";
      return 2;
    }
    const std::string value = argv[++i];
    if (arg == "--robots") {
      if (!parseList(value, 1, 100, &robots)) {
        std::cerr << "error: --robots expects a comma-separated list of integers in 1..100, got '"
                  << value << "'\n";
        return 2;
      }
    } else if (arg == "--horizons") {
      if (!parseList(value, 1, 1000, &horizons)) {
        std::cerr << "error: --horizons expects a comma-separated list of positive integers, got '"
                  << value << "'\n";
        return 2;
      }
    } else if (arg == "--max-steps") {
      if (!parseLong(value, &max_steps) || max_steps < 1) {
        std::cerr << "error: --max-steps expects a positive integer, got '" << value << "'\n";
        return 2;
      }
    } else if (arg == "--linear-solver") {
      if (value != "dense" && value != "mumps") {
        std::cerr << "error: --linear-solver expects dense or mumps, got '" << value << "'\n";
        return 2;
      }
      options.linear_solver =
          value == "dense" ? planner::LinearSolver::kDense : planner::LinearSolver::kMumps;
    } else {  // --seed
      if (!parseLong(value, &seed) || seed < 0 ||
          seed > static_cast<long>(std::numeric_limits<unsigned>::max())) {
        std::cerr << "error: --seed expects a non-negative integer, got '" << value << "'\n";
        return 2;
      }
    }
  }

  std::printf(
      "machine: nproc %u; build: %s; planner single-threaded, default PlannerOptions, "
      "linear solver %s%s\n",
      std::thread::hardware_concurrency(), buildNote(),
      options.linear_solver == planner::LinearSolver::kDense ? "dense" : "mumps",
      options.deterministic ? ", deterministic (no wall-clock budget)" : "");
  std::printf(
      "generated scenarios, seed %ld, max-steps %ld; solve stats over robot solves not at goal\n\n",
      seed, max_steps);
  printHeader();
  std::fflush(stdout);

  int failed = 0;
  for (const int n : robots) {
    for (const int h : horizons) {
      std::cerr << "N=" << n << " H=" << h << " ..." << std::endl;
      const CaseResult c = runCase(n, h, static_cast<unsigned>(seed), max_steps, options);
      std::fprintf(stderr, "N=%d H=%d done in %.1f s\n", n, h, c.case_s);
      printRow(c);
      std::fflush(stdout);
      failed += c.error.empty() ? 0 : 1;
    }
  }
  return failed == 0 ? 0 : 1;
}
