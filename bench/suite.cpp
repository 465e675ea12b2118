// bench_suite [DIR] [--generate COUNT [--seed-base S] [--layouts L,L,...] [--n-conn K,K,...]
//             [--robots N,N,...] [--horizon H]] [--max-steps N] [--stall-steps N]
//             [--round KIND] [--order POLICY] [--deterministic]
// Runs the planner (the round planner KIND, default sequential: planner_options.h) on shared-arena
// scenarios and audits each run: every *.yaml in DIR (default config/scenarios/suite/), or COUNT
// scenarios drawn by the generator (instance i: seed S + i, layout and n_conn in turn from the
// lists, N from --robots or drawn in 4..20 from the seed, a quarter of the robots fast in every
// other instance). One row per instance: N, status (complete; incomplete after max-steps;
// unsolvable: the planner found every robot not at its goal stuck, and who waits on whom is
// printed; stalled: cut short when nothing has moved for --stall-steps steps; refused), completion
// time, the lower bound (eval/lower_bound.h), their ratio, violations of each kind (eval::audit),
// fallbacks (for lack of time, for infeasibility), deadlocks detected / resolved, solve median and
// p99, round p99; for an instance with a stored reference (DIR/references.json, suite_reference):
// its certified lower and its upper bound and the ratio completion / reference lower bound; then a
// summary line, and every refusal or failure with its reason. Progress lines on stderr. Built with
// the project, never run as a test.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../src/tools/cli.h"
#include "mvpc_testbed/eval/lower_bound.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/eval/reference.h"
#include "mvpc_testbed/eval/run_summary.h"
#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using mvpc::eval::percentile;

namespace {

// "median M, worst W" of `values`; "median -, worst -" when there are none (a 0.00 would
// read as a measured ratio).
std::string medianAndWorst(const std::vector<double>& values) {
  if (values.empty()) return "median -, worst -";
  char text[64];
  std::snprintf(text, sizeof text, "median %.2f, worst %.2f", percentile(values, 0.5),
                *std::max_element(values.begin(), values.end()));
  return text;
}

void usage(std::ostream& out) {
  out << "usage: bench_suite [DIR] [--generate COUNT [--seed-base S] [--layouts L,L,...]\n"
         "                   [--n-conn K,K,...] [--robots N,N,...] [--horizon H]]\n"
         "                   [--max-steps N] [--stall-steps N] [--round KIND] [--order POLICY]\n"
         "                   [--deterministic]\n"
         "Plans and audits every scenario of DIR (default config/scenarios/suite/), or COUNT\n"
         "generated ones (seed S + i; layouts and n_conn taken in turn; N from --robots or\n"
         "drawn in 4..20; defaults: seed-base 1000, every shared layout, n-conn 0,1,2,\n"
         "horizon 10). --max-steps: per instance (default: 4 x the lower bound + 50 steps).\n"
         "--stall-steps N: cut an instance short, as stalled, once the robots' summed progress\n"
         "has not grown by 1 mm in N steps (default 60; 0: never).\n"
         "--round KIND: the round planner (sequential, the default).\n"
         "--order POLICY: every instance's decision-order policy (given, random,\n"
         "distance_to_go, least_slack, reorder_after_fallback) over its right of way.\n"
         "--deterministic: iteration and node limits only, no wall-clock budget.\n";
}

// "a,b,c" -> items; false on an empty item.
bool splitList(const std::string& text, std::vector<std::string>* out) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) return false;
    items.push_back(item);
  }
  if (items.empty() || text.back() == ',') return false;
  *out = items;
  return true;
}

bool parseIntList(const std::string& text, long lo, long hi, std::vector<int>* out) {
  std::vector<std::string> items;
  if (!splitList(text, &items)) return false;
  out->clear();
  for (const std::string& item : items) {
    long v = 0;
    if (!tools::parseLong(item, &v) || v < lo || v > hi) return false;
    out->push_back(static_cast<int>(v));
  }
  return true;
}

// Where an instance comes from: a file, or generator settings.
struct Instance {
  std::string name;
  std::string file;                                     // set for a file
  std::optional<scenario::GeneratorSettings> settings;  // set for a generated one
};

struct Row {
  std::string name;
  int robots = 0, n_conn = 0;
  std::string status;  // complete, incomplete, unsolvable (eval::Outcome), stalled, refused,
                       // error
  std::string reason;  // why refused, failed, or not complete
  double bound = -1.0;
  std::optional<eval::RunSummary> summary;         // of a run (complete, incomplete or stalled)
  std::optional<eval::StoredReference> reference;  // the suite's, where stored
  double wall_s = 0.0;

