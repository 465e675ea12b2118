// Which of a scenario's robots a node handles when it handles part of the fleet: in a mixed
// run (launch/mixed.launch) one sim_node simulates the virtual robots, and the localiser
// looks only for the real robots' tags (their `~robots` parameter, README "Mixed runs").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::scenario {

struct RobotSelection {
  enum class Kind {
    kAll,      // every robot
    kReal,     // the robots not marked `virtual`
    kVirtual,  // the robots marked `virtual: true`
    kIds,      // the robots listed in `ids`
  };
  Kind kind = Kind::kAll;
  std::vector<int> ids;  // kIds: robot ids
};

// "all", "real" or "virtual"; nullopt for any other name.
std::optional<RobotSelection> robotSelectionNamed(const std::string& name);
// How messages name it: "all", "real", "virtual" or "[1, 2]".
std::string describe(const RobotSelection& selection);

// The selected robots' ids, in the order the scenario lists them. Throws
// std::invalid_argument when it names an id the scenario does not have, an id twice, or
// selects no robot (a scenario without virtual robots, say), saying which.
std::vector<int> selectRobots(const Scenario& scenario, const RobotSelection& selection);

// The scenario with only the robots `ids` (in its order; each must be one of its robots),
// for a node that handles part of the fleet. Everything else — arena, limits, the planner
// settings, the decision order naming every robot — stays the whole fleet's: no planner
// reads it.
Scenario onlyRobots(const Scenario& scenario, const std::vector<int>& ids);

}  // namespace mvpc::scenario
