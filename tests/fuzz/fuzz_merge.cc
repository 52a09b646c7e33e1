// Fuzz target: `mubench merge` of two shards. The input's first two lines are
// the shards' provenance.shard fields (any text), the rest a results file
// both shards are made from: the shard parsing, the checks between shards and
// the merge itself.
#include "benchmarks/harness/report.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mubench;
  const std::string text = fuzz::Text(data, size);
  const auto a = text.find('\n');
  const auto b = a == std::string::npos ? a : text.find('\n', a + 1);
  if (b == std::string::npos) return 0;
  try {
    auto j = ParseJson(text.substr(b + 1), "fuzz.json");
    ValidateResults(j, "fuzz.json", true);
    auto k = j;
    if (!j.contains("provenance") || !j["provenance"].is_object()) return 0;
    j["provenance"]["shard"] = text.substr(0, a);
    k["provenance"]["shard"] = text.substr(a + 1, b - a - 1);
    (void)MergeResults({j, k});
  } catch (const InputError&) {
  }
  return 0;
}
