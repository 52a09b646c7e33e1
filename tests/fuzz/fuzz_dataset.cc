// Fuzz target: the dataset reader (dataset-format.md). The input is the
// metadata JSON, a line "%%", then the CSV; without the separator it is the
// CSV with a fixed valid metadata file.
#include "core/dataset_io.h"
#include "core/error.h"
#include "tests/fuzz/fuzz_common.h"

namespace {
const char* kMeta = R"({"format": "mubench-dataset/1", "name": "f", "vehicle": {"mass_kg": 1500, "cg_to_front_axle_m": 1.1,
"cg_to_rear_axle_m": 1.5, "track_front_m": 1.5, "track_rear_m": 1.5, "cg_height_m": 0.55,
"cornering_stiffness_front_n_per_rad": 60000, "cornering_stiffness_rear_n_per_rad": 55000}})";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mubench;
  const std::string in = fuzz::Text(data, size);
  const auto sep = in.find("\n%%\n");
  const std::string json = sep == std::string::npos ? kMeta : in.substr(0, sep);
  const std::string csv = sep == std::string::npos ? in : in.substr(sep + 4);
  fuzz::WriteScratch("d.json", json);
  const std::string stem = fuzz::WriteScratch("d.csv", csv);
  try {
    std::vector<std::string> warnings;
    (void)ReadDataset(stem.substr(0, stem.size() - 4), &warnings);
  } catch (const InputError&) {
  }
  return 0;
}
