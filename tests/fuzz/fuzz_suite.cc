// Fuzz target: the suite parser (YAML), every key's checks included.
#include "benchmarks/harness/suite.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    (void)mubench::ParseSuite(mubench::fuzz::Text(data, size), "fuzz.yaml");
  } catch (const mubench::InputError&) {
  }
  return 0;
}
