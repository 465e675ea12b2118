// describe_scenario SCENARIO.yaml: loads and validates a scenario and prints its summary
// (robots, path lengths, curvature extremes, turn-limited stretches, comm range).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {

void usage(std::ostream& out) {
  out << "usage: describe_scenario SCENARIO.yaml\n"
         "Validates the scenario and prints robots, path lengths, curvature extremes\n"
         "and the communication range.\n";
}

}  // namespace

int main(int argc, char** argv) {
  mvpc::tools::CommandLine args;
  std::string error;
  const bool parsed = mvpc::tools::parseCommandLine(argc, argv, {}, {}, &args, &error);
  if (const int status = mvpc::tools::commandLineExit(parsed, args, error, usage); status >= 0)
    return status;
  if (args.positional.size() != 1) {
    if (args.positional.size() > 1) std::cerr << "error: more than one scenario given\n";
    usage(std::cerr);
    return 2;
  }
  Scenario s;
  try {
    s = loadScenario(args.positional.front());
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";

  const PlannerSettings& p = s.planner;
  std::printf("scenario %s (%s)\n", s.name.c_str(), s.source.c_str());
  std::printf("arena %.2f m x %.2f m, %zu robots\n", s.arena.width, s.arena.height,
              s.robots.size());
  std::printf("planner: dt %.3g s, horizon %d steps, d_safe %.3g m, n_conn %d, order %s\n", p.dt,
              p.horizon, p.d_safe, p.n_conn, p.order.random ? "random" : "given");
  if (p.radio) {
    std::printf(
        "comm range eta_d %.3f m (derived: robust range at outage <= %.3g, path-loss "
        "exponent %.2f, shadowing %.1f dB)\n",
        p.eta_d, p.radio->outage_threshold, p.radio->path_loss_exponent, p.radio->shadowing_std_db);
  } else {
    std::printf("comm range eta_d %.3f m (given)\n", p.eta_d);
  }
  std::printf("\n%5s %5s %8s %8s %9s %9s %7s %7s  %s\n", "robot", "tag", "length", "s_max",
              "kappa_min", "kappa_max", "start", "loop", "start -> goal");
  for (const Robot& r : s.robots) {
    double kmin = INFINITY, kmax = -INFINITY;
    for (double u = 0.0; u <= r.path.length(); u += 0.005) {
      const double k = r.path.curvature(u);
      kmin = std::min(kmin, k);
      kmax = std::max(kmax, k);
    }
    std::printf(
        "%5d %5d %7.3fm %6.3f/s %8.3f/m %8.3f/m %5.2f/s %7s  (%.2f, %.2f) -> (%.2f, %.2f)\n", r.id,
        r.tag.id, r.path.length(), r.limits.s_max, kmin, kmax, r.start_speed, r.loop ? "yes" : "no",
        r.start().x(), r.start().y(), r.goal().x(), r.goal().y());
  }
  return 0;
}
