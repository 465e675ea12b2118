#include "mvpc_testbed/planner/offline_run.h"

#include <algorithm>

namespace mvpc::planner {

OfflineRun runOffline(
    const scenario::Scenario& sc, const PlannerOptions& options, long max_steps,
    const std::function<void(const RoundReport&, const RoundPlanner&)>& on_round) {
  const std::unique_ptr<RoundPlanner> round = makeRoundPlanner(sc, options);
  RoundPlanner& planner = *round;
  OfflineRun run;
  std::map<int, RobotState> state;
  for (const scenario::Robot& r : sc.robots) {
    state[r.id] = {0.0, r.start_speed};
    run.robot_ids.push_back(r.id);
  }
  run.u.resize(sc.robots.size());
  run.s.resize(sc.robots.size());
  const auto record = [&]() {
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      run.u[i].push_back(state[sc.robots[i].id].u);
      run.s[i].push_back(state[sc.robots[i].id].s);
    }
  };
  record();
  for (long step = 0; step < max_steps; ++step) {
    const bool all_home = std::all_of(sc.robots.begin(), sc.robots.end(), [&](const auto& r) {
      return planner.atGoal(r.id, state[r.id]);
    });
    if (all_home) {
      run.finished = true;
      break;
    }
    const RoundReport report = planner.plan(step, state);
    run.rounds.push_back(report);
    for (const scenario::Robot& r : sc.robots) {
      const RobotPlan& plan = planner.plan(r.id);
      OfflineStep row;
      row.step = step;
      row.time = step * sc.planner.dt;
      row.robot = r.id;
      row.u = state[r.id].u;
      row.s = state[r.id].s;
      row.position = r.path.position(row.u);
      row.fallback = plan.fallback;
      row.solve_path = plan.solve_path;
      row.stats = planner.solveStats(r.id);
      run.rows.push_back(row);
      // Execute the first planned step exactly, also into the goal: snapping (u, s) to
      // (U, 0) there would brake harder than a_min, and then run on past U.
      state[r.id] = {plan.arc_lengths.front(), plan.speeds.front()};
    }
    record();
    run.steps = step + 1;
    if (on_round) on_round(report, planner);
    if (planner.deadlocked(state)) {
      run.unsolvable = true;
      run.deadlock = planner.stuckRobots();
      break;
    }
  }
  if (!run.finished) {
    run.finished = std::all_of(sc.robots.begin(), sc.robots.end(),
                               [&](const auto& r) { return planner.atGoal(r.id, state[r.id]); });
  }
  return run;
}

}  // namespace mvpc::planner
