#include "datasets/log_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/dataset_io.h"
#include "core/error.h"
#include "core/vehicle_params.h"
#include "datasets/expression.h"
#include "datasets/resample.h"
#include "datasets/sign_check.h"
#include "datasets/vehicle_presets.h"

namespace mubench {

namespace {

using Json = nlohmann::ordered_json;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A cell as a message shows it: at most 40 bytes, unprintable bytes as \xNN.
std::string Shown(std::string_view s) {
  constexpr std::size_t kMax = 40;
  const bool cut = s.size() > kMax;
  if (cut) s = s.substr(0, kMax);
  std::string out;
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f || c >= 0x80) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return cut ? out + "..." : out;
}

std::string Where(const MapMark& m, const std::string& path) {
  return m.line > 0 ? fmt::format("{}:{}:{}", path, m.line, m.column) : path;
}

// The log's columns for a message: the first 40, then how many more.
std::string ListColumns(const std::vector<std::string>& names) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(names.size(), 40);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > shown) out += fmt::format(", ... ({} more)", names.size() - shown);
  return out;
}

// Splits one CSV line into cells. Cells may be in double quotes ("" inside
// stands for one "); spaces and tabs around unquoted cells are trimmed. With
// the space as delimiter, runs of spaces separate cells.
class CellSplitter {
 public:
  explicit CellSplitter(char delimiter) : d_(delimiter) {}

  const std::vector<std::string_view>& Split(std::string_view line) {
    cells_.clear();
    if (d_ == ' ') {
      line = Trim(line);
      if (line.empty()) return cells_;
    }
    if (line.find('"') == std::string_view::npos) {
      while (true) {
        const auto p = line.find(d_);
        cells_.push_back(Trim(line.substr(0, p)));
        if (p == std::string_view::npos) break;
        line.remove_prefix(p + 1);
        if (d_ == ' ')
          while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
      }
      return cells_;
    }
    // Quoted cells: unquote into owned strings first, then view them.
    owned_.clear();
    std::size_t i = 0;
    while (true) {
      std::string cell;
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t') && line[i] != d_) ++i;
      if (i < line.size() && line[i] == '"') {
        ++i;
        while (i < line.size()) {
          if (line[i] == '"') {
            if (i + 1 < line.size() && line[i + 1] == '"') {
              cell += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          cell += line[i++];
        }
        while (i < line.size() && line[i] != d_) ++i;  // anything after the closing quote is dropped
      } else {
        const std::size_t start = i;
        while (i < line.size() && line[i] != d_) ++i;
        cell = std::string(Trim(line.substr(start, i - start)));
      }
      owned_.push_back(std::move(cell));
      if (i >= line.size()) break;
      ++i;  // the delimiter
      if (d_ == ' ')
        while (i < line.size() && line[i] == ' ') ++i;
    }
    for (const auto& s : owned_) cells_.push_back(s);
    return cells_;
  }

 private:
  char d_;
  std::vector<std::string_view> cells_;
  std::vector<std::string> owned_;
};

bool IsNanToken(std::string_view s) { return s == "nan" || s == "NaN" || s == "NAN"; }

// One numeric cell: false when not a finite number. Empty and nan are NaN.
bool ParseNumberCell(std::string_view s, char decimal, double* out) {
  s = Trim(s);
  if (s.empty() || IsNanToken(s)) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return false;
  }
  char buf[128];
  if (decimal == ',') {
    if (s.size() >= sizeof buf || s.find('.') != std::string_view::npos) return false;
    std::copy(s.begin(), s.end(), buf);
    std::replace(buf, buf + s.size(), ',', '.');
    s = std::string_view(buf, s.size());
  }
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  return ec == std::errc() && ptr == end && std::isfinite(*out);
}

// One line (without '\n', CR stripped); false at the end of the file.
bool ReadLine(std::istream& in, std::string& line, const std::string& path, std::size_t line_no) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  bool any = false;
  while (true) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    any = true;
    if (c == '\n') break;
    if (line.size() >= kMaxLineBytes)
      throw InputError(fmt::format("{}:{}: line longer than {} bytes (the limit; docs/dataset-format.md)", path, line_no, kMaxLineBytes));
    line.push_back(static_cast<char>(c));
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any;
}

