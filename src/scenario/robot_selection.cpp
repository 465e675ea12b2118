#include "mvpc_testbed/scenario/robot_selection.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "mvpc_testbed/check/check.h"

namespace mvpc::scenario {

std::optional<RobotSelection> robotSelectionNamed(const std::string& name) {
  if (name == "all") return RobotSelection{RobotSelection::Kind::kAll, {}};
  if (name == "real") return RobotSelection{RobotSelection::Kind::kReal, {}};
  if (name == "virtual") return RobotSelection{RobotSelection::Kind::kVirtual, {}};
  return std::nullopt;
}

std::string describe(const RobotSelection& selection) {
  switch (selection.kind) {
    case RobotSelection::Kind::kAll:
      return "all";
    case RobotSelection::Kind::kReal:
      return "real";
    case RobotSelection::Kind::kVirtual:
      return "virtual";
    case RobotSelection::Kind::kIds:
      break;
  }
  std::string list;
  for (int id : selection.ids) list += (list.empty() ? "" : ", ") + std::to_string(id);
  return "[" + list + "]";
}

std::vector<int> selectRobots(const Scenario& scenario, const RobotSelection& selection) {
  std::set<int> listed;
  for (int id : selection.ids) {
    if (!scenario.hasRobot(id))
      throw std::invalid_argument("robot " + std::to_string(id) + " is not in scenario " +
                                  scenario.source);
    if (!listed.insert(id).second)
      throw std::invalid_argument("robot " + std::to_string(id) + " is listed twice");
  }
  std::vector<int> ids;
  for (const Robot& robot : scenario.robots) {
    const bool selected = selection.kind == RobotSelection::Kind::kAll ||
                          (selection.kind == RobotSelection::Kind::kReal && !robot.is_virtual) ||
                          (selection.kind == RobotSelection::Kind::kVirtual && robot.is_virtual) ||
                          (selection.kind == RobotSelection::Kind::kIds && listed.count(robot.id));
    if (selected) ids.push_back(robot.id);
  }
  if (ids.empty())
    throw std::invalid_argument(
        "selects no robot of scenario " + scenario.source +
        (selection.kind == RobotSelection::Kind::kVirtual ? " (no robot is marked virtual: true)"
         : selection.kind == RobotSelection::Kind::kReal  ? " (every robot is marked virtual: true)"
                                                          : ""));
  return ids;
}

Scenario onlyRobots(const Scenario& scenario, const std::vector<int>& ids) {
  for (int id : ids) MVPC_CHECK(scenario.hasRobot(id));
  Scenario part = scenario;
  part.robots.erase(std::remove_if(part.robots.begin(), part.robots.end(),
                                   [&ids](const Robot& r) {
                                     return std::find(ids.begin(), ids.end(), r.id) == ids.end();
                                   }),
                    part.robots.end());
  return part;
}

}  // namespace mvpc::scenario