  int violations() const { return summary ? eval::totalViolations(summary->audit) : 0; }
  double ratio() const {
    const double done = summary ? summary->audit.completion_time : -1.0;
    return done >= 0.0 && bound > 0.0 ? done / bound : -1.0;
  }
  double referenceRatio() const {  // completion / the reference's certified lower bound
    const double done = summary ? summary->audit.completion_time : -1.0;
    return done >= 0.0 && reference && reference->lower > 0.0 ? done / reference->lower : -1.0;
  }
};

// Thrown from the round callback to cut short a run in which nothing moves any more.
struct StalledRun {};

// What runOffline records, recorded again round by round from the callback: a run cut
// short by StalledRun returns nothing, and is summarised from this copy instead. Every
// robot executes the first step of its plan, snapped to its goal once there.
struct RunRecorder {
  const scenario::Scenario& sc;
  planner::OfflineRun run;

  explicit RunRecorder(const scenario::Scenario& scenario) : sc(scenario) {
    for (const scenario::Robot& r : sc.robots) {
      run.robot_ids.push_back(r.id);
      run.u.push_back({0.0});
      run.s.push_back({r.start_speed});
    }
  }
  void record(const planner::RoundReport& report, const planner::RoundPlanner& planner) {
    run.rounds.push_back(report);
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      const scenario::Robot& r = sc.robots[i];
      const plan::RobotPlan& p = planner.plan(r.id);
      planner::OfflineStep row;
      row.step = report.step;
      row.time = report.step * sc.planner.dt;
      row.robot = r.id;
      row.u = run.u[i].back();
      row.s = run.s[i].back();
      row.position = r.path.position(row.u);
      row.fallback = p.fallback;
      row.solve_path = p.solve_path;
      row.stats = planner.solveStats(r.id);
      run.rows.push_back(row);
      plan::RobotState next{p.arc_lengths.front(), p.speeds.front()};
      if (planner.atGoal(r.id, next)) next = {r.path.length(), 0.0};
      run.u[i].push_back(next.u);
      run.s[i].push_back(next.s);
    }
    run.steps = report.step + 1;
  }
  double progress() const {  // m, summed over the robots
    double total = 0.0;
    for (const std::vector<double>& u : run.u) total += u.back();
    return total;
  }
};