struct ActiveRule {
  const ColumnRule* rule = nullptr;
  std::size_t alternative = 0;
  Expression expr;
  std::vector<std::size_t> slots;  ///< per expression column: index into the parsed columns
};

std::string RuleText(const ActiveRule& a) {
  std::string text = a.rule->alternatives[a.alternative];
  const double f = a.rule->scale * a.rule->sign;
  return f == 1.0 ? text : fmt::format("{} * ({})", f, text);
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

bool IsLoadColumn(const std::string& name) { return name.starts_with("fz_") || name.starts_with("true_fz_"); }

}  // namespace

std::string SignalFolderTable(const std::string& dir, char delimiter) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".txt") files.push_back(e.path());
  if (ec) throw InputError(fmt::format("{}: cannot read the folder: {}", dir, ec.message()));
  if (files.empty()) throw InputError(fmt::format("{}: a signal folder needs one NAME.txt per signal; found none", dir));
  std::sort(files.begin(), files.end());
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> values;
  std::uintmax_t total = 0;
  for (const auto& f : files) {
    const std::string path = f.string();
    total += fs::file_size(f, ec);
    if (total > kMaxSignalFolderBytes)
      throw InputError(fmt::format("{}: the signal files pass {} bytes (the limit of a signal folder; docs/import.md)", dir, kMaxSignalFolderBytes));
    std::ifstream in(f, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open file", path));
    std::vector<std::string> v;
    std::string line;
    std::size_t line_no = 0, blank_at = 0;
    while (ReadLine(in, line, path, line_no + 1)) {
      ++line_no;
      const auto cell = Trim(line);
      if (cell.empty()) {
        if (!blank_at) blank_at = line_no;
        continue;
      }
      if (blank_at) throw InputError(fmt::format("{}:{}: empty line among the values", path, blank_at));
      if (v.size() >= kMaxDatasetRows)
        throw InputError(fmt::format("{}:{}: more than {} values, the limit of a log (docs/import.md, \"Limits\")", path, line_no, kMaxDatasetRows));
      if (cell.find_first_of(" \t,;|") != std::string_view::npos)
        throw InputError(fmt::format("{}:{}: expected one value per line, found '{}'", path, line_no, Shown(std::string(cell))));
      v.emplace_back(cell);
    }
    if (!names.empty() && v.size() != values.front().size())
      throw InputError(fmt::format("{}: {} values, expected {} (as {}): a signal folder's files are one row per line", path, v.size(),
                                   values.front().size(), files.front().filename().string()));
    names.push_back(f.stem().string());
    values.push_back(std::move(v));
  }
  std::string out = fmt::format("{}\n", fmt::join(names, std::string(1, delimiter)));
  out.reserve(static_cast<std::size_t>(total) + values.front().size() * names.size() + out.size());
  for (std::size_t r = 0; r < values.front().size(); ++r) {
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (c) out += delimiter;
      out += values[c][r];
    }
    out += '\n';
  }
  return out;
}

