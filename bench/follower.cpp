// bench_follower [SCENARIO.yaml] [--loop-steps N]
// Times the trajectory follower's control tick (TrajectoryFollower::update) as the node
// runs it: a tick on every pose (30 Hz, like the camera localiser) and on the 50 Hz timer
// between them (skipped within half a period of the last tick). Each robot of the scenario
// (default config/scenarios/five_robots.yaml) and of a generated five-robot loop scenario
// follows the plans of an offline planner run (runOffline: at step k the plan is the
// executed motion from k on, H steps, at rest after the end) on a simulated robot with the
// noise of config/sim.yaml and a 3 % speed bias. Prints, per robot, compute per tick
// (median, p99, max; pose ticks and timer ticks) and the tracking RMS (reference vs truth).
// Built with the project, never run as a test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../src/tools/cli.h"
#include "mvpc_testbed/control/trajectory_follower.h"
#include "mvpc_testbed/eval/statistics.h"
#include "mvpc_testbed/planner/offline_run.h"
#include "mvpc_testbed/scenario/scenario_generator.h"
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "mvpc_testbed/sim/fleet_simulator.h"

using namespace mvpc;
using Clock = std::chrono::steady_clock;
using mvpc::eval::percentile;

namespace {

constexpr double kPoseRate = 30.0;   // Hz
constexpr double kSpeedBias = 1.03;  // true / believed wheel speed

struct RobotResult {
  std::string label;
  std::vector<double> pose_us, timer_us;  // compute per tick
  double rms_mm = -1.0;                   // -1: not measured
  double seconds = 0.0;                   // simulated
};

// The plan in force from step k: the executed motion (u, s) from k on, H steps, at rest
// after the run's last instant.
plan::RobotPlan planAt(const scenario::Robot& robot, const std::vector<double>& u,
                       const std::vector<double>& s, long k, int horizon, double dt) {
  plan::RobotPlan plan;
  plan.robot_id = robot.id;
  plan.step = k;
  plan.dt = dt;
  plan.start_u = u[k];
  plan.start_s = s[k];
  for (int j = 1; j <= horizon; ++j) {
    const std::size_t i = static_cast<std::size_t>(k + j);
    plan.speeds.push_back(i < s.size() ? s[i] : 0.0);
  }
  plan.links.assign(horizon, {});
  plan::integrate(robot.path, &plan);
  return plan;
}

RobotResult runRobot(const scenario::Scenario& sc, const planner::OfflineRun& run,
                     std::size_t index, const std::string& name) {
  const scenario::Robot& robot = sc.robot(run.robot_ids[index]);
  const std::vector<double>& u = run.u[index];
  const std::vector<double>& s = run.s[index];
  const double dt = sc.planner.dt;
  const int horizon = sc.planner.horizon;
  const control::FollowerSettings settings = control::followerSettingsFor(robot.limits);
  control::TrajectoryFollower follower(robot, settings);

  sim::NoiseSettings noise;
  noise.position_noise = 0.002;
  noise.heading_noise = 0.005;
  sim::FleetSimulator sim(500.0, sim::DriveSettings(), noise, 1);
  const Eigen::Vector2d start = robot.path.position(u.front());
  sim.addRobot(robot.id, {start.x(), start.y(), robot.path.heading(u.front())}, kSpeedBias);

  RobotResult result;
  result.label = name + " robot " + std::to_string(robot.id) + (robot.loop ? " (loop)" : "");
  const double end = (static_cast<double>(u.size()) - 1.0) * dt + 2.0;
  const double timer_period = 1.0 / settings.rate, pose_period = 1.0 / kPoseRate;
  double t = 0.0, simulated = 0.0, next_pose = 0.0, next_timer = 0.0, last_tick = -1.0;
  double sum_sq = 0.0;
  long next_step = 0, samples = 0;
  std::string error;
  while (t <= end) {
    // Plans arrive before they take effect, as from the planner node.
    while (next_step < static_cast<long>(u.size()) && next_step * dt <= t + 0.5 * dt) {
      if (!follower.addPlan({planAt(robot, u, s, next_step, horizon, dt), next_step * dt}, &error))
        throw std::runtime_error(result.label + ": " + error);
      ++next_step;
    }
    const bool pose_tick = next_pose <= next_timer;
    t = pose_tick ? next_pose : next_timer;
    sim.advance(t - simulated);
    simulated = t;
    if (pose_tick) {
      next_pose += pose_period;
    } else {
      next_timer += timer_period;
      if (last_tick >= 0.0 && t - last_tick < 0.5 * timer_period) continue;  // as the node
    }
    const Clock::time_point begin = Clock::now();
    if (pose_tick) follower.setPose(sim.pose(robot.id), t);
    const control::FollowerOutput out = follower.update(t);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - begin).count();
    (pose_tick ? result.pose_us : result.timer_us).push_back(us);
    last_tick = t;
    sim.setCommand(robot.id, out.v, out.w);
    if (out.status == control::FollowerStatus::kTracking && out.has_reference) {
      const path::PlanarPose truth = sim.pose(robot.id);
      sum_sq += std::pow(out.reference.x - truth.x, 2) + std::pow(out.reference.y - truth.y, 2);
      ++samples;
    }
  }
  if (samples > 0) result.rms_mm = 1e3 * std::sqrt(sum_sq / samples);
  result.seconds = end;
  return result;
}

