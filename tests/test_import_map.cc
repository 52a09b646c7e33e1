// The import map's parser: every key read, every bad key named with its line and column.
#include <gtest/gtest.h>

#include "core/error.h"
#include "datasets/import_map.h"

namespace mubench {
namespace {

constexpr const char* kColumns = "columns: {ax: a, ay: a, yaw_rate: a, steer: a, vx: a}\n";

std::string ErrorOf(const std::string& text, const std::vector<std::pair<std::string, double>>& constants = {}) {
  try {
    ParseImportMap(text, "m.yaml", constants);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ImportMap, ReadsEveryKey) {
  const ImportMap m = ParseImportMap(R"(format: mubench.import-map/1
name: rig
description: a test rig
csv: {delimiter: ";", decimal: ",", units_row: true, skip_lines: 3, empty_cells: keep}
time: {expr: ms, scale: 0.001, zero: false}
resample: {rate_hz: 200, passband: 0.7, stopband: 0.95, attenuation_db: 60}
constants: {ratio: 15.5, g: 9.81}
columns:
  ax: a * g
  ay: {expr: [b, c], sign: -1}
  yaw_rate: {expr: r, scale: 2, flip: true}
  steer: sw / ratio
  vx: {expr: "`Speed (km/h)` / 3.6"}
  fy_fl: {expr: f, optional: true}
vehicle: {mass_kg: 1234}
vehicle_preset: suv
segments: [{start_s: 0, end_s: 3, road: wet, mu: 0.6}, {start_s: 3, road: snow}]
)", "m.yaml");
  EXPECT_EQ(m.name, "rig");
  EXPECT_EQ(m.description, "a test rig");
  EXPECT_EQ(m.delimiter, ';');
  EXPECT_EQ(m.decimal, ',');
  EXPECT_EQ(m.units_row, ImportMap::UnitsRow::kYes);
  EXPECT_EQ(m.skip_lines, 3u);
  EXPECT_TRUE(m.keep_empty_cells);
  ASSERT_TRUE(m.time.has_value());
  EXPECT_EQ(m.time->alternatives, std::vector<std::string>{"ms"});
  EXPECT_DOUBLE_EQ(m.time->scale, 0.001);
  EXPECT_FALSE(m.time_zero);
  ASSERT_TRUE(m.resample.has_value());
  EXPECT_DOUBLE_EQ(m.resample->rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(m.resample->passband_fraction, 0.7);
  EXPECT_DOUBLE_EQ(m.resample->stopband_fraction, 0.95);
  EXPECT_DOUBLE_EQ(m.resample->attenuation_db, 60.0);
  EXPECT_DOUBLE_EQ(m.constants.at("ratio"), 15.5);
  ASSERT_EQ(m.columns.size(), 6u);
  EXPECT_EQ(m.columns[1].name, "ay");
  EXPECT_EQ(m.columns[1].alternatives, (std::vector<std::string>{"b", "c"}));
  EXPECT_DOUBLE_EQ(m.columns[1].sign, -1.0);
  EXPECT_DOUBLE_EQ(m.columns[2].sign, -1.0);
  EXPECT_DOUBLE_EQ(m.columns[2].scale, 2.0);
  EXPECT_EQ(m.columns[4].alternatives[0], "`Speed (km/h)` / 3.6");
  EXPECT_EQ(m.columns[4].marks[0].line, 13);
  EXPECT_EQ(m.columns[4].marks[0].column, 15);  // after the opening quote
  EXPECT_TRUE(m.columns[5].optional);
  ASSERT_EQ(m.vehicle.size(), 1u);
  EXPECT_EQ(m.vehicle[0].first, "mass_kg");
  EXPECT_EQ(m.vehicle_preset, "suv");
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[1].road, "snow");
  EXPECT_TRUE(std::isinf(m.segments[1].end_s));
  // Fixed-rate time.
  const ImportMap r = ParseImportMap(std::string("time: {rate_hz: 50, start_s: 2}\n") + kColumns, "r.yaml");
  EXPECT_FALSE(r.time.has_value());
  EXPECT_DOUBLE_EQ(*r.time_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(r.time_start_s, 2.0);
  EXPECT_EQ(r.name, "r");  // the file's stem without name:
  // Constants overridden from the command line.
  const ImportMap o = ParseImportMap(std::string("time: t\nconstants: {k: 1}\n") + kColumns, "o.yaml", {{"k", 3.0}});
  EXPECT_DOUBLE_EQ(o.constants.at("k"), 3.0);
}

TEST(ImportMap, ErrorsNameLineColumnAndKey) {
  const std::string cols = kColumns;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"time: t\n" + cols + "colour: red\n", "m.yaml:3:1: unknown key 'colour'; valid: format, name"},
      {"time: t\ncolumns:\n  ax: {expr: a, scal: 2}\n", "m.yaml:3:17: unknown key 'columns.ax.scal'; valid: expr, scale, sign, flip, optional"},
      {"time: t\ncolumns:\n  ax: a + * b\n", "m.yaml:3:11: key 'columns.ax': expression 'a + * b': operator '*' lacks its left operand (at character 5)"},
      {"time: t\ncolumns:\n  ax: \"(a + b\"\n", "m.yaml:3:8: key 'columns.ax': expression '(a + b': '(' is never closed (at character 1)"},
      {"time: t\ncolumns:\n  ax: {expr: [a, b c]}\n", "m.yaml:3:20: key 'columns.ax.expr[1]': expression 'b c': expected an operator"},
      {"time: t\ncolumns:\n  ax: {expr: a, sign: 2}\n", "m.yaml:3:23: key 'columns.ax.sign': expected 1 or -1, found 2"},
      {"time: t\ncolumns:\n  ax: {expr: a, sign: -1, flip: true}\n", "key 'columns.ax.flip': give sign or flip, not both"},
      {"time: t\ncolumns:\n  ax: {expr: a, scale: fast}\n", "m.yaml:3:24: key 'columns.ax.scale': expected a number, found 'fast'"},
      {"time: t\ncolumns:\n  ax: {expr: a, optional: maybe}\n", "key 'columns.ax.optional': expected true or false, found 'maybe'"},
      {"time: t\ncolumns:\n  ax: a\n  ax: b\n", "m.yaml:4:3: key 'columns.ax' appears twice"},
      {"time: t\ncolumns:\n  t: a\n", "m.yaml:3:3: key 'columns.t': the time column comes from the key 'time'"},
      {"time: t\ncolumns: {ax: a, yaw_rate: a, steer: a, vx: a}\n", "m.yaml: key 'columns.ay': required key is missing"},
      {"time: t\ncolumns: {ax: a, ay: a, yaw_rate: a, steer: a}\n", "m.yaml: key 'columns.vx': required key is missing (or all four omega_*)"},
      {"time: t\ncolumns: {ax: a, ay: {expr: a, optional: true}, yaw_rate: a, steer: a, vx: a}\n",
       "key 'columns.ay.optional': 'ay' is a required column"},
      {cols, "m.yaml: key 'time': required key is missing"},
      {"time: {rate_hz: 100, expr: t}\n" + cols, "m.yaml:1:1: key 'time': give expr (a time column) or rate_hz (a fixed rate), not both"},
      {"time: {rate_hz: -1}\n" + cols, "m.yaml:1:17: key 'time.rate_hz': expected a positive number, found -1"},
      {"time: {scale: 2}\n" + cols, "key 'time': expected expr"},
      {"time: t\nresample: {passband: 0.5}\n" + cols, "m.yaml:2:1: key 'resample.rate_hz': required key is missing"},
      {"time: t\nresample: {rate_hz: 100, passband: 1.2}\n" + cols, "key 'resample.passband': expected less than the stopband (1), found 1.2"},
      {"time: t\nresample: {rate_hz: 100, attenuation_db: 5}\n" + cols, "key 'resample.attenuation_db': expected a number in [20, 200]"},
      {"time: t\ncsv: {delimiter: x}\n" + cols, "m.yaml:2:18: key 'csv.delimiter': expected auto"},
      {"time: t\ncsv: {units_row: sometimes}\n" + cols, "key 'csv.units_row': expected true or false, found 'sometimes'"},
      {"time: t\ncsv: {empty_cells: fill}\n" + cols, "key 'csv.empty_cells': expected error or keep, found 'fill'"},
      {"time: t\ncsv: {skip_lines: 1.5}\n" + cols, "key 'csv.skip_lines': expected a whole number of lines"},
      {"time: t\nvehicle: {mass: 1500}\n" + cols, "m.yaml:2:11: unknown key 'vehicle.mass'; valid: mass_kg"},
      {"time: t\nvehicle: {mass_kg: -1}\n" + cols, "key 'vehicle.mass_kg': expected a positive number, found -1"},
      {"time: t\nvehicle_preset: van\n" + cols, "m.yaml:2:17: key 'vehicle_preset': unknown vehicle 'van'; valid: midsize"},
      {"time: t\nsegments: [{start_s: 0, end_s: 1}]\n" + cols, "key 'segments[0].road': required key is missing"},
      {"time: t\nsegments: [{start_s: 2, end_s: 1, road: dry}]\n" + cols, "key 'segments[0].end_s': expected at least start_s (2), found 1"},
      {"time: t\nconstants: {1k: 2}\n" + cols, "key 'constants.1k': a constant's name is a bare name"},
      {"format: mubench.import-map/2\ntime: t\n" + cols, "m.yaml:1:9: key 'format': expected \"mubench.import-map/1\""},
      {"time: t\ncolumns: {ax: [}\n", "m.yaml:2:"},  // invalid YAML, with its position
      {"- a\n- b\n", "m.yaml: expected a map of keys at the top level"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string err = ErrorOf(text);
    EXPECT_NE(err.find(expected), std::string::npos) << "map:\n" << text << "error: " << err << "\nexpected: " << expected;
    EXPECT_EQ(err.rfind("m.yaml", 0), 0u) << err;
  }
  EXPECT_NE(ErrorOf(std::string("time: t\nconstants: {k: 1}\n") + kColumns, {{"q", 2.0}}).find("--set q: m.yaml has no constant 'q'; its constants: k"),
            std::string::npos);
}

}  // namespace
}  // namespace mubench
