// plan_scenario SCENARIO.yaml [--n-conn K] [--order 3,1,2,...|POLICY] [--round KIND] [--csv FILE]
//               [--json FILE] [--max-steps N] [--quiet] [--deterministic]
// Runs the whole scenario offline (every robot executes its first planned step exactly)
// until every robot is at its goal or the step limit; prints a line per RH step and a
// summary audited from the executed motion (>= 10 sub-samples per step). --deterministic:
// no wall-clock budget, only iteration and node limits (PlannerOptions::deterministic), so
// two runs give the same CSV but its solve_ms column.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

#include "cli.h"
#include "mvpc_testbed/eval/offline_summary.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc;
using mvpc::tools::parseLong;

namespace {

void usage(std::ostream& out) {
  out << "usage: plan_scenario SCENARIO.yaml [--n-conn K] [--order ID,ID,...|POLICY] [--csv FILE]\n"
         "                     [--json FILE] [--max-steps N] [--round KIND] [--quiet]\n"
         "                     [--deterministic]\n"
         "Solves the scenario offline with the receding-horizon planner and audits the run.\n"
         "--order: a decision order (every robot id once) or a policy over the scenario's\n"
         "right of way: given, random, distance_to_go, least_slack, reorder_after_fallback.\n"
         "--round KIND: the round planner (sequential, the default).\n"
         "--deterministic: iteration and node limits only, no wall-clock budget (repeatable).\n";
}

}  // namespace

int main(int argc, char** argv) {
  tools::CommandLine args;
  std::string error;
  const bool parsed = tools::parseCommandLine(
      argc, argv, {"--n-conn", "--max-steps", "--order", "--round", "--csv", "--json"},
      {"--quiet", "--deterministic"}, &args, &error);
  if (const int status = tools::commandLineExit(parsed, args, error, usage); status >= 0)
    return status;
  if (args.positional.size() != 1) {
    if (args.positional.size() > 1) std::cerr << "error: more than one scenario given\n";
    usage(std::cerr);
    return 2;
  }
  long n_conn = -1, max_steps = 1000;
  for (const char* name : {"--n-conn", "--max-steps"}) {
    long v = 0;
    if (!args.has(name)) continue;
    if (!parseLong(args.value(name), &v) || v < 0) {
      std::cerr << "error: " << name << " expects a non-negative integer, got '" << args.value(name)
                << "'\n";
      return 2;
    }
    (std::string(name) == "--n-conn" ? n_conn : max_steps) = v;
  }
  const std::string scenario_path = args.positional.front(), order_text = args.value("--order"),
                    csv_path = args.value("--csv"), json_path = args.value("--json");
  const bool quiet = args.flag("--quiet");

  scenario::Scenario sc;
  try {
    sc = scenario::loadScenario(scenario_path);
    scenario::requireCoordination(sc);  // refuses a pair that can never pass each other
  } catch (const scenario::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  for (const std::string& w : sc.warnings) std::cerr << "warning: " << w << "\n";
  if (n_conn >= 0) {
    if (n_conn > static_cast<long>(sc.robots.size()) - 1) {
      std::cerr << "error: --n-conn " << n_conn << " exceeds the number of other robots ("
                << sc.robots.size() - 1 << ")\n";
      return 2;
    }
    sc.planner.n_conn = static_cast<int>(n_conn);
  }
  if (const auto policy = scenario::orderPolicyNamed(order_text)) {
    sc.planner.order.policy = *policy;  // over the right of way the file gives
  } else if (!order_text.empty()) {
    std::vector<int> ids;
    std::stringstream in(order_text);
    std::string item;
    while (std::getline(in, item, ',')) {
      long id = 0;
      // Within int first: a larger number must not wrap round to a robot's id.
      if (!parseLong(item, &id) || id != static_cast<int>(id) ||
          !sc.hasRobot(static_cast<int>(id))) {
        std::cerr << "error: --order: '" << item
                  << "' is not a robot id of the scenario (nor is the whole a policy: "
                  << scenario::orderPolicyList() << ")\n";
        return 2;
      }
      ids.push_back(static_cast<int>(id));
    }
    const std::set<int> unique(ids.begin(), ids.end());
    if (unique.size() != ids.size() || ids.size() != sc.robots.size()) {
      std::cerr << "error: --order must list every robot id exactly once\n";
      return 2;
    }
    sc.planner.order.policy = scenario::OrderPolicy::kGiven;
    sc.planner.order.ids = ids;
  }

  planner::PlannerOptions options;
  options.deterministic = args.flag("--deterministic");
  if (args.has("--round")) {
    const auto round = planner::roundKindNamed(args.value("--round"));
    if (!round) {
      std::cerr << "error: --round '" << args.value("--round")
                << "': " << planner::expectedRoundKinds() << "\n";
      return 2;
    }
    options.round = *round;
  }
  if (!quiet) {
    std::printf("%-5s %7s %9s %5s %5s %5s  %s\n", "step", "time_s", "round_ms", "fb", "fb_t", "dl",
                "robots (id:u/s path)");
  }
  const planner::OfflineRun run = planner::runOffline(
      sc, options, max_steps, [&](const planner::RoundReport& r, const planner::RoundPlanner& p) {
        if (quiet) return;
        int out_of_time = 0;
        for (const auto& robot : sc.robots)
          out_of_time += p.plan(robot.id).fallback && p.solveStats(robot.id).out_of_time;
        const std::string deadlocks =
            std::to_string(r.deadlocks_detected) + "/" + std::to_string(r.deadlocks_resolved);
        std::printf("%-5ld %7.1f %9.2f %5d %5d %5s ", r.step, r.step * sc.planner.dt, r.wall_ms,
                    r.fallbacks, out_of_time, deadlocks.c_str());
        for (const auto& robot : sc.robots) {
          const plan::RobotPlan& plan = p.plan(robot.id);
          std::printf(" %d:%.2f/%.2f%s", robot.id, plan.start_u, plan.start_s,
                      plan.fallback                                         ? "F"
                      : plan.solve_path == plan::SolvePath::kBranchAndBound ? "B"
                                                                            : "");
        }
        std::printf("%s\n", r.retried ? (r.retry_helped ? "  (re-ordered: helped)"
                                                        : "  (re-ordered: no help)")
                                      : "");
      });

  const eval::RunSummary summary = eval::summarizeOfflineRun(sc, run);
  std::cout << "\n";
  eval::printSummary(std::cout, sc, summary);

  if (!csv_path.empty()) {
    std::ofstream csv(csv_path);
    // The columns first; then how each solve went.
    csv << "step,time,robot,u,x,y,speed,fallback,solve_ms,solve_path,nlp_solves,bb_nodes,"
           "ipopt_iterations\n";
    for (const planner::OfflineStep& row : run.rows) {
      csv << row.step << ',' << row.time << ',' << row.robot << ',' << row.u << ','
          << row.position.x() << ',' << row.position.y() << ',' << row.s << ','
          << (row.fallback ? 1 : 0) << ',' << row.stats.wall_ms << ','
          << plan::toString(row.solve_path) << ',' << row.stats.nlp_solves << ','
          << row.stats.bb_nodes << ',' << row.stats.ipopt_iterations << '\n';
    }
    if (!csv) {
      std::cerr << "error: cannot write " << csv_path << "\n";
      return 1;
    }
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << eval::runSummaryJson(sc, summary).dump(2) << "\n";
    if (!out) {
      std::cerr << "error: cannot write " << json_path << "\n";
      return 1;
    }
  }
  return summary.outcome == eval::Outcome::kComplete ? 0 : 3;
}