// order: the decision-order policy for every instance (none: each scenario's own).
Row runInstance(const Instance& in, const planner::PlannerOptions& options,
                const std::optional<scenario::OrderPolicy>& order, long max_steps,
                long stall_steps) {
  Row row;
  row.name = in.name;
  const auto t0 = std::chrono::steady_clock::now();
  const auto finish = [&row, t0] {
    row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  scenario::Scenario sc;
  try {
    sc = in.settings ? scenario::parseScenario(scenario::generateScenarioYaml(*in.settings),
                                               scenario::generatorCommand(*in.settings))
                     : scenario::loadScenario(in.file);
    scenario::requireCoordination(sc);  // a pair that can never pass each other
    if (order) sc.planner.order.policy = *order;
  } catch (const std::exception& e) {  // ScenarioError (load or coordination), or settings
                                       // the generator refuses
    row.status = "refused";
    row.reason = e.what();
    if (in.settings) row.robots = in.settings->robots;
    finish();
    return row;
  }
  row.robots = static_cast<int>(sc.robots.size());
  row.n_conn = sc.planner.n_conn;
  const eval::AuditSettings audit_settings;
  const auto bound = eval::completionLowerBound(sc, audit_settings.arrival_tolerance);
  row.bound = bound ? bound->time : -1.0;
  const long steps_allowed =
      max_steps > 0
          ? max_steps
          : static_cast<long>(std::ceil(4.0 * std::max(0.0, row.bound) / sc.planner.dt)) + 50;
  RunRecorder recorder(sc);
  double progress = 0.0;   // the most summed progress seen so far
  long progressed_at = 0;  // step at which it last grew by a millimetre
  const auto on_round = [&](const planner::RoundReport& report,
                            const planner::RoundPlanner& planner) {
    recorder.record(report, planner);
    if (recorder.progress() > progress + 1e-3) {
      progress = recorder.progress();
      progressed_at = report.step;
    }
    // A progress line every 50 rounds: one large instance can run for many minutes.
    if (report.step % 50 == 0) {
      std::fprintf(stderr, "  %s: step %ld of at most %ld, round %.0f ms, %d fallbacks\n",
                   in.name.c_str(), report.step, steps_allowed, report.wall_ms, report.fallbacks);
    }
    if (stall_steps > 0 && report.step - progressed_at >= stall_steps) throw StalledRun();
  };
  try {
    bool stalled = false;
    try {
      row.summary = eval::summarizeOfflineRun(
          sc, planner::runOffline(sc, options, steps_allowed, on_round), audit_settings);
    } catch (const StalledRun&) {
      stalled = true;
      row.summary = eval::summarizeOfflineRun(sc, recorder.run, audit_settings);
    }
    const eval::Outcome outcome = row.summary->outcome;
    row.status = stalled ? "stalled" : eval::toString(outcome);
    const long steps = row.summary->planner.steps;
    if (outcome == eval::Outcome::kUnsolvable) {
      row.reason =
          "stopped at step " + std::to_string(steps) + ", every robot not at its goal stuck:";
      for (const eval::DeadlockRecord& d : row.summary->planner.deadlock) {
        row.reason += " robot " + std::to_string(d.robot) + " (since step " +
                      std::to_string(d.since_step) + ")";
        for (const std::string& wait : d.waits) row.reason += " " + wait;
        row.reason += ";";
      }
    } else if (outcome != eval::Outcome::kComplete) {
      row.reason = (stalled ? "no progress for " + std::to_string(stall_steps) +
                                  " steps, cut off at step " + std::to_string(steps)
                            : "not at the goal after " + std::to_string(steps) + " steps") +
                   ": robots not at their goals";
      for (const scenario::Robot& r : sc.robots) {
        if (row.summary->audit.arrival_time.count(r.id) == 0) {
          row.reason += " " + std::to_string(r.id);
        }
      }
    }
  } catch (const std::exception& e) {
    row.status = "error";
    row.reason = e.what();
  }
  finish();
  return row;
}

void printHeader() {
  for (int line = 0; line < 2; ++line) {
    std::printf("%-30s %3s %2s %-10s %6s %5s %s %6s %6s %6s\n", line == 0 ? "instance" : "",
                line == 0 ? "N" : "", line == 0 ? "nc" : "", line == 0 ? "status" : "",
                line == 0 ? "bound" : "s", line == 0 ? "ratio" : "",
                eval::summaryRowHeader(line).c_str(), line == 0 ? "ref_lo" : "s",
                line == 0 ? "ref_hi" : "s", line == 0 ? "seq/lo" : "");
  }
}

void printRow(const Row& r) {
  char bound[16], ratio[16];
  std::snprintf(bound, sizeof bound, r.bound >= 0.0 ? "%.1f" : "-", r.bound);
  std::snprintf(ratio, sizeof ratio, r.ratio() >= 0.0 ? "%.2f" : "-", r.ratio());
  char lower[16], upper[16], reference_ratio[16];
  const bool has_upper = r.reference && r.reference->upper;
  std::snprintf(lower, sizeof lower, r.reference ? "%.0f" : "-",
                r.reference ? r.reference->lower : 0.0);
  std::snprintf(upper, sizeof upper, has_upper ? "%.0f" : "-",
                has_upper ? *r.reference->upper : 0.0);
  std::snprintf(reference_ratio, sizeof reference_ratio, r.referenceRatio() >= 0.0 ? "%.2f" : "-",
                r.referenceRatio());
  std::printf("%-30s %3d %2d %-10s %6s %5s %s %6s %6s %6s\n", r.name.c_str(), r.robots, r.n_conn,
              r.status.c_str(), bound, ratio, r.summary ? eval::summaryRow(*r.summary).c_str() : "",
              lower, upper, reference_ratio);
}

void printSummary(const std::vector<Row>& rows) {
  std::map<std::string, int> status;
  int violations = 0, detected = 0, resolved = 0, fallbacks_time = 0, fallbacks_infeasible = 0;
  long solves = 0;
  std::vector<double> ratios, reference_ratios;
  double round_p99 = 0.0;
  for (const Row& r : rows) {
    ++status[r.status];
    if (!r.summary) continue;
    const eval::PlannerCounts& p = r.summary->planner;
    violations += r.violations();
    detected += p.deadlocks_detected;
    resolved += p.deadlocks_resolved;
    fallbacks_time += p.fallbacksOutOfTime();
    fallbacks_infeasible += p.fallbacksInfeasible();
    solves += p.robot_solves;
    if (r.status == "complete" && r.ratio() >= 0.0) ratios.push_back(r.ratio());
    if (r.status == "complete" && r.referenceRatio() >= 0.0) {
      reference_ratios.push_back(r.referenceRatio());
    }
    round_p99 = std::max(round_p99, percentile(p.round_ms, 0.99));
  }
  std::printf(
      "\nsummary: %zu instances, %d complete, %d incomplete, %d unsolvable, %d stalled, %d "
      "refused, %d errors; "
      "violations %d; deadlocks detected %d, resolved %d; fallbacks %d for time (%.2f %% of "
      "%ld robot solves), %d for infeasibility; ratio to bound %s (over %zu complete); round "
      "p99 worst %.1f ms; completion / reference lower bound %s (over %zu complete with a "
      "reference)\n",
      rows.size(), status["complete"], status["incomplete"], status["unsolvable"],
      status["stalled"], status["refused"], status["error"], violations, detected, resolved,
      fallbacks_time, solves > 0 ? 100.0 * fallbacks_time / solves : 0.0, solves,
      fallbacks_infeasible, medianAndWorst(ratios).c_str(), ratios.size(), round_p99,
      medianAndWorst(reference_ratios).c_str(), reference_ratios.size());
  for (const Row& r : rows) {
    if (!r.reason.empty())
      std::printf("%s %s: %s\n", r.status.c_str(), r.name.c_str(), r.reason.c_str());
  }
}

const char* buildNote() {
#if defined(NDEBUG) && defined(__OPTIMIZE__)
  return "optimized, NDEBUG";
#else
  return "NOT a Release build - timings not representative";
#endif
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed =
      tools::parseCommandLine(argc, argv,
                              {"--generate", "--seed-base", "--layouts", "--n-conn", "--robots",
                               "--horizon", "--max-steps", "--stall-steps", "--round", "--order"},
                              {"--deterministic"}, &args, &error);
  const int exit_now = tools::commandLineExit(parsed, args, error, usage);
  if (exit_now >= 0) return exit_now;
  const auto fail = [](const std::string& message) {
    std::cerr << "error: " << message << "\n";
    usage(std::cerr);
    return 2;
  };
  if (args.positional.size() > 1) return fail("at most one scenario directory");
  const bool generate = args.has("--generate");
  if (generate && !args.positional.empty()) return fail("give a directory or --generate, not both");
  for (const char* option : {"--seed-base", "--layouts", "--n-conn", "--robots", "--horizon"}) {
    if (!generate && args.has(option)) return fail(std::string(option) + " needs --generate");
  }
  planner::PlannerOptions options;
  options.deterministic = args.flag("--deterministic");
  if (args.has("--round")) {
    const auto round = planner::roundKindNamed(args.value("--round"));
    if (!round)
      return fail("--round '" + args.value("--round") + "': " + planner::expectedRoundKinds());
    options.round = *round;
  }
  std::optional<scenario::OrderPolicy> order;
  if (args.has("--order")) {
    order = scenario::orderPolicyNamed(args.value("--order"));
    if (!order)
      return fail("--order '" + args.value("--order") + "': expected one of " +
                  scenario::orderPolicyList());
  }
  long max_steps = 0;
  if (args.has("--max-steps") &&
      (!tools::parseLong(args.value("--max-steps"), &max_steps) || max_steps < 1)) {
    return fail("--max-steps expects a positive integer, got '" + args.value("--max-steps") + "'");
  }
  long stall_steps = 60;
  if (args.has("--stall-steps") &&
      (!tools::parseLong(args.value("--stall-steps"), &stall_steps) || stall_steps < 0)) {
    return fail("--stall-steps expects a non-negative integer, got '" +
                args.value("--stall-steps") + "'");
  }

  std::vector<Instance> instances;
  std::string source;
  std::map<std::string, eval::StoredReference> references;  // by instance name
  if (generate) {
    long count = 0, seed_base = 1000, horizon = 10;
    if (!tools::parseLong(args.value("--generate"), &count) || count < 1 || count > 100000) {
      return fail("--generate expects a count in 1..100000, got '" + args.value("--generate") +
                  "'");
    }
    if (args.has("--seed-base") &&
        (!tools::parseLong(args.value("--seed-base"), &seed_base) || seed_base < 0 ||
         seed_base + count - 1 > static_cast<long>(std::numeric_limits<unsigned>::max()))) {
      return fail(
          "--seed-base expects a non-negative integer (seed-base + count - 1 within "
          "unsigned), got '" +
          args.value("--seed-base") + "'");
    }
    if (args.has("--horizon") &&
        (!tools::parseLong(args.value("--horizon"), &horizon) || horizon < 1 || horizon > 1000)) {
      return fail("--horizon expects an integer in 1..1000, got '" + args.value("--horizon") + "'");
    }
    std::vector<scenario::GeneratorLayout> layouts;
    if (args.has("--layouts")) {
      std::vector<std::string> names;
      if (!splitList(args.value("--layouts"), &names)) {
        return fail("--layouts expects a comma-separated list of layout names");
      }
      for (const std::string& name : names) {
        const auto layout = scenario::parseLayout(name);
        if (!layout) return fail("--layouts: unknown layout '" + name + "'");
        layouts.push_back(*layout);
      }
    } else {
      for (const auto l : scenario::allLayouts()) {
        if (l != scenario::GeneratorLayout::kTiles) layouts.push_back(l);
      }
    }
    std::vector<int> n_conn = {0, 1, 2}, robots;
    if (args.has("--n-conn") && !parseIntList(args.value("--n-conn"), 0, 99, &n_conn)) {
      return fail("--n-conn expects a comma-separated list of integers in 0..99");
    }
    if (args.has("--robots") && !parseIntList(args.value("--robots"), 1, 100, &robots)) {
      return fail("--robots expects a comma-separated list of integers in 1..100");
    }
    for (long i = 0; i < count; ++i) {
      scenario::GeneratorSettings g;
      g.seed = static_cast<unsigned>(seed_base + i);
      g.layout = layouts[i % layouts.size()];
      g.n_conn = n_conn[(i / layouts.size()) % n_conn.size()];
      g.horizon = static_cast<int>(horizon);
      // The instance's own draws (not the layout's): its size and its fast share.
      std::mt19937 draw(g.seed);
      g.robots = robots.empty() ? std::uniform_int_distribution<int>(4, 20)(draw)
                                : robots[i % robots.size()];
      g.fast_fraction = i % 2 == 1 ? 0.25 : 0.0;
      instances.push_back({scenario::layoutName(g.layout) + "_n" + std::to_string(g.robots) + "_c" +
                               std::to_string(g.n_conn) + "_s" + std::to_string(g.seed),
                           "", g});
    }
    source =
        "generated: " + std::to_string(count) + " instances from seed " + std::to_string(seed_base);
  } else {
    const std::string dir =
        args.positional.empty() ? std::string(MVPC_SUITE_DIR) : args.positional.front();
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".yaml") {
        instances.push_back({entry.path().stem().string(), entry.path().string(), std::nullopt});
      }
    }
    if (ec) {
      std::cerr << "error: cannot read directory " << dir << ": " << ec.message() << "\n";
      return 1;
    }
    if (instances.empty()) {
      std::cerr << "error: no *.yaml scenario in " << dir << "\n";
      return 1;
    }
    std::sort(instances.begin(), instances.end(),
              [](const Instance& a, const Instance& b) { return a.name < b.name; });
    source = dir;
    if (std::filesystem::exists(dir + "/references.json")) {
      try {
        references = eval::readReferences(dir + "/references.json");
      } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
      }
    }
  }

  std::printf("machine: nproc %u; build: %s; planner single-threaded, %s\n",
              std::thread::hardware_concurrency(), buildNote(),
              options.deterministic ? "deterministic (no wall-clock budget)"
                                    : "default PlannerOptions (wall-clock budgets)");
  std::printf("scenarios: %s; max-steps %s; round %s; decision order %s\n", source.c_str(),
              max_steps > 0 ? std::to_string(max_steps).c_str() : "4 x bound + 50",
              planner::roundKindName(options.round).c_str(),
              order ? scenario::orderPolicyName(*order).c_str() : "each scenario's");
  std::printf(
      "bound: largest solo minimum (eval/lower_bound.h); ratio: completion / bound; "
      "violations in robot-steps; fb_time / fb_inf: fallbacks for time / infeasibility; dl / "
      "dl_ok: deadlocks detected / resolved; ref_lo / ref_hi: the stored certified reference's "
      "bounds (references.json, docs/reference.md), seq/lo: completion / ref_lo\n\n");
  printHeader();
  std::fflush(stdout);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    std::fprintf(stderr, "[%zu/%zu] %s ...\n", i + 1, instances.size(), instances[i].name.c_str());
    rows.push_back(runInstance(instances[i], options, order, max_steps, stall_steps));
    if (references.count(rows.back().name)) rows.back().reference = references.at(rows.back().name);
    const Row& r = rows.back();
    std::fprintf(stderr, "[%zu/%zu] %s: %s in %.1f s\n", i + 1, instances.size(), r.name.c_str(),
                 r.status.c_str(), r.wall_s);
    printRow(r);
    std::fflush(stdout);
  }
  printSummary(rows);
  const bool clean = std::all_of(rows.begin(), rows.end(), [](const Row& r) {
    return r.status == "complete" && r.violations() == 0;
  });
  return clean ? 0 : 1;
}
