// libFuzzer: the input as a scenario file through loadScenario. ScenarioError is the
// refusal the loader promises; any other exception escapes and is reported as a crash.
#include "mvpc_testbed/scenario/scenario_loader.h"
#include "scratch_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const mvpc::fuzz::ScratchFile file(".yaml");
  try {
    mvpc::scenario::loadScenario(file.write(data, size));
  } catch (const mvpc::scenario::ScenarioError&) {
  }
  return 0;
}
