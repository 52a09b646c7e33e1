#pragma once
// The column map of `mubench import` (docs/import.md): how the columns of a
// foreign CSV log become the columns and metadata of a dataset
// (dataset-format.md). Parsing checks every key, number and expression and
// names the map's line:column and key in each error; what needs the log (the
// columns an expression reads) is checked by ImportLog (datasets/log_import.h).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/dataset.h"
#include "datasets/resample.h"

namespace mubench {

inline constexpr const char* kImportMapFormat = "mubench.import-map/1";

/// Where something stands in the map file (1-based; 0 when unknown).
struct MapMark {
  int line = 0;
  int column = 0;
};

/// One computed column: the first alternative whose columns the log has is
/// used, times scale and sign.
struct ColumnRule {
  std::string key;                        ///< the map's key, e.g. "columns.ay", for messages
  std::string name;                       ///< the dataset column, e.g. "ay"
  std::vector<std::string> alternatives;  ///< expression texts (datasets/expression.h)
  std::vector<MapMark> marks;             ///< where each alternative's text begins in the map
  MapMark mark;                           ///< where the key stands
  double scale = 1.0;                     ///< unit factor applied to the expression
  double sign = 1.0;                      ///< +1, or -1 (sign: -1 or flip: true)
  bool optional = false;                  ///< left out (with a warning) when the log lacks its columns
};

struct ImportMap {
  std::string path;         ///< the map file as messages name it (a shipped map: maps/NAME.yaml)
  std::string name;         ///< the map's name (`name:`, else the file's stem)
  std::string description;  ///< `description:`

  // csv:
  char delimiter = 0;             ///< ',', ';', '\t', ' ' or '|'; 0: detect from the header (the most frequent of , ; tab)
  char decimal = '.';             ///< '.' or ','
  enum class UnitsRow { kAuto, kYes, kNo } units_row = UnitsRow::kAuto;  ///< a line of units after the header
  std::size_t skip_lines = 0;     ///< lines before the header (a logger's preamble)
  bool keep_empty_cells = false;  ///< empty_cells: keep (NaN, "not available") instead of an error

  // time:
  std::optional<ColumnRule> time;      ///< t from a column or expression (s after scale)
  std::optional<double> time_rate_hz;  ///< or t = start_s + row / rate (Hz)
  double time_start_s = 0.0;
  bool time_zero = true;  ///< shift t so that the first row is at 0
  MapMark time_mark;

  // resample:
  std::optional<Resampler::Options> resample;  ///< rate_hz and the low-pass; absent: the log's own times
  MapMark resample_mark;

  std::map<std::string, double, std::less<>> constants;  ///< constants: NAME -> number (bare names in expressions)
  std::vector<ColumnRule> columns;                        ///< columns: in the map's order (t excluded)

  // vehicle:, vehicle_preset:, segments:
  std::vector<std::pair<std::string, double>> vehicle;  ///< keys of dataset-format.md's vehicle object
  std::vector<MapMark> vehicle_marks;
  std::string vehicle_preset;  ///< datasets/vehicle_presets.h; its keys under the map's
  MapMark vehicle_preset_mark;
  std::vector<Segment> segments;  ///< an end_s of +infinity means "to the end of the log"
};

/// Parses map text; `path` names it in messages. `constant_overrides` replace
/// values of the map's constants (an unknown name is an error naming `where`).
/// Throws InputError naming path:line:column and the key.
ImportMap ParseImportMap(const std::string& text, const std::string& path,
                         const std::vector<std::pair<std::string, double>>& constant_overrides = {},
                         const std::string& where = "--set");

/// Names of the maps shipped with mubench (maps/*.yaml, embedded at build time).
std::vector<std::string> ShippedMapNames();
/// The text of a shipped map, or nullptr.
const char* FindShippedMap(const std::string& name);

/// Reads a map: `name_or_path` is a file when one exists at that path (or it
/// ends in .yaml/.yml or holds a '/'), else a shipped map's name. Errors list
/// the shipped names. `*path` receives the name messages use for it.
std::string LoadImportMapText(const std::string& name_or_path, std::string* path);

}  // namespace mubench
