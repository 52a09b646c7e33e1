#pragma once
// Reader and writer of the dataset format (dataset-format.md, version 1).
//
// The reader rejects, naming file, line and column (or JSON key), what it found
// and what it expected: a missing required column or key, a non-numeric cell,
// time not strictly increasing, fz_* not positive, an unknown format version, a
// row with the wrong number of cells, and a truncated file (no final newline, or
// fewer rows than the metadata's "samples"). It streams the CSV line by line, so
// memory is the columns' doubles plus one line.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/dataset.h"

namespace mubench {

/// Deepest JSON nesting any reader accepts (dataset metadata, results files).
inline constexpr int kMaxJsonDepth = 64;
/// At most this many CSV header columns (docs/dataset-format.md, Limits).
inline constexpr std::size_t kMaxColumns = 10000;
/// At most this many bytes per CSV line.
inline constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;
/// Parses JSON with that limit; every error is an InputError naming `where`
/// (with line and column for syntax errors).
nlohmann::ordered_json ParseJson(const std::string& text, const std::string& where);

/// Reads DIR/NAME.csv and DIR/NAME.json. Throws InputError on any error above.
/// Warnings (unknown columns, unknown keys) are appended to `warnings` when given.
Dataset ReadDataset(const std::string& stem, std::vector<std::string>* warnings = nullptr);

/// Reads only the metadata file.
DatasetMeta ReadMetadata(const std::string& json_path);

/// Writes DIR/NAME.csv and DIR/NAME.json (each to a temporary name, then renamed,
/// so no half-written dataset is left behind). Numbers are written in the
/// shortest form that reads back to the same double; NaN as an empty cell.
void WriteDataset(const Dataset& dataset, const std::string& stem);

/// The JSON text the writer produces for `meta` with `rows` samples.
std::string MetadataToText(const DatasetMeta& meta, std::size_t rows);

/// Columns the format defines (sensor, tire-level, truth).
bool IsKnownColumn(const std::string& name);

/// Shortest round-trip text of a finite double ("" for NaN). Returns chars written.
int FormatNumber(double v, char* buf, int size);

}  // namespace mubench
