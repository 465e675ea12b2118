// JSON of the reports (nlohmann's, Debian's nlohmann-json3-dev): rmse_report's summary.json
// and plan_scenario --json. One convention for numbers in every file the tools write:
// JSON never holds inf or nan. A number that is not known or not finite is written as
// null, with "<key>_reason" beside it saying why, e.g.
//   "arrival": null, "arrival_reason": "not seen at rest at its goal"
// A reader tells a missing figure by the null; the reason is for people.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mvpc_testbed/eval/run_report.h"
#include "mvpc_testbed/scenario/scenario.h"

namespace mvpc::eval {

// Keys stay in the order they are written.
using Json = nlohmann::ordered_json;

// (*object)[key] = value when it is given and finite; else null and
// (*object)[key + "_reason"] = why_missing.
void putNumber(Json* object, const std::string& key, std::optional<double> value,
               const std::string& why_missing = "not a finite number");

// What a run report was made from, beside the scenario and the report itself.
struct ReportSource {
  std::vector<std::string> bags;   // the recording's parts, as given
  std::string actual;              // pose | ground_truth
  double epoch = 0.0;              // s, the bag's clock: t0
  double first = 0.0, last = 0.0;  // s after the epoch: the actual poses reported on
};

// summary.json of rmse_report: the run, each robot's kind (real or virtual) and figures (distances
// in m, times in s after the epoch, headings in degrees) and its path every 2 cm for the plots, the
// constraint audit and the warnings.
Json runReportJson(const scenario::Scenario& scenario, const RunReport& report,
                   const ReportSource& source);

}  // namespace mvpc::eval