void printRow(const RobotResult& r) {
  std::vector<double> all = r.pose_us;
  all.insert(all.end(), r.timer_us.begin(), r.timer_us.end());
  char rms[32] = "-";
  if (r.rms_mm >= 0.0) std::snprintf(rms, sizeof rms, "%.2f", r.rms_mm);
  std::printf("%-32s %7zu %8.2f %8.2f %8.2f %9.2f %9.2f %8s\n", r.label.c_str(), all.size(),
              percentile(all, 0.5), percentile(all, 0.99), percentile(all, 1.0),
              percentile(r.pose_us, 0.5), percentile(r.timer_us, 0.5), rms);
}

void usage(std::ostream& out) {
  out << "usage: bench_follower [SCENARIO.yaml] [--loop-steps N]\n"
         "Times the follower's control tick on every robot of the scenario (default\n"
         "config/scenarios/five_robots.yaml) and of a generated five-robot loop scenario run\n"
         "for N steps (default 60; 0: none).\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = "config/scenarios/five_robots.yaml";
  long loop_steps = 60;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    }
    if (arg == "--loop-steps" && i + 1 < argc) {
      if (!tools::parseLong(argv[++i], &loop_steps) || loop_steps < 0) {
        usage(std::cerr);
        return 1;
      }
    } else if (!arg.empty() && arg[0] != '-') {
      file = arg;
    } else {
      usage(std::cerr);
      return 1;
    }
  }
  try {
    std::vector<std::pair<scenario::Scenario, long>> cases;
    cases.emplace_back(scenario::loadScenario(file), 400);
    if (loop_steps > 0) {
      scenario::GeneratorSettings loops;
      loops.loop = true;
      cases.emplace_back(
          scenario::parseScenario(scenario::generateScenarioYaml(loops), "generated loops"),
          loop_steps);
    }
    std::printf(
        "compute per control tick (TrajectoryFollower::update), us; poses at %.0f Hz, "
        "timer at 50 Hz between them; sim noise 2 mm/sqrt(s), speed bias %.2f\n\n",
        kPoseRate, kSpeedBias);
    std::printf("%-32s %7s %8s %8s %8s %9s %9s %8s\n", "robot", "ticks", "median", "p99", "max",
                "pose_med", "timer_med", "rms_mm");
    std::vector<double> pose_all, timer_all;
    for (const auto& [sc, max_steps] : cases) {
      const planner::OfflineRun run = planner::runOffline(sc, planner::PlannerOptions(), max_steps);
      for (std::size_t i = 0; i < run.robot_ids.size(); ++i) {
        const RobotResult r = runRobot(sc, run, i, sc.name);
        printRow(r);
        pose_all.insert(pose_all.end(), r.pose_us.begin(), r.pose_us.end());
        timer_all.insert(timer_all.end(), r.timer_us.begin(), r.timer_us.end());
      }
    }
    RobotResult total;
    total.label = "all";
    total.pose_us = pose_all;
    total.timer_us = timer_all;
    printRow(total);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
