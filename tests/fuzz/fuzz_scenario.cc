// Fuzz target: scenario files (YAML) as `mubench simulate --scenario FILE.yaml`
// reads them; the simulation itself is not run.
#include "core/error.h"
#include "datasets/scenario_file.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = mubench::fuzz::WriteScratch("s.yaml", mubench::fuzz::Text(data, size));
  try {
    (void)mubench::LoadSimulationFile(path);
  } catch (const mubench::InputError&) {
  }
  return 0;
}
