// mubench import: each shipped map on a log in its layout, read back with the
// dataset reader; resampling through a map; every rejection naming its line.
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/dataset_io.h"
#include "core/error.h"
#include "datasets/import_map.h"
#include "datasets/log_import.h"
#include "datasets/vehicle_presets.h"
#include "core/friction_range.h"
#include "tests/test_util.h"

namespace mubench {
namespace {

using testing::TempDir;
using testing::WriteText;

const std::string kData = MUBENCH_TEST_DATA;

ImportMap Shipped(const std::string& name, const std::vector<std::pair<std::string, double>>& constants = {}) {
  std::string path;
  const std::string text = LoadImportMapText(name, &path);
  EXPECT_EQ(path, "maps/" + name + ".yaml");
  return ParseImportMap(text, path, constants);
}

// Imports, writes, and reads back through the dataset reader (its every check).
Dataset RoundTrip(const TempDir& dir, const ImportMap& map, const std::string& csv, const ImportOptions& opt,
                  std::vector<std::string>* warnings = nullptr) {
  const Dataset ds = ImportLog(map, csv, opt, warnings);
  WriteDataset(ds, dir / "out");
  return ReadDataset(dir / "out");
}

std::string ImportError(const ImportMap& map, const std::string& csv, ImportOptions opt = {}) {
  if (opt.vehicle_preset.empty()) opt.vehicle_preset = "midsize";
  try {
    ImportLog(map, csv, opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LogImport, EveryShippedMapParses) {
  const auto names = ShippedMapNames();
  ASSERT_GE(names.size(), 2u);
  for (const auto& n : names) {
    const ImportMap m = Shipped(n);
    EXPECT_EQ(m.name, n);
    EXPECT_FALSE(m.description.empty()) << n;
  }
  std::string path;
  try {
    LoadImportMapText("carmakr", &path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown map 'carmakr'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("carmaker, logger"), std::string::npos) << e.what();
  }
  // A file by path, as well as by name.
  TempDir dir;
  WriteText(dir / "m.yaml", FindShippedMap("logger"));
  EXPECT_EQ(LoadImportMapText(dir / "m.yaml", &path), FindShippedMap("logger"));
  EXPECT_EQ(path, dir / "m.yaml");
}

TEST(LogImport, CarMakerExport) {
  TempDir dir;
  ImportOptions opt;
  opt.vehicle_preset = "midsize";
  opt.vehicle_sets = {{"mass_kg", 1720.0}};
  opt.name = "cm";
  std::vector<std::string> warnings;
  const Dataset ds = RoundTrip(dir, Shipped("carmaker"), kData + "/import/carmaker.csv", opt, &warnings);
  ASSERT_EQ(ds.rows(), 6u);  // the units row is not a sample
  const auto& t = ds.Get("t");
  EXPECT_DOUBLE_EQ(t[0], 0.0);  // shifted to start at 0
  EXPECT_NEAR(t[3], 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(ds.Get("ay")[3], 3.6);
  EXPECT_DOUBLE_EQ(ds.Get("ax")[4], -0.05);
  EXPECT_DOUBLE_EQ(ds.Get("yaw_rate")[2], 0.144);
  EXPECT_DOUBLE_EQ(ds.Get("steer")[2], 1.6 / 16.0);  // steering-wheel angle / steering_ratio
  EXPECT_DOUBLE_EQ(ds.Get("vx")[1], 16.667);         // Car.vx, the first alternative
  EXPECT_DOUBLE_EQ(ds.Get("roll_rate")[1], 0.01);
  EXPECT_DOUBLE_EQ(ds.Get("omega_fr")[3], 53.94);
  // Tire frame C is ISO-like: a left turn loads the right tires, pushes left, slips negative.
  EXPECT_DOUBLE_EQ(ds.Get("fy_fl")[3], 2600.0);
  EXPECT_DOUBLE_EQ(ds.Get("fz_fl")[3], 3500.0);
  EXPECT_DOUBLE_EQ(ds.Get("fz_fr")[3], 4400.0);
  EXPECT_DOUBLE_EQ(ds.Get("alpha_fl")[3], -0.045);
  EXPECT_DOUBLE_EQ(ds.Get("fx_fl")[0], 120.0);
  EXPECT_DOUBLE_EQ(ds.Get("true_vy")[2], -0.02);
  EXPECT_DOUBLE_EQ(ds.Get("true_roll")[1], -0.001);
  // Not in this export: left out with one warning naming them.
  EXPECT_DOUBLE_EQ(ds.Get("fy_rl")[3], 2080.0);
  EXPECT_DOUBLE_EQ(ds.Get("fz_rr")[3], 3800.0);
  EXPECT_DOUBLE_EQ(ds.Get("alpha_rr")[3], -0.0336);
  EXPECT_FALSE(ds.Has("fx_fr"));
  EXPECT_FALSE(ds.Has("kappa_fl"));
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("optional columns left out"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("kappa_fl (Car.LongSlipFL)"), std::string::npos) << warnings[0];
  // Metadata: the vehicle from the preset and the override, provenance of every column.
  EXPECT_EQ(ds.meta.name, "cm");
  EXPECT_DOUBLE_EQ(ds.meta.vehicle.mass_kg, 1720.0);
  ASSERT_TRUE(ds.meta.sample_rate_hz.has_value());
  EXPECT_NEAR(*ds.meta.sample_rate_hz, 100.0, 1e-6);
  EXPECT_EQ(ds.meta.source["import"]["columns"]["steer"], "Vhcl.Steer.Ang / steering_ratio");
  EXPECT_EQ(ds.meta.source["import"]["log_rows"], 6);
  EXPECT_EQ(ds.meta.source["import"]["log_units"]["Car.ay"], "m/s^2");  // the units row, kept as provenance
  // The steering ratio is a constant the command line may set.
  const Dataset ds2 = ImportLog(Shipped("carmaker", {{"steering_ratio", 20.0}}), kData + "/import/carmaker.csv", opt);
  EXPECT_DOUBLE_EQ(ds2.Get("steer")[2], 1.6 / 20.0);
}

TEST(LogImport, LoggerExportConvertsUnitsAndSigns) {
  TempDir dir;
  ImportOptions opt;
  opt.vehicle_preset = "compact_fwd";
  const Dataset ds = RoundTrip(dir, Shipped("logger"), kData + "/import/logger.csv", opt);
  ASSERT_EQ(ds.rows(), 5u);
  const double g = 9.80665, deg = std::numbers::pi / 180.0;
  EXPECT_DOUBLE_EQ(ds.Get("t")[4], 0.08);
  EXPECT_NEAR(ds.Get("vx")[0], 20.0, 1e-12);                   // 72 km/h
  EXPECT_NEAR(ds.Get("ax")[1], 0.01 * g, 1e-12);
  EXPECT_NEAR(ds.Get("ay")[3], 0.40 * g, 1e-12);               // SAE -0.40 g (right positive) -> ISO left positive
  EXPECT_NEAR(ds.Get("yaw_rate")[3], 8.0 * deg, 1e-12);        // SAE -8 deg/s -> +0.1396 rad/s
  EXPECT_NEAR(ds.Get("steer")[3], 120.0 * deg / 15.0, 1e-12);  // SAE -120 deg at the wheel / ratio 15
  EXPECT_NEAR(ds.Get("omega_fl")[2], 71.8 / 3.6 / 0.31, 1e-9);
  // Turning left: ay, yaw rate and steer all positive together.
  EXPECT_GT(ds.Get("ay")[2], 0.0);
  EXPECT_GT(ds.Get("yaw_rate")[2], 0.0);
  EXPECT_GT(ds.Get("steer")[2], 0.0);
  EXPECT_DOUBLE_EQ(ds.meta.vehicle.mass_kg, GetVehiclePreset("compact_fwd", "test").vehicle.mass_kg);
  EXPECT_TRUE(ds.meta.vehicle.defaulted_keys.empty());
}

// A user map: fixed-rate time, resampling, segments, expressions with constants.
constexpr const char* kUserMap = R"(name: rig
description: test rig
csv: {delimiter: ",", units_row: false}
time: {rate_hz: 1000}
resample: {rate_hz: 100}
constants: {two: 2}
columns:
  ax: a
  ay: tone
  yaw_rate: {expr: ramp, scale: 0.5}
  steer: {expr: -ramp / two}
  vx: {expr: 10 + ramp * 0}
vehicle: {mass_kg: 1400, cg_to_front_axle_m: 1.0, cg_to_rear_axle_m: 1.6, track_front_m: 1.5, track_rear_m: 1.5,
          cg_height_m: 0.5, cornering_stiffness_front_n_per_rad: 50000, cornering_stiffness_rear_n_per_rad: 50000}
segments: [{start_s: 0, end_s: 1, road: dry, mu: 0.9}, {start_s: 1, road: ice, mu: 0.05}]
)";

std::string RigLog(std::size_t rows, double tone_hz) {
  std::string s = "a,tone,ramp\n";
  for (std::size_t i = 0; i < rows; ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    s += fmt::format("{},{},{}\n", 0.25, std::sin(2.0 * std::numbers::pi * tone_hz * t), 3.0 * t - 1.0);
  }
  return s;
}

TEST(LogImport, ResamplesThroughTheMap) {
  TempDir dir;
  WriteText(dir / "rig.csv", RigLog(2001, 80.0));  // 2 s at 1 kHz, a tone above the new Nyquist (50 Hz)
  const ImportMap map = ParseImportMap(kUserMap, "rig.yaml");
  const Dataset ds = RoundTrip(dir, map, dir / "rig.csv", {});
  ASSERT_EQ(ds.rows(), 201u);  // 0 .. 2 s at 100 Hz: never shorter than the log
  const auto& t = ds.Get("t");
  EXPECT_NEAR(t.back(), 2.0, 1e-12);
  for (std::size_t k = 0; k < ds.rows(); ++k) {
    ASSERT_NEAR(t[k], k / 100.0, 1e-12);
    ASSERT_NEAR(ds.Get("yaw_rate")[k], 0.5 * (3.0 * t[k] - 1.0), 1e-9);  // a ramp passes exactly
    ASSERT_NEAR(ds.Get("steer")[k], -(3.0 * t[k] - 1.0) / 2.0, 1e-9);
    ASSERT_NEAR(ds.Get("ax")[k], 0.25, 1e-12);  // DC gain 1
    ASSERT_LT(std::abs(ds.Get("ay")[k]), 1e-3);  // the 80 Hz tone is gone, not folded to 20 Hz
  }
  EXPECT_DOUBLE_EQ(*ds.meta.sample_rate_hz, 100.0);
  ASSERT_EQ(ds.meta.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(ds.meta.segments[1].end_s, 2.0);  // "to the end of the log"
  EXPECT_EQ(ds.meta.segments[1].road, "ice");
  EXPECT_DOUBLE_EQ(ds.meta.vehicle.mass_kg, 1400.0);
  EXPECT_EQ(ds.meta.source["import"]["resample"]["lowpass"], "zero-phase Kaiser-windowed sinc FIR");
  // A segment that begins after the log's end is a mistake in the map, not an empty label.
  std::string late = kUserMap;
  late.replace(late.find("start_s: 1, road: ice"), 10, "start_s: 5");
  try {
    ImportLog(ParseImportMap(late, "rig.yaml"), dir / "rig.csv", {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.yaml: key 'segments[1].start_s': 5 s is after the end of the log (2 s"), std::string::npos)
        << e.what();
  }
  // --rate replaces the map's rate.
  ImportOptions opt;
  opt.rate_hz = 50.0;
  EXPECT_EQ(ImportLog(map, dir / "rig.csv", opt).rows(), 101u);
}

TEST(LogImport, NamesAPauseThatResamplingBridges) {
  TempDir dir;
  const ImportMap map = ParseImportMap("time: tt\nresample: {rate_hz: 100}\ncolumns: {ax: a, ay: a, yaw_rate: a, steer: a, vx: a}\n", "gap.yaml");
  WriteText(dir / "gap.csv", "tt,a\n0,1\n0.01,1\n0.02,1\n0.5,1\n0.51,1\n0.52,1\n");
  ImportOptions opt;
  opt.vehicle_preset = "midsize";
  std::vector<std::string> warnings;
  const Dataset ds = ImportLog(map, dir / "gap.csv", opt, &warnings);
  EXPECT_EQ(ds.rows(), 53u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("gap.csv:5: time jumps by 0.48 s (48 x the median step) after line 4"), std::string::npos) << warnings[0];
}

struct BadLog {
  std::string csv;       ///< the log's text
  std::string expected;  ///< a part of the message
};

TEST(LogImport, RejectsBadLogsNamingTheLine) {
  TempDir dir;
  const ImportMap map = ParseImportMap(R"(time: tt
columns:
  ax: a
  ay: a / b
  yaw_rate: a
  steer: a
  vx: a
  fz_fl: {expr: b, optional: true}
)", "m.yaml");
  const std::vector<BadLog> cases = {
      {"tt,a,b\n0,1,1\n0.1,1,1\n0.1,1,1\n", "x.csv:4: time ('tt'): expected time strictly increasing (after 0.1 on line 3), found 0.1 (a duplicated time)"},
      {"tt,a,b\n0,1,1\n0.2,1,1\n0.1,1,1\n", "x.csv:4: time ('tt'): expected time strictly increasing (after 0.2 on line 3), found 0.1 (time goes back)"},
      {"tt,a,b\n0,1,1\n0.1,1\n", "x.csv:3: row has 2 cells, expected 3"},
      {"tt,a,b\n0,1,1\n0.1,1,1,4\n", "x.csv:3: row has 4 cells, expected 3"},
      {"tt,a,b\n0,1,1\n0.1,1.2.3,1\n", "x.csv:3: column 'a': expected a number, found '1.2.3'"},
      {"tt,a,b\n0,1,1\n0.1,,1\n", "x.csv:3: column 'a': expected a number, found an empty cell (csv.empty_cells: keep"},
      {"tt,a,b\n0,1,1\n0.1,1,nan\n", "x.csv:3: column 'b': expected a number, found 'nan'"},
      {"tt,a,b\n0,1,1\n\n0.1,1,1\n", "x.csv:3: empty line among the rows"},
      {"tt,a,b\n0,1,1\n0.1,1,0\n", "m.yaml:4:7: key 'columns.ay': expression 'a / b': division by zero at x.csv:3"},
      {"tt,a,b\n0,1,1\n0.1,1,-2\n", "x.csv:3: key 'columns.fz_fl' ('b'): expected a positive vertical load, found -2"},
      {"tt,a\n0,1\n", "m.yaml:4:7: key 'columns.ay': column 'b' is not in"},
      {"tt,a,a,b\n0,1,1,1\n", "x.csv:1: header: column 'a' appears twice (columns 2 and 3)"},
      {"tt,a,b\n", "x.csv:2: no data rows after the header"},
      {"", "x.csv:1: expected a header row"},
  };
  for (const auto& c : cases) {
    WriteText(dir / "x.csv", c.csv);
    std::string err = ImportError(map, dir / "x.csv");
    const std::string folder = (dir / "x.csv").substr(0, (dir / "x.csv").size() - 5);
    for (auto p = err.find(folder); p != std::string::npos; p = err.find(folder)) err.erase(p, folder.size());
    EXPECT_NE(err.find(c.expected), std::string::npos) << "log:\n" << c.csv << "error: " << err << "\nexpected: " << c.expected;
  }
  // The unknown column's message lists the log's columns.
  WriteText(dir / "x.csv", "tt,a,Car.CFL.Tire.FrcC.y\n0,1,1\n");
  EXPECT_NE(ImportError(map, dir / "x.csv").find("its columns: tt, a, Car.CFL.Tire.FrcC.y"), std::string::npos);
  // Unreferenced columns may hold anything; unreferenced repeated names are fine.
  WriteText(dir / "x.csv", "tt,a,b,note,note\n0,1,1,hello,x\n0.1,1,2,,y\n");
  EXPECT_EQ(ImportError(map, dir / "x.csv"), "");
  // A last line without a newline is a complete row; CRLF line ends are accepted.
  WriteText(dir / "x.csv", "tt,a,b\r\n0,1,1\r\n0.1,1,2");
  ImportOptions opt;
  opt.vehicle_preset = "midsize";
  EXPECT_EQ(ImportLog(map, dir / "x.csv", opt).rows(), 2u);
  // Gaps kept on request become "not available", never a made-up number.
  const ImportMap keep = ParseImportMap("csv: {empty_cells: keep}\ntime: tt\ncolumns: {ax: a, ay: a, yaw_rate: a, steer: a, vx: a}\n", "k.yaml");
  WriteText(dir / "x.csv", "tt,a\n0,1\n0.1,\n0.2,3\n");
  const Dataset ds = ImportLog(keep, dir / "x.csv", opt);
  EXPECT_TRUE(std::isnan(ds.Get("ay")[1]));
  EXPECT_DOUBLE_EQ(ds.Get("ay")[2], 3.0);
}

TEST(LogImport, RejectsWhatTheMapCannotResolve) {
  TempDir dir;
  WriteText(dir / "x.csv", "t0,k,v\n0,1,1\n0.1,1,1\n");
  // A constant that is also a column's name is ambiguous.
  const ImportMap amb = ParseImportMap("time: t0\nconstants: {k: 2}\ncolumns: {ax: k * v, ay: v, yaw_rate: v, steer: v, vx: v}\n", "a.yaml");
  EXPECT_NE(ImportError(amb, dir / "x.csv").find("a.yaml:3:15: key 'columns.ax': 'k' is both a constant of the map and a column"),
            std::string::npos)
      << ImportError(amb, dir / "x.csv");
  // No alternative computable.
  const ImportMap alt = ParseImportMap("time: t0\ncolumns: {ax: [p, q], ay: v, yaw_rate: v, steer: v, vx: v}\n", "b.yaml");
  EXPECT_NE(ImportError(alt, dir / "x.csv").find("none of its 2 alternatives can be computed: 'p' (alternative 1), 'q' (alternative 2)"),
            std::string::npos)
      << ImportError(alt, dir / "x.csv");
  // A vehicle without its required keys names the key and how to give it.
  const ImportMap noveh = ParseImportMap("time: t0\ncolumns: {ax: v, ay: v, yaw_rate: v, steer: v, vx: v}\n", "c.yaml");
  try {
    ImportLog(noveh, dir / "x.csv", {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml: key 'vehicle.mass_kg': required key is missing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--vehicle PRESET"), std::string::npos) << e.what();
  }
  // Units row demanded but absent.
  const ImportMap units = ParseImportMap("csv: {units_row: true}\ntime: t0\ncolumns: {ax: v, ay: v, yaw_rate: v, steer: v, vx: v}\n", "d.yaml");
  EXPECT_NE(ImportError(units, dir / "x.csv").find("x.csv:2: expected a row of units"), std::string::npos);
  // A first row whose unread columns hold text is data, not units.
  const ImportMap autounits = ParseImportMap("time: t0\ncolumns: {ax: v, ay: v, yaw_rate: v, steer: v, vx: v}\n", "f.yaml");
  WriteText(dir / "z.csv", "t0,v,s1,s2,s3\n0,1,ok,ok,ok\n0.1,2,ok,ok,ok\n");
  ImportOptions o;
  o.vehicle_preset = "midsize";
  EXPECT_EQ(ImportLog(autounits, dir / "z.csv", o).rows(), 2u);
  // Decimal commas need another delimiter.
  const ImportMap comma = ParseImportMap("csv: {decimal: \",\"}\ntime: t0\ncolumns: {ax: v, ay: v, yaw_rate: v, steer: v, vx: v}\n", "g.yaml");
  EXPECT_NE(ImportError(comma, dir / "z.csv").find("is the decimal mark"), std::string::npos);
  WriteText(dir / "w.csv", "t0;v\n0;1,5\n0,1;-2,25\n");
  const Dataset w = ImportLog(comma, dir / "w.csv", o);
  EXPECT_DOUBLE_EQ(w.Get("ay")[1], -2.25);
  EXPECT_DOUBLE_EQ(w.Get("t")[1], 0.1);
}

TEST(LogImport, WarnsWhenASignContradictsTheConvention) {
  TempDir dir;
  std::string csv = "time,ay,r,d,v,fy,al\n";
  for (int i = 0; i < 200; ++i) {
    const double s = std::sin(0.05 * i);
    // Consistent ISO signs except alpha, which has the force's sign.
    csv += fmt::format("{},{},{},{},20,{},{}\n", 0.01 * i, 4.0 * s, 0.2 * s, 0.05 * s, 3000.0 * s, 0.05 * s);
  }
  WriteText(dir / "s.csv", csv);
  const std::string text = "time: time\ncolumns: {ax: v * 0, ay: ay, yaw_rate: r, steer: d, vx: v, fy_fl: fy, alpha_fl: al}\n";
  ImportOptions opt;
  opt.vehicle_preset = "midsize";
  std::vector<std::string> warnings;
  ImportLog(ParseImportMap(text, "s.yaml"), dir / "s.csv", opt, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("fy_fl and alpha_fl have the same sign"), std::string::npos) << warnings[0];
  // Flipped in the map: no warning.
  warnings.clear();
  const std::string fixed = "time: time\ncolumns: {ax: v * 0, ay: ay, yaw_rate: r, steer: d, vx: v, fy_fl: fy, alpha_fl: {expr: al, flip: true}}\n";
  ImportLog(ParseImportMap(fixed, "s.yaml"), dir / "s.csv", opt, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
  // ay against yaw rate x speed.
  warnings.clear();
  const std::string bad_ay = "time: time\ncolumns: {ax: v * 0, ay: -ay, yaw_rate: r, steer: d, vx: v}\n";
  ImportLog(ParseImportMap(bad_ay, "s.yaml"), dir / "s.csv", opt, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("ay and yaw_rate x vx have opposite signs"), std::string::npos) << warnings[0];
}

}  // namespace
}  // namespace mubench

namespace mubench {
namespace {

// A signal folder: one NAME.txt per signal, one value per line (the MBDS
// export layout, maps/mbds.yaml); other files are left alone.
TEST(LogImport, SignalFolderThroughTheMbdsMap) {
  TempDir dir;
  std::filesystem::create_directories(dir / "run");
  std::string t, ax, ay, r, d, vx, vy, b;
  for (int i = 0; i < 200; ++i) {
    const double ti = 150.0 + 0.01 * i, yaw = 0.1 * std::sin(0.05 * i);
    t += fmt::format("  {:.7e}\n", ti);
    ax += "  1.0e-01\n";
    ay += fmt::format("{}\n", 20.0 * yaw);
    r += fmt::format("{}\n", yaw);
    d += fmt::format("{}\n", 0.02 * yaw);
    vx += "20.0\n";
    vy += fmt::format("{}\n", 0.1 * yaw);
    b += fmt::format("{}\n", std::atan2(0.1 * yaw, 20.0));
  }
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"t", t}, {"axCG", ax}, {"ayCG", ay}, {"yawRate", r}, {"delta", d}, {"vx", vx}, {"vy", vy}, {"beta_true", b}})
    WriteText(dir / ("run/" + name + ".txt"), text);
  WriteText(dir / "run/README.md", "not a signal\n");
  const Dataset ds = RoundTrip(dir, Shipped("mbds"), dir / "run", {});
  EXPECT_EQ(ds.rows(), 200u);
  EXPECT_DOUBLE_EQ(ds.Get("t")[0], 0.0);  // the log's 150 s start becomes 0 (docs/import.md)
  EXPECT_NEAR(ds.Get("t")[1], 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(ds.Get("vx")[10], 20.0);
  EXPECT_NEAR(ds.Get("yaw_rate")[20], 0.1 * std::sin(1.0), 1e-12);
  EXPECT_DOUBLE_EQ(ds.meta.vehicle.mass_kg, 982.0);
  EXPECT_NE(ds.meta.description.find("CG height assumed 0.35 m"), std::string::npos) << ds.meta.description;
  // A file one value short, and two values on one line: named with their line.
  WriteText(dir / "run/vy.txt", vy.substr(0, vy.rfind('\n', vy.size() - 2) + 1));
  EXPECT_NE(ImportError(Shipped("mbds"), dir / "run").find("vy.txt: 199 values, expected 200"), std::string::npos)
      << ImportError(Shipped("mbds"), dir / "run");
  WriteText(dir / "run/vy.txt", "1.0 2.0\n" + vy.substr(vy.find('\n') + 1));
  EXPECT_NE(ImportError(Shipped("mbds"), dir / "run").find("vy.txt:1: expected one value per line"), std::string::npos);
  std::filesystem::create_directories(dir / "empty");
  EXPECT_NE(ImportError(Shipped("mbds"), dir / "empty").find("needs one NAME.txt per signal"), std::string::npos);
}

// The real log in the repository imports whole (55,001 samples at 100 Hz).
TEST(LogImport, TheRealRaceCarLog) {
  const std::string folder = std::string(MUBENCH_SOURCE_DIR) + "/data/real/mbds-race-20140222";
  const Dataset ds = ImportLog(Shipped("mbds"), folder, {});
  EXPECT_EQ(ds.rows(), 55001u);
  EXPECT_NEAR(ds.Get("t").back() - ds.Get("t").front(), 550.0, 1e-6);
  double peak = 0;
  for (std::size_t i = 0; i < ds.rows(); ++i) peak = std::max(peak, std::hypot(ds.Get("ax")[i], ds.Get("ay")[i]) / 9.81);
  EXPECT_GT(peak, 1.6);  // above every simulated road: no range of the project may cut it off
  EXPECT_LE(peak, kMuMax);
}

}  // namespace
}  // namespace mubench
