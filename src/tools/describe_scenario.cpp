// describe_scenario SCENARIO.yaml: loads and validates a scenario and prints its summary
// (robots, path lengths, curvature extremes, turn-limited stretches, comm range) and each
// pair's coordination verdict (coordination_diagram.h); exit status 1 if a pair is refused.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "mvpc_testbed/scenario/coordination_diagram.h"
#include "mvpc_testbed/scenario/scenario_loader.h"

using namespace mvpc::scenario;

namespace {

void usage(std::ostream& out) {
  out << "usage: describe_scenario SCENARIO.yaml\n"
         "Validates the scenario and prints robots, path lengths, curvature extremes\n"
         "and the communication range, and whether each pair of robots can pass each other\n"
         "(exit status 1 if a pair cannot).\n";
}

// Which robot passes an obstacle first, in words.
std::string order(const PairDiagram& d, Precedence p) {
  switch (p) {
    case Precedence::i_first:
      return "robot " + std::to_string(d.robot_i) + " first";
    case Precedence::j_first:
      return "robot " + std::to_string(d.robot_j) + " first";
    case Precedence::neither:
      return "cuts every order";
    case Precedence::either:
      break;
  }
  return "either order";
}

// Each pair's verdict; the pairs that never come within their distance in one line.
// Returns the number of refused pairs.
int printCoordination(const Scenario& s) {
  std::printf("\ncoordination (each pair against its enforced safety distance):\n");
  int apart = 0, refused = 0;
  for (const PairDiagram& d : coordinationDiagrams(s)) {
    if (d.obstacles.empty()) {
      ++apart;
      continue;
    }
    std::printf("  robots %d-%d (D %.3f m): ", d.robot_i, d.robot_j, d.safe_distance);
    if (!d.passable) {
      ++refused;
      std::printf("REFUSED: %s\n", d.reason.c_str());
      continue;
    }
    std::printf("passable;");
    for (const Obstacle& o : d.obstacles) {
      std::printf(" u_%d [%.2f, %.2f] x u_%d [%.2f, %.2f] m (%s);", d.robot_i, o.i_from, o.i_to,
                  d.robot_j, o.j_from, o.j_to, order(d, o.forced).c_str());
    }
    std::printf("\n");
  }
  std::printf("  other pairs (%d): never within their enforced safety distance\n", apart);
  for (const Robot& r : s.robots) {
    if (r.loop) std::printf("  robot %d drives a loop: in no diagram (it has no goal)\n", r.id);
  }
  return refused;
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
              p.horizon, p.d_safe, p.n_conn, orderPolicyName(p.order.policy).c_str());
  if (p.radio) {
    std::printf(
        "comm range eta_d %.3f m (derived: robust range at outage <= %.3g, path-loss "
        "exponent %.2f, shadowing %.1f dB)\n",
        p.eta_d, p.radio->outage_threshold, p.radio->path_loss_exponent, p.radio->shadowing_std_db);
  } else {
    std::printf("comm range eta_d %.3f m (given)\n", p.eta_d);
  }
  std::printf("\n%5s %7s %5s %8s %8s %9s %9s %7s %7s  %s\n", "robot", "kind", "tag", "length",
              "s_max", "kappa_min", "kappa_max", "start", "loop", "start -> goal");
  for (const Robot& r : s.robots) {
    double kmin = INFINITY, kmax = -INFINITY;
    for (double u = 0.0; u <= r.path.length(); u += 0.005) {
      const double k = r.path.curvature(u);
      kmin = std::min(kmin, k);
      kmax = std::max(kmax, k);
    }
    std::printf(
        "%5d %7s %5d %7.3fm %6.3f/s %8.3f/m %8.3f/m %5.2f/s %7s  (%.2f, %.2f) -> (%.2f, %.2f)\n",
        r.id, kindName(r), r.tag.id, r.path.length(), r.limits.s_max, kmin, kmax, r.start_speed,
        r.loop ? "yes" : "no", r.start().x(), r.start().y(), r.goal().x(), r.goal().y());
  }
  if (const int refused = printCoordination(s); refused > 0) {
    std::cerr << "error: " << s.source << ": " << refused
              << " pair(s) of robots cannot pass each other (see above)\n";
    return 1;
  }
  return 0;
}
