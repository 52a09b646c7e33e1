// Fuzz target: the results reader behind `gate` and `merge`: parse, validate,
// then gate the file against itself, merge it, and print its leaderboard.
#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/report.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mubench;
  try {
    const auto j = ParseJson(fuzz::Text(data, size), "fuzz.json");
    ValidateResults(j, "fuzz.json", true);
    (void)Gate(j, j);
    (void)LeaderboardMarkdown(j);
    (void)MergeResults({j});
  } catch (const InputError&) {
  }
  return 0;
}
