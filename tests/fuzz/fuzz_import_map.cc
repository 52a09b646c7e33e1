// Fuzz target: import maps (YAML) as `mubench import --map FILE.yaml LOG`
// reads them, then the import of a small fixed log (tests/data/import's
// CarMaker export, cut to its first rows) through the parsed map: column
// entries, expressions, time, resampling and vehicle keys.
#include "core/error.h"
#include "datasets/import_map.h"
#include "datasets/log_import.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

// The log: the CarMaker export's columns over 40 rows at 100 Hz.
const std::string& LogPath() {
  static const std::string path = [] {
    std::string csv =
        "Time,Car.ax,Car.ay,Car.YawRate,Vhcl.Steer.Ang,Car.vx,Car.vy,Car.CFL.Tire.FrcC.y,Car.CFL.Tire.FrcC.z,Car.SlipAngleFL\n"
        "s,m/s^2,m/s^2,rad/s,rad,m/s,m/s,N,N,rad\n";
    for (int i = 0; i < 40; ++i)
      csv += std::to_string(10.0 + i * 0.01) + ",0.1," + std::to_string(0.05 * i) + "," + std::to_string(0.002 * i) + "," +
             std::to_string(0.001 * i) + ",16.7,0.0," + std::to_string(-20.0 * i) + ",3950," + std::to_string(0.0005 * i) + "\n";
    return mubench::fuzz::WriteScratch("log.csv", csv);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mubench;
  try {
    const ImportMap map = ParseImportMap(fuzz::Text(data, size), "fuzz.yaml");
    ImportOptions o;
    o.vehicle_preset = "midsize";
    (void)ImportLog(map, LogPath(), o);
  } catch (const InputError&) {
  }
  return 0;
}
