// bench_planner [--robots 2,5,10,...] [--horizons 5,10,...] [--max-steps N] [--seed S]
//               [--linear-solver dense|mumps] [--rounds sequential,joint] [--deterministic]
// Benchmarks the receding-horizon planner on generated scenarios: for every (N, H) it
// runs the whole scenario offline (runOffline, default PlannerOptions but for
// --linear-solver, Ipopt's solver of its KKT systems, --rounds, the round planners to
// compare (a row each), and --deterministic, which replaces the wall-clock budgets by
// iteration and node limits) and prints one table row: round planner, solves
// (of robots not at their goal), steps run, round time (median), Ipopt iterations per
// solve (median), then the run's summary row (eval/run_summary.h): outcome, completion
// time and violations of each kind (audited from the executed motion), fallbacks for
// time and for infeasibility, deadlocks, solve time (median, p99), round time (p99). Last
// a line with the violations summed over every case.
// Built with the project, never run as a test.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../src/tools/cli.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using mvpc::eval::percentile;
using mvpc::tools::parseLong;

namespace {

void usage(std::ostream& out) {
  out << "usage: bench_planner [--robots N,N,...] [--horizons H,H,...] [--max-steps N] [--seed S]\n"
         "                     [--linear-solver dense|mumps] [--rounds KIND,KIND,...]\n"
         "                     [--deterministic]\n"
         "Times the receding-horizon planner on generated scenarios (defaults: robots\n"
         "2,5,10,20,50; horizons 5,10,20; max-steps 400; seed 1; linear solver dense;\n"
         "rounds sequential; a row per round planner, e.g. --rounds sequential,joint).\n"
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
  planner::RoundKind round = planner::RoundKind::kSequential;
  eval::RunSummary summary;  // audited from the executed motion
  double round_med = 0.0;
  double iter_med = 0.0;
  double case_s = 0.0;  // wall time of the whole case (generation, run, audit)
  std::string error;    // set when the case could not run
};

CaseResult runCase(int robots, int horizon, unsigned seed, long max_steps,
                   const planner::PlannerOptions& options) {
  CaseResult c;
  c.robots = robots;
  c.horizon = horizon;
  c.round = options.round;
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
    c.summary = eval::summarizeOfflineRun(sc, run);
    std::vector<double> iterations;
    for (const planner::OfflineStep& row : run.rows) {
      if (row.solve_path != plan::SolvePath::kAtGoal)
        iterations.push_back(static_cast<double>(row.stats.ipopt_iterations));
    }
    c.round_med = percentile(c.summary.planner.round_ms, 0.5);
    c.iter_med = percentile(iterations, 0.5);
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  c.case_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

constexpr const char* kLeadFormat = "%-10s %4s %3s %7s %6s %9s %9s ";

void printHeader() {
  std::printf(kLeadFormat, "round", "N", "H", "solves", "steps", "round_med", "ipopt_it");
  std::printf("%s\n", eval::summaryRowHeader(0).c_str());
  std::printf(kLeadFormat, "", "", "", "", "", "ms", "median");
  std::printf("%s\n", eval::summaryRowHeader(1).c_str());
}

void printRow(const CaseResult& c) {
  if (!c.error.empty()) {
    std::printf("%-10s %4d %3d  error: %s\n", planner::roundKindName(c.round).c_str(), c.robots,
                c.horizon, c.error.c_str());
    return;
  }
  std::printf("%-10s %4d %3d %7d %6ld %9.2f %9.1f %s\n", planner::roundKindName(c.round).c_str(),
              c.robots, c.horizon, c.summary.planner.robot_solves, c.summary.planner.steps,
              c.round_med, c.iter_med, eval::summaryRow(c.summary).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> robots = {2, 5, 10, 20, 50};
  std::vector<int> horizons = {5, 10, 20};
  long max_steps = 400;
  long seed = 1;
  planner::PlannerOptions options;
  std::vector<planner::RoundKind> rounds = {planner::RoundKind::kSequential};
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
        arg != "--linear-solver" && arg != "--rounds") {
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
    } else if (arg == "--rounds") {
      rounds.clear();
      std::stringstream in(value);
      std::string name;
      while (std::getline(in, name, ',')) {
        const std::optional<planner::RoundKind> kind = planner::roundKindNamed(name);
        if (!kind) {
          std::cerr << "error: --rounds '" << name << "': " << planner::expectedRoundKinds()
                    << "\n";
          return 2;
        }
        rounds.push_back(*kind);
      }
      if (rounds.empty()) {
        std::cerr << "error: --rounds needs at least one round planner\n";
        return 2;
      }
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

  int failed = 0, cases = 0, violated = 0;
  eval::AuditResult total;  // violation counts summed over the cases
  for (const int n : robots) {
    for (const int h : horizons) {
      for (const planner::RoundKind round : rounds) {
        options.round = round;
        const std::string kind = planner::roundKindName(round);
        std::cerr << kind << " N=" << n << " H=" << h << " ..." << std::endl;
        const CaseResult c = runCase(n, h, static_cast<unsigned>(seed), max_steps, options);
        std::fprintf(stderr, "%s N=%d H=%d done in %.1f s\n", kind.c_str(), n, h, c.case_s);
        printRow(c);
        std::fflush(stdout);
        failed += c.error.empty() ? 0 : 1;
        if (!c.error.empty()) continue;
        const eval::AuditResult& a = c.summary.audit;
        ++cases;
        violated += eval::totalViolations(a) > 0;
        total.safety_violations += a.safety_violations;
        total.connectivity_violations += a.connectivity_violations;
        total.speed_violations += a.speed_violations;
        total.acceleration_violations += a.acceleration_violations;
        total.turn_rate_violations += a.turn_rate_violations;
        total.goal_overrun_violations += a.goal_overrun_violations;
      }
    }
  }
  std::printf(
      "\nviolations: %d over %d cases (%d with any): safety %d, connectivity %d, speed %d, "
      "acceleration %d, turn rate %d, u > U %d\n",
      eval::totalViolations(total), cases, violated, total.safety_violations,
      total.connectivity_violations, total.speed_violations, total.acceleration_violations,
      total.turn_rate_violations, total.goal_overrun_violations);
  return failed == 0 ? 0 : 1;
}
