// Reads a scenario YAML file into plain structs and validates it: every scenario that
// cannot work is refused with one ScenarioError naming the file, the field and what is
// wrong. File format: config/scenarios/five_robots.yaml is the commented reference.
#pragma once

#include <string>

#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::scenario {

// Throws ScenarioError (unreadable file, bad YAML, missing/mistyped/unknown fields, or
// a scenario that cannot work). Non-fatal findings land in Scenario::warnings.
Scenario loadScenario(const std::string& file_path);

// The same from text already in memory; `source` names it in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& source);

}  // namespace mvpc::scenario
