// Robots on parallel straight lanes, for tests of the planner's parts and of its round whose
// expected values are worked out by hand (test_planner_parts, test_planner_round).
#pragma once

#include <map>
#include <vector>

#include "mvpc_testbed/plan/robot_plan.h"
#include "mvpc_testbed/planner/constraint_set.h"
#include "mvpc_testbed/planner/plan_request.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::planner::test {

inline scenario::Robot lane(int id, double x0, double y, double x1) {
  scenario::Robot r;
  r.id = id;
  r.limits.s_max = 0.3;
  r.limits.a_min = -0.1;
  r.limits.a_max = 0.1;
  r.path = path::SplinePath({{x0, y}, {x1, y}}, false);
  return r;
}

// Robot 1 on y = 1 from x = .5 (5 m), at rest at its start; H = 4, dt 1, eta_d 1.5,
// n_conn 1, d_safe .3. Others, each at rest at its own start: 2 on y = 2 (1 m away), 4 on
// y = .1 (.9 m), 3 on y = 3 (2 m), 5 on robot 1's line at x = 1 (.5 m ahead).
// Robot 1 flat out from rest: u(k) - u(0) <= .05, .2, .45, .75 (the reach). The resting
// plans are plan::restingPlan's, labelled kAtGoal: they hold still (holdsStill).
struct Lanes {
  scenario::PlannerSettings settings;
  std::map<int, scenario::Robot> robots;
  std::map<int, RobotPlan> plans;
  PlanRequest rq;

  explicit Lanes(const std::vector<int>& others) {
    settings.dt = 1.0;
    settings.horizon = 4;
    settings.d_safe = 0.3;
    settings.eta_d = 1.5;
    settings.n_conn = 1;
    settings.safety_subsamples = 1;
    robots.emplace(1, lane(1, 0.5, 1.0, 5.5));
    robots.emplace(2, lane(2, 0.5, 2.0, 5.5));
    robots.emplace(3, lane(3, 0.5, 3.0, 5.5));
    robots.emplace(4, lane(4, 0.5, 0.1, 5.5));
    robots.emplace(5, lane(5, 1.0, 1.0, 5.5));
    for (const auto& [id, r] : robots)
      plans.emplace(id, plan::restingPlan(r.path, id, 0, 1.0, 4, 0.0, 0.0, r.limits.a_min));
    rq.robot = &robots.at(1);
    rq.settings = &settings;
    for (int id : others) {
      Neighbour nb;
      nb.robot = &robots.at(id);
      nb.plan = &plans.at(id);
      nb.counts_on_me.assign(4, 0);
      rq.others.push_back(nb);
    }
  }
};

constexpr double kInf = kInfinity;

}  // namespace mvpc::planner::test