Dataset ImportLog(const ImportMap& map, const std::string& csv_path, const ImportOptions& options, std::vector<std::string>* warnings) {
  auto warn = [&](std::string w) {
    if (warnings) warnings->push_back(std::move(w));
  };
  // A folder of one-value-per-line signal files reads as the table they make
  // (SignalFolderTable); anything else as a CSV file.
  std::error_code ec;
  std::unique_ptr<std::istream> stream;
  std::size_t folder_bytes = 0;
  if (std::filesystem::is_directory(csv_path, ec)) {
    std::string table = SignalFolderTable(csv_path, map.delimiter ? map.delimiter : ',');
    folder_bytes = table.size();
    stream = std::make_unique<std::istringstream>(std::move(table));
  } else {
    stream = std::make_unique<std::ifstream>(csv_path, std::ios::binary);
    if (!*stream) throw InputError(fmt::format("{}: cannot open file", csv_path));
  }
  std::istream& in = *stream;

  // Preamble, comments and the header.
  std::string line;
  std::size_t line_no = 0;
  for (std::size_t i = 0; i < map.skip_lines; ++i) {
    if (!ReadLine(in, line, csv_path, line_no + 1))
      throw InputError(fmt::format("{}:{}: file ends within the {} lines to skip (csv.skip_lines of {})", csv_path, line_no + 1,
                                   map.skip_lines, map.path));
    ++line_no;
  }
  std::size_t header_line = 0;
  while (true) {
    if (!ReadLine(in, line, csv_path, line_no + 1))
      throw InputError(fmt::format("{}:{}: expected a header row, found the end of the file", csv_path, line_no + 1));
    ++line_no;
    if (line_no == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    if (line.starts_with("#") || Trim(line).empty()) continue;
    header_line = line_no;
    break;
  }
  char delimiter = map.delimiter;
  if (delimiter == 0) {
    const auto commas = std::count(line.begin(), line.end(), ',');
    const auto semis = std::count(line.begin(), line.end(), ';');
    const auto tabs = std::count(line.begin(), line.end(), '\t');
    delimiter = semis > commas && semis >= tabs ? ';' : tabs > commas && tabs > semis ? '\t' : ',';
  }
  if (delimiter == map.decimal)
    throw InputError(fmt::format("{}:{}: header: the delimiter found, '{}', is the decimal mark of {} (csv.decimal); set csv.delimiter",
                                 csv_path, header_line, delimiter, map.path));
  CellSplitter splitter(delimiter);
  std::vector<std::string> header;
  for (auto c : splitter.Split(line)) header.emplace_back(c);
  std::unordered_map<std::string, std::size_t> index;
  std::unordered_map<std::string, std::size_t> repeated;  // name -> second column
  for (std::size_t i = 0; i < header.size(); ++i)
    if (!index.emplace(header[i], i).second) repeated.emplace(header[i], i);

  // Which alternative of each rule the log can compute.
  std::vector<std::size_t> parsed_cols;  // header index of each parsed column
  std::vector<std::size_t> slot_of(header.size(), SIZE_MAX);
  auto resolve = [&](const ColumnRule& rule, std::vector<std::string>* missing_out) -> std::optional<ActiveRule> {
    std::vector<std::string> missing;
    for (std::size_t a = 0; a < rule.alternatives.size(); ++a) {
      Expression e = Expression::Parse(rule.alternatives[a], map.constants);
      for (const auto& c : e.constants_used())
        if (index.count(c))
          throw InputError(fmt::format("{}: key '{}': '{}' is both a constant of the map and a column of {}; write `{}` for the column "
                                       "or rename the constant",
                                       Where(rule.marks[a], map.path), rule.key, c, csv_path, c));
      std::string absent;
      for (const auto& c : e.columns())
        if (!index.count(c)) {
          absent = c;
          break;
        }
      if (!absent.empty()) {
        missing.push_back(absent);
        continue;
      }
      ActiveRule out{&rule, a, std::move(e), {}};
      for (const auto& c : out.expr.columns()) {
        if (auto r = repeated.find(c); r != repeated.end())
          throw InputError(fmt::format("{}:{}: header: column '{}' appears twice (columns {} and {}); {} key '{}' reads it", csv_path,
                                       header_line, Shown(c), index[c] + 1, r->second + 1, map.path, rule.key));
        const std::size_t h = index[c];
        if (slot_of[h] == SIZE_MAX) {
          slot_of[h] = parsed_cols.size();
          parsed_cols.push_back(h);
        }
        out.slots.push_back(slot_of[h]);
      }
      return out;
    }
    if (missing_out) *missing_out = missing;
    return std::nullopt;
  };
  auto fail_missing = [&](const ColumnRule& rule, const std::vector<std::string>& missing) {
    std::string what;
    if (missing.size() == 1) {
      what = fmt::format("column '{}' is not in {}", Shown(missing[0]), csv_path);
    } else {
      std::string list;
      for (std::size_t a = 0; a < missing.size(); ++a) list += fmt::format("{}'{}' (alternative {})", a ? ", " : "", Shown(missing[a]), a + 1);
      what = fmt::format("none of its {} alternatives can be computed: {} not in {}", missing.size(), list, csv_path);
    }
    throw InputError(fmt::format("{}: key '{}': {}; its columns: {}", Where(rule.marks.front(), map.path), rule.key, what, ListColumns(header)));
  };

  std::optional<ActiveRule> time_rule;
  if (map.time) {
    std::vector<std::string> missing;
    time_rule = resolve(*map.time, &missing);
    if (!time_rule) fail_missing(*map.time, missing);
  }
  std::vector<ActiveRule> active;
  std::vector<std::string> skipped;
  for (const auto& rule : map.columns) {
    std::vector<std::string> missing;
    auto a = resolve(rule, &missing);
    if (a) {
      active.push_back(std::move(*a));
    } else if (rule.optional) {
      skipped.push_back(fmt::format("{} ({})", rule.name, Shown(missing.front())));
    } else {
      fail_missing(rule, missing);
    }
  }
  if (!skipped.empty())
    warn(fmt::format("{}: optional columns left out, {} lacks what they read: {}", map.path, csv_path, fmt::join(skipped, ", ")));

  // The rows: only the columns the expressions read are parsed.
  std::vector<std::vector<double>> cols(parsed_cols.size());
  std::size_t first_data_line = 0, rows = 0, empty_run_start = 0;
  std::error_code size_ec;
  const auto file_size = folder_bytes ? folder_bytes : std::filesystem::file_size(csv_path, size_ec);
  std::size_t bytes = 0;
  bool units_checked = map.units_row == ImportMap::UnitsRow::kNo;
  Json units = Json::object();  // the units row's cells of the columns read, for the provenance
  while (ReadLine(in, line, csv_path, line_no + 1)) {
    ++line_no;
    bytes += line.size() + 1;
    if (Trim(line).empty()) {
      if (!empty_run_start) empty_run_start = line_no;
      continue;
    }
    if (empty_run_start)
      throw InputError(fmt::format("{}:{}: empty line among the rows: expected {} cells", csv_path, empty_run_start, header.size()));
    const auto& cells = splitter.Split(line);
    if (cells.size() != header.size())
      throw InputError(fmt::format("{}:{}: row has {} cells, expected {} (the header's){}", csv_path, line_no, cells.size(), header.size(),
                                   // A decimal comma in a comma-separated log splits every number in two.
                                   cells.size() > header.size() && delimiter == ',' && map.decimal == '.'
                                       ? "; numbers with a decimal comma? set csv.decimal: \",\" and csv.delimiter: \";\" in the map"
                                       : ""));
    if (!units_checked) {
      // A units row: most of the cells the expressions read are not numbers (a data row
      // like that would be rejected anyway, so no sample is ever taken for units).
      units_checked = true;
      std::size_t text = 0, nonempty = 0;
      for (std::size_t h : parsed_cols) {
        double v;
        if (Trim(cells[h]).empty()) continue;
        ++nonempty;
        if (!ParseNumberCell(cells[h], map.decimal, &v)) ++text;
      }
      const bool looks_like_units = nonempty > 0 && 2 * text > nonempty;
      if (map.units_row == ImportMap::UnitsRow::kYes && !looks_like_units)
        throw InputError(fmt::format("{}:{}: expected a row of units after the header (csv.units_row: true in {}), found mostly numbers",
                                     csv_path, line_no, map.path));
      if (looks_like_units) {
        for (std::size_t h : parsed_cols) units[header[h]] = std::string(cells[h]);
        continue;
      }
    }
    if (!first_data_line) first_data_line = line_no;
    for (std::size_t s = 0; s < parsed_cols.size(); ++s) {
      const std::string_view cell = cells[parsed_cols[s]];
      double v;
      if (!ParseNumberCell(cell, map.decimal, &v))
        throw InputError(fmt::format("{}:{}: column '{}': expected a number, found '{}'", csv_path, line_no, Shown(header[parsed_cols[s]]),
                                     Shown(Trim(cell))));
      if (std::isnan(v) && !map.keep_empty_cells)
        throw InputError(fmt::format("{}:{}: column '{}': expected a number, found {} (csv.empty_cells: keep passes gaps on as not "
                                     "available)",
                                     csv_path, line_no, Shown(header[parsed_cols[s]]),
                                     Trim(cell).empty() ? "an empty cell" : fmt::format("'{}'", Shown(Trim(cell)))));
      cols[s].push_back(v);
    }
    ++rows;
    if (rows > kMaxDatasetRows)
      throw InputError(fmt::format("{}:{}: more than {} data rows, the limit of a log (docs/import.md, \"Limits\")", csv_path, line_no, kMaxDatasetRows));
    if (rows == 1024 && !size_ec && file_size > bytes) {
      const auto estimate = static_cast<std::size_t>(static_cast<double>(file_size) / static_cast<double>(bytes) * 1024.0 * 1.02) + 16;
      for (auto& c : cols) c.reserve(estimate);
    }
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", csv_path));
  if (rows == 0) throw InputError(fmt::format("{}:{}: no data rows after the header", csv_path, line_no + 1));
  auto line_of = [&](std::size_t row) { return first_data_line + row; };

  auto evaluate = [&](const ActiveRule& a) {
    std::vector<const std::vector<double>*> inputs;
    for (auto s : a.slots) inputs.push_back(&cols[s]);
    std::vector<double> v;
    try {
      v = a.expr.Evaluate(inputs, rows);
    } catch (const ExpressionEvalError& e) {
      throw InputError(fmt::format("{}: key '{}': expression '{}': {} at {}:{}", Where(a.rule->marks[a.alternative], map.path),
                                   a.rule->key, a.rule->alternatives[a.alternative], e.what(), csv_path, line_of(e.row())));
    }
    const double f = a.rule->scale * a.rule->sign;
    if (f != 1.0)
      for (std::size_t r = 0; r < rows; ++r) {
        v[r] *= f;
        if (std::isinf(v[r]))
          throw InputError(fmt::format("{}: key '{}': the scaled value overflows the range of doubles at {}:{}",
                                       Where(a.rule->mark, map.path), a.rule->key, csv_path, line_of(r)));
      }
    return v;
  };

  // Time: strictly increasing, from a column or a fixed rate.
  std::vector<double> t;
  std::string time_source;
  if (time_rule) {
    t = evaluate(*time_rule);
    time_source = RuleText(*time_rule);
    for (std::size_t r = 0; r < rows; ++r) {
      if (std::isnan(t[r]))
        throw InputError(fmt::format("{}:{}: time ('{}'): expected a time, found an empty cell", csv_path, line_of(r), time_source));
      if (!std::isfinite(t[r]))
        throw InputError(fmt::format("{}:{}: time ('{}'): expected a finite time, found {}", csv_path, line_of(r), time_source, t[r]));
      if (r > 0 && !(t[r] > t[r - 1]))
        throw InputError(fmt::format("{}:{}: time ('{}'): expected time strictly increasing (after {} on line {}), found {}{}", csv_path,
                                     line_of(r), time_source, t[r - 1], line_of(r - 1), t[r],
                                     t[r] == t[r - 1] ? " (a duplicated time)" : " (time goes back)"));
    }
  } else {
    t.resize(rows);
    for (std::size_t r = 0; r < rows; ++r) t[r] = map.time_start_s + static_cast<double>(r) / *map.time_rate_hz;
    time_source = fmt::format("{} + row / {} Hz", map.time_start_s, *map.time_rate_hz);
  }
  if (map.time && map.time_zero) {
    const double t0 = t.front();
    for (double& x : t) x -= t0;
    // A shift can merge two times closer than the clock's resolution at its magnitude.
    for (std::size_t r = 1; r < rows; ++r)
      if (!(t[r] > t[r - 1]))
        throw InputError(fmt::format("{}:{}: time ('{}'): two times merge once shifted to start at 0 (time.zero: false keeps the clock)",
                                     csv_path, line_of(r), time_source));
  }

  std::vector<std::vector<double>> values;
  for (const auto& a : active) {
    values.push_back(evaluate(a));
    if (IsLoadColumn(a.rule->name))
      for (std::size_t r = 0; r < rows; ++r)
        if (values.back()[r] <= 0.0)
          throw InputError(fmt::format("{}:{}: key '{}' ('{}'): expected a positive vertical load, found {} (dataset-format.md: fz_* "
                                       "positive; a wheel off the ground cannot be imported)",
                                       csv_path, line_of(r), a.rule->key, RuleText(a), values.back()[r]));
  }

  // Resampling.
  std::optional<Resampler::Options> rs = map.resample;
  if (options.rate_hz) {
    if (!rs) rs = Resampler::Options{};
    rs->rate_hz = *options.rate_hz;
  }
  double input_rate = 0.0;
  if (rows >= 2) {
    std::vector<double> dt(rows - 1);
    for (std::size_t r = 0; r + 1 < rows; ++r) dt[r] = t[r + 1] - t[r];
    input_rate = 1.0 / Median(dt);
  }
  Dataset ds;
  std::optional<Resampler> resampler;
  if (rs) {
    std::string err;
    if (!rs->IsValid(&err)) throw InputError(fmt::format("{}: key 'resample.{}", Where(map.resample_mark, map.path), err));
    if (rows < 2) throw InputError(fmt::format("{}: one row cannot be resampled (key 'resample' of {})", csv_path, map.path));
    // Bounded before anything is allocated: the output's rows and the
    // low-pass filter's taps (a rate of 1e7 Hz or a stopband just above the
    // passband would need gigabytes).
    const double span = t.back() - t.front(), out_rows = std::floor(span * rs->rate_hz) + 1;
    if (!(out_rows <= static_cast<double>(kMaxDatasetRows)))
      throw InputError(fmt::format("{}: resampling {:.6g} s at {} Hz gives {:.3g} rows, more than the {} of a dataset (key 'resample.rate_hz' "
                                   "of {}, or --rate; docs/import.md \"Limits\")",
                                   csv_path, span, rs->rate_hz, out_rows, kMaxDatasetRows, map.path));
    if (const double taps = Resampler::TapsFor(input_rate, *rs); taps > Resampler::kMaxTaps)
      throw InputError(fmt::format("{}: the low-pass for {} Hz from the log's {:.6g} Hz needs {:.3g} taps, more than {} (raise resample.rate_hz "
                                   "or widen passband..stopband in {}; docs/import.md \"Limits\")",
                                   csv_path, rs->rate_hz, input_rate, taps, Resampler::kMaxTaps, map.path));
    resampler.emplace(t, *rs);
    // A pause in the log is bridged by the interpolation: say where.
    std::size_t widest = 0;
    for (std::size_t r = 1; r < rows; ++r)
      if (t[r] - t[r - 1] > t[widest + 1] - t[widest]) widest = r - 1;
    const double gap = t[widest + 1] - t[widest];
    if (gap > 10.0 / input_rate)
      warn(fmt::format("{}:{}: time jumps by {:.6g} s ({:.0f} x the median step) after line {}: resampled values across it are "
                       "interpolations",
                       csv_path, line_of(widest + 1), gap, gap * input_rate, line_of(widest)));
    if (!resampler->filtering() && rs->rate_hz > input_rate * 1.001)
      warn(fmt::format("{}: resampling at {} Hz, above the log's median rate {:.6g} Hz: samples between the log's are linear "
                       "interpolations",
                       csv_path, rs->rate_hz, input_rate));
    ds.AddColumn("t", resampler->times());
    for (std::size_t i = 0; i < active.size(); ++i) {
      std::vector<double> y = resampler->Apply(values[i]);
      if (IsLoadColumn(active[i].rule->name))
        for (std::size_t k = 0; k < y.size(); ++k)
          if (y[k] <= 0.0)
            throw InputError(fmt::format("{}: key '{}': the low-pass made the vertical load {} at t = {} s (a load near 0: the "
                                         "filter rings at a lift-off; raise resample.rate_hz or import without resampling)",
                                         Where(active[i].rule->mark, map.path), active[i].rule->key, y[k], resampler->times()[k]));
      ds.AddColumn(active[i].rule->name, std::move(y));
    }
  } else {
    ds.AddColumn("t", std::move(t));
    for (std::size_t i = 0; i < active.size(); ++i) ds.AddColumn(active[i].rule->name, std::move(values[i]));
  }
  // What is written must read back: finite times, strictly increasing once
  // they are numbers of the dataset (a fixed rate or a resampling grid far
  // from 0 can lose the step to rounding: start_s 1e17 at 100 Hz).
  {
    const std::vector<double>& out_t = ds.Get("t");
    for (std::size_t k = 0; k < out_t.size(); ++k) {
      if (!std::isfinite(out_t[k]) || (k > 0 && !(out_t[k] > out_t[k - 1])))
        throw InputError(fmt::format("{}: time ('{}'): the dataset's time at sample {} is {}{}: not a finite, strictly increasing time "
                                     "(time.zero: true, or a time column nearer 0, keeps the steps)",
                                     csv_path, time_source, k, out_t[k], k > 0 ? fmt::format(" after {}", out_t[k - 1]) : ""));
    }
  }
  std::vector<std::string> unknown;
  for (const auto& a : active)
    if (!IsKnownColumn(a.rule->name)) unknown.push_back(a.rule->name);
  if (!unknown.empty())
    warn(fmt::format("{}: columns the dataset format does not define, written as they are: {}", map.path, fmt::join(unknown, ", ")));

  // Metadata.
  DatasetMeta& m = ds.meta;
  m.name = options.name.empty() ? map.name : options.name;
  m.description = map.description.empty() ? fmt::format("imported from {}", csv_path)
                                          : fmt::format("{}; imported from {}", map.description, csv_path);
  const auto& tt = ds.Get("t");
  if (rs) {
    m.sample_rate_hz = rs->rate_hz;
  } else if (rows >= 2) {
    // Informative only: the log's rate where its steps are uniform to 1 %.
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (std::size_t r = 0; r + 1 < rows; ++r) {
      lo = std::min(lo, tt[r + 1] - tt[r]);
      hi = std::max(hi, tt[r + 1] - tt[r]);
    }
    if (hi <= lo * 1.01) m.sample_rate_hz = input_rate;
  }
  Json vj = Json::object();
  std::string preset = options.vehicle_preset.empty() ? map.vehicle_preset : options.vehicle_preset;
  if (!preset.empty()) vj = VehicleToJson(GetVehiclePreset(preset, "--vehicle").vehicle);
  for (const auto& [k, v] : map.vehicle) vj[k] = v;
  for (const auto& [k, v] : options.vehicle_sets) {
    VehicleParams probe;
    ApplyVehicleOverride(probe, k, v, "--vehicle-set");  // an unknown key lists the valid ones
    vj[k] = v;
  }
  try {
    m.vehicle = VehicleFromJson(vj, map.path);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find("required key is missing") != std::string::npos)
      throw InputError(what + " (a log does not say: give it under vehicle: in the map, or with --vehicle PRESET or --vehicle-set KEY=VALUE)");
    throw;
  }
  for (std::size_t i = 0; i < map.segments.size(); ++i) {
    Segment s = map.segments[i];
    if (s.start_s > tt.back())
      throw InputError(fmt::format("{}: key 'segments[{}].start_s': {} s is after the end of the log ({} s in the dataset's time{})",
                                   map.path, i, s.start_s, tt.back(), map.time && map.time_zero ? ", which starts at 0" : ""));
    if (std::isinf(s.end_s)) s.end_s = tt.back();
    m.segments.push_back(std::move(s));
  }
  Json imp;
  imp["map"] = map.name;
  imp["map_file"] = map.path;
  imp["log"] = csv_path;
  imp["log_rows"] = rows;
  if (input_rate > 0.0) imp["log_rate_hz"] = input_rate;
  if (!units.empty()) imp["log_units"] = std::move(units);
  if (rs) {
    Json r;
    r["rate_hz"] = rs->rate_hz;
    if (resampler->filtering()) {
      r["lowpass"] = "zero-phase Kaiser-windowed sinc FIR";
      r["passband"] = rs->passband_fraction;
      r["stopband"] = rs->stopband_fraction;
      r["attenuation_db"] = rs->attenuation_db;
      r["taps"] = resampler->taps().size();
    } else {
      r["lowpass"] = "none (linear interpolation)";
    }
    imp["resample"] = std::move(r);
  }
  Json colj;
  colj["t"] = time_source;
  for (const auto& a : active) colj[a.rule->name] = RuleText(a);
  imp["columns"] = std::move(colj);
  if (!map.constants.empty()) {
    Json c;
    for (const auto& [k, v] : map.constants) c[k] = v;
    imp["constants"] = std::move(c);
  }
  if (!options.generator.empty()) m.source["generator"] = options.generator;
  m.source["import"] = std::move(imp);
  for (const auto& w : CheckSignConventions(ds)) warn(fmt::format("{} with {}: {}", csv_path, map.path, w));
  return ds;
}

}  // namespace mubench
