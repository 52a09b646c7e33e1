#pragma once
// In-memory dataset (dataset-format.md, version 1): the signals column by
// column, plus the metadata. Columns are stored as contiguous doubles so a
// million-row file costs little more than its numbers.
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/vehicle_params.h"

namespace mubench {

inline constexpr const char* kDatasetFormat = "mubench.dataset/1";
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Rows a dataset may hold (read, simulated or imported): 1.5 million, 58
/// minutes at 426 Hz, so that the commands that hold one stay within 1 GB
/// (docs/dataset-format.md, "Limits").
inline constexpr std::size_t kMaxDatasetRows = 1500000;

/// A labelled stretch of time with a road state and its friction.
struct Segment {
  double start_s = 0.0;
  double end_s = 0.0;
  std::string road;  ///< dry, wet, snow, ice or free text
  double mu = kNaN;
};

struct DatasetMeta {
  std::string name;
  std::string description;
  std::optional<double> sample_rate_hz;
  VehicleParams vehicle;
  std::vector<Segment> segments;
  nlohmann::ordered_json source = nlohmann::ordered_json::object();
  /// Number of rows the CSV holds; when present, a reader rejects a file with fewer
  /// or more (catches truncation at a row boundary).
  std::optional<std::size_t> samples;
  /// Keys of the JSON object this version does not know, kept for the writer.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

class Dataset {
 public:
  DatasetMeta meta;
  std::vector<std::string> comments;  ///< '#' lines before the header, without the '#'

  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  std::size_t num_columns() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }

  bool Has(std::string_view name) const { return Index(name).has_value(); }
  std::optional<std::size_t> Index(std::string_view name) const;
  /// The column, or nullptr when absent.
  const std::vector<double>* Find(std::string_view name) const;
  /// The column; throws InputError naming the dataset when absent.
  const std::vector<double>& Get(std::string_view name) const;
  const std::vector<double>& column(std::size_t i) const { return columns_[i]; }
  std::vector<double>& mutable_column(std::size_t i) { return columns_[i]; }

  /// Adds a column (all rows); its size must match the other columns.
  void AddColumn(std::string name, std::vector<double> values);
  /// Adds an empty column to be filled row by row with mutable_column().
  std::size_t AddEmptyColumn(std::string name);

  /// Appends `other`'s rows; both must have the same columns in the same order.
  void AppendRows(const Dataset& other, double time_offset_s);

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::map<std::string, std::size_t, std::less<>> index_;  ///< name -> column (a 10,000-column header stays fast)
};

/// Paths of the two files of a dataset: DIR/NAME -> DIR/NAME.csv, DIR/NAME.json.
/// A trailing ".csv" or ".json" on `stem` is ignored.
std::string StemOf(const std::string& path);

}  // namespace mubench
