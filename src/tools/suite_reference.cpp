// suite_reference [DIR] [--out FILE] [--time-limit S] [--orders K] [--max-robots N]
//                 [--only NAME,NAME,...] [--frontier-points P]
// Computes the certified full-mission reference (eval/reference.h, docs/reference.md) of
// every scenario of DIR (default config/scenarios/suite/) with at most N robots (8): the
// upper bound from audited sequential-planner runs, the lower bound from the MILP with Cbc
// under a time limit per instance. Writes FILE (default DIR/references.json; with --only,
// only the named entries change), prints a progress line per instance on stderr and the
// table on stdout.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "mvpc_testbed/eval/reference_run.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;

namespace {

void usage(std::ostream& out) {
  out << "usage: suite_reference [DIR] [--out FILE] [--time-limit S] [--orders K]\n"
         "                       [--max-robots N] [--only NAME,NAME,...] [--frontier-points P]\n"
         "Certified references of the scenarios of DIR (default config/scenarios/suite/) with\n"
         "at most N robots (default 8): lower bound from a MILP (Cbc, S s each, default 60),\n"
         "upper bound from the sequential planner's audited runs (the scenario's order and K\n"
         "random ones, default 2). Writes FILE (default DIR/references.json). P: blocked points\n"
         "sampled per frontier of each blocked region (default 4).\n";
}

std::string seconds(const std::optional<double>& v) {
  char text[32];
  std::snprintf(text, sizeof text, v ? "%.0f" : "-", v ? *v : 0.0);
  return text;
}

std::string row(const eval::StoredReference& r) {
  char gap[32], line[256];
  std::snprintf(gap, sizeof gap, r.gap() ? "%.1f %%" : "-", r.gap() ? 100.0 * *r.gap() : 0.0);
  std::snprintf(line, sizeof line, "%-28s %2d %2d %6.0f %6s %7s %-6s %7.1f %7.1f %6.0f",
                r.name.c_str(), r.robots, r.n_conn, r.lower, seconds(r.upper).c_str(), gap,
                r.proven ? "yes" : "limit", r.lower_seconds, r.upper_seconds, r.solo);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed = tools::parseCommandLine(argc, argv,
                                              {"--out", "--time-limit", "--orders", "--max-robots",
                                               "--only", "--frontier-points", "--frontier-spacing"},
                                              {}, &args, &error);
  if (const int status = tools::commandLineExit(parsed, args, error, usage); status >= 0) {
    return status;
  }
  const auto fail = [](const std::string& message) {
    std::cerr << "error: " << message << "\n";
    usage(std::cerr);
    return 2;
  };
  if (args.positional.size() > 1) return fail("at most one scenario directory");
  const std::string dir =
      args.positional.empty() ? std::string(MVPC_SUITE_DIR) : args.positional.front();
  const std::string out = args.value("--out", dir + "/references.json");
  eval::ReferenceRunSettings settings;
  if (args.has("--time-limit") &&
      (!tools::parseDouble(args.value("--time-limit"), &settings.lower.time_limit) ||
       settings.lower.time_limit <= 0.0)) {
    return fail("--time-limit expects a positive number of seconds, got '" +
                args.value("--time-limit") + "'");
  }
  long orders = settings.random_orders, max_robots = 8;
  if (args.has("--orders") &&
      (!tools::parseLong(args.value("--orders"), &orders) || orders < 0 || orders > 1000)) {
    return fail("--orders expects an integer in 0..1000, got '" + args.value("--orders") + "'");
  }
  settings.random_orders = static_cast<int>(orders);
  long points = settings.lower.frontier_points;
  if (args.has("--frontier-points") &&
      (!tools::parseLong(args.value("--frontier-points"), &points) || points < 1 ||
       points > 1000)) {
    return fail("--frontier-points expects an integer in 1..1000, got '" +
                args.value("--frontier-points") + "'");
  }
  settings.lower.frontier_points = static_cast<int>(points);
  if (args.has("--frontier-spacing") &&
      (!tools::parseDouble(args.value("--frontier-spacing"), &settings.lower.frontier_spacing) ||
       settings.lower.frontier_spacing < 0.0)) {
    return fail("--frontier-spacing expects a non-negative number of metres, got '" +
                args.value("--frontier-spacing") + "'");
  }
  if (args.has("--max-robots") &&
      (!tools::parseLong(args.value("--max-robots"), &max_robots) || max_robots < 1)) {
    return fail("--max-robots expects a positive integer, got '" + args.value("--max-robots") +
                "'");
  }
  std::set<std::string> only;
  if (args.has("--only")) {
    std::stringstream in(args.value("--only"));
    for (std::string name; std::getline(in, name, ',');) {
      if (name.empty()) return fail("--only expects a comma-separated list of names");
      only.insert(name);
    }
  }

  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() == ".yaml" && (only.empty() || only.count(stem))) {
      files.push_back(entry.path());
    }
  }
  if (ec) {
    std::cerr << "error: cannot read directory " << dir << ": " << ec.message() << "\n";
    return 1;
  }
  std::sort(files.begin(), files.end());
  std::map<std::string, eval::StoredReference> refs;
  if (!only.empty() && std::filesystem::exists(out)) {
    try {
      refs = eval::readReferences(out);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 1;
    }
  }

  std::printf(
      "time limit %.0f s per MILP (Cbc, 1 thread), %d random orders beside the "
      "scenario's; lower / upper / solo in s; proven: the MILP closed (else stopped at "
      "the limit, its best bound)\n\n",
      settings.lower.time_limit, settings.random_orders);
  std::printf("%-28s %2s %2s %6s %6s %7s %-6s %7s %7s %6s\n", "instance", "N", "nc", "lower",
              "upper", "gap", "proven", "milp_s", "runs_s", "solo");
  std::fflush(stdout);
  int failures = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string name = files[k].stem().string();
    try {
      const scenario::Scenario sc = scenario::loadScenario(files[k].string());
      if (static_cast<long>(sc.robots.size()) > max_robots) continue;
      scenario::requireCoordination(sc);
      std::fprintf(stderr, "[%zu/%zu] %s (N %zu): runs, then the MILP ...\n", k + 1, files.size(),
                   name.c_str(), sc.robots.size());
      const eval::StoredReference r = eval::computeReference(sc, name, settings);
      refs[name] = r;
      eval::writeReferences(out, refs, settings.lower);  // after each: a long run can stop
      std::fprintf(stderr, "[%zu/%zu] %s: lower %.0f s (%s), upper %s s, %.1f s + %.1f s\n", k + 1,
                   files.size(), name.c_str(), r.lower, r.proven ? "proven" : "at the time limit",
                   seconds(r.upper).c_str(), r.upper_seconds, r.lower_seconds);
      std::printf("%s\n", row(r).c_str());
      std::fflush(stdout);
    } catch (const std::exception& e) {
      ++failures;
      std::fprintf(stderr, "[%zu/%zu] %s: failed: %s\n", k + 1, files.size(), name.c_str(),
                   e.what());
    }
  }
  std::printf("\nwrote %zu references to %s\n", refs.size(), out.c_str());
  return failures > 0 ? 1 : 0;
}
