// libFuzzer: the first byte picks a localisation loader (intrinsics, extrinsics, arena
// tags, camera list, localiser settings; scripts/testbed's seeds use the same numbering),
// the rest is the file. CalibrationError, every one of these loaders' refusal, is the only
// exception allowed; anything else escapes and is reported as a crash.
#include "mvpc_testbed/localisation/calibration.h"
#include "mvpc_testbed/localisation/localiser_config.h"
#include "scratch_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace loc = mvpc::localisation;
  static const mvpc::fuzz::ScratchFile file(".yaml");
  if (size == 0) return 0;
  const std::string& path = file.write(data + 1, size - 1);
  try {
    switch (data[0] % 5) {
      case 0:
        loc::loadIntrinsics(path);
        break;
      case 1:
        loc::loadExtrinsics(path);
        break;
      case 2:
        loc::loadArenaTags(path);
        break;
      case 3:
        loc::loadCameraList(path);
        break;
      case 4:
        loc::loadLocaliserConfig(path);
        break;
    }
  } catch (const loc::CalibrationError&) {
  }
  return 0;
}
