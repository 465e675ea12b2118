// A suite instance's full reference (eval/reference.h): the upper bound from audited runs of
// the sequential planner, then the MILP's certified lower bound over as many steps as the
// best of them took, and the MILP's incumbent audited as one more candidate plan. Links the
// planner: only planning processes use it (suite_reference, test_planner_reference).
#pragma once

#include <string>

#include "mvpc_testbed/eval/reference.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

struct ReferenceRunSettings {
  ReferenceSettings lower;
  // Runs beside the scenario's own decision order, each with a random order (seeds 1, 2,
  // ...): the best audited completion is the upper bound.
  int random_orders = 2;
};

// The reference of `scenario` (open paths only), named `name`. Every run is deterministic
// (PlannerOptions::deterministic), at most 4 x the solo bound + 50 steps, and counts only
// when it completes with 0 violations of any kind (eval::audit), as does the incumbent. With
// no such run the MILP runs over that many steps.
StoredReference computeReference(const scenario::Scenario& scenario, const std::string& name,
                                 const ReferenceRunSettings& settings = ReferenceRunSettings());

}  // namespace mvpc::eval
