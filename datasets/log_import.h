#pragma once
// `mubench import`: a foreign CSV log -> a dataset (dataset-format.md) through
// a column map (datasets/import_map.h, docs/import.md).
//
// The log is read line by line; only the columns the map's expressions read
// are parsed (other columns may hold text). Rejected, one line each, naming
// the log's line: a row with another number of cells than the header, a cell
// that is not a number (empty cells too, unless csv.empty_cells: keep), time
// not strictly increasing (duplicated or going back), a non-positive vertical
// load. Named by the map's line:column and key: a column the log does not
// have (with the log's columns), a constant that is also a column's name, a
// division by zero or an overflow in an expression (with the log's line).
// The output is never shorter than the log's time span and never holds a NaN
// that the log did not have.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/dataset.h"
#include "datasets/import_map.h"

namespace mubench {

struct ImportOptions {
  std::optional<double> rate_hz;  ///< output rate (Hz); replaces the map's resample.rate_hz (its low-pass settings stay)
  std::string vehicle_preset;     ///< a vehicle preset under the map's vehicle keys (replaces the map's vehicle_preset)
  std::vector<std::pair<std::string, double>> vehicle_sets;  ///< vehicle KEY=VALUE over the map's keys
  std::string name;       ///< the dataset's name (default: the map's name)
  std::string generator;  ///< source.generator, e.g. the command line
};

/// The most a signal folder's files may hold together (bytes).
inline constexpr std::uintmax_t kMaxSignalFolderBytes = 1ull << 30;
/// A signal folder (one NAME.txt per signal, one value per line, the same
/// number of lines in each) as the CSV table it makes: a header of the
/// files' stems in name order, then one row per line. Other files are left
/// alone. Throws InputError naming the file and line.
std::string SignalFolderTable(const std::string& dir, char delimiter = ',');

/// Imports `csv_path` (a CSV file, or a signal folder) through `map`. Warnings (optional columns the log lacks,
/// columns the format does not define, interpolation above the log's rate)
/// are appended to `warnings` when given. Throws InputError.
Dataset ImportLog(const ImportMap& map, const std::string& csv_path, const ImportOptions& options,
                  std::vector<std::string>* warnings = nullptr);

}  // namespace mubench
