#include "core/dataset_io.h"
#include "core/input_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "core/error.h"
#include "core/friction_range.h"
#include "core/output.h"
#include "core/wheels.h"

namespace mubench {

namespace {

using Json = nlohmann::ordered_json;

const std::set<std::string>& KnownColumns() {
  static const std::set<std::string> known = [] {
    std::set<std::string> s = {"t", "ax", "ay", "yaw_rate", "steer", "vx", "roll_rate", "steer_torque",
                               "true_vx", "true_vy", "true_beta", "true_roll", "true_yaw_rate"};
    for (auto w : kWheelNames) {
      for (const char* p : {"omega_", "defl_", "fy_", "fz_", "alpha_", "fx_", "mz_", "kappa_", "true_mu_", "true_fx_",
                            "true_fy_", "true_fz_", "true_alpha_", "true_mz_", "true_kappa_"})
        s.insert(std::string(p) + std::string(w));
    }
    return s;
  }();
  return known;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A cell or name as an error message shows it: at most 40 bytes, control
// bytes (NUL, CR, ESC...) and bytes of invalid UTF-8 as \xNN, so the message
// stays one printable line.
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

// Whether s is valid UTF-8 without control characters (a column name).
bool IsCleanUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return false;
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? c : n == 2 ? (c & 0x1f) : n == 3 ? (c & 0x0f) : (c & 0x07);
    for (std::size_t k = 1; k < n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = (cp << 6) | (d & 0x3f);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are not UTF-8.
    if ((n == 2 && cp < 0x80) || (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff)
      return false;
    i += n;
  }
  return true;
}

// One line of at most kMaxLineBytes (without its '\n'); false at the end of
// the stream. `*ended` tells whether the line ended with '\n'.
bool ReadLine(std::istream& in, std::string& line, bool* ended, const std::string& path, std::size_t line_no) {
  line.clear();
  *ended = false;
  std::streambuf* sb = in.rdbuf();
  while (true) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) return !line.empty();
    if (c == '\n') {
      *ended = true;
      return true;
    }
    if (line.size() >= kMaxLineBytes)
      throw InputError(fmt::format("{}:{}: line longer than {} bytes (the limit; docs/dataset-format.md)", path, line_no, kMaxLineBytes));
    line.push_back(static_cast<char>(c));
  }
}

bool IsNanToken(std::string_view s) { return s == "nan" || s == "NaN" || s == "NAN"; }

// Parses one cell; empty and "nan" are NaN. Returns false when not a finite number.
bool ParseCell(std::string_view raw, double* out) {
  std::string_view s = Trim(raw);
  if (s.empty() || IsNanToken(s)) {
    *out = kNaN;
    return true;
  }
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '-' || s.front() == '+') return false;  // "+-1" is not a number
  }
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, *out);
  if (ec != std::errc() || ptr != end) return false;
  return std::isfinite(*out);
}

// Line/column of a byte offset into `text` (1-based).
std::pair<std::size_t, std::size_t> LineCol(const std::string& text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

double RequireNumber(const Json& obj, const char* key, const std::string& where, const std::string& path) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(fmt::format("{}: key '{}{}': required key is missing", where, path, key));
  if (!it->is_number())
    throw InputError(fmt::format("{}: key '{}{}': expected a number, found {}", where, path, key, it->dump()));
  return it->get<double>();
}

DatasetMeta MetaFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(fmt::format("{}: expected a JSON object at the top level", where));
  DatasetMeta m;
  auto fmt_it = j.find("format");
  if (fmt_it == j.end()) throw InputError(fmt::format("{}: key 'format': required key is missing", where));
  if (!fmt_it->is_string() || fmt_it->get<std::string>() != kDatasetFormat)
    throw InputError(fmt::format("{}: key 'format': expected \"{}\", found {}", where, kDatasetFormat, fmt_it->dump()));
  auto name_it = j.find("name");
  if (name_it == j.end()) throw InputError(fmt::format("{}: key 'name': required key is missing", where));
  if (!name_it->is_string()) throw InputError(fmt::format("{}: key 'name': expected a string, found {}", where, name_it->dump()));
  m.name = name_it->get<std::string>();
  if (auto it = j.find("description"); it != j.end()) {
    if (!it->is_string()) throw InputError(fmt::format("{}: key 'description': expected a string, found {}", where, it->dump()));
    m.description = it->get<std::string>();
  }
  if (auto it = j.find("sample_rate_hz"); it != j.end()) {
    if (!it->is_number() || it->get<double>() <= 0.0)
      throw InputError(fmt::format("{}: key 'sample_rate_hz': expected a positive number, found {}", where, it->dump()));
    m.sample_rate_hz = it->get<double>();
  }
  if (auto it = j.find("samples"); it != j.end()) {
    if (!it->is_number_unsigned())
      throw InputError(fmt::format("{}: key 'samples': expected a non-negative integer, found {}", where, it->dump()));
    m.samples = it->get<std::size_t>();
  }
  auto veh_it = j.find("vehicle");
  if (veh_it == j.end()) throw InputError(fmt::format("{}: key 'vehicle': required key is missing", where));
  m.vehicle = VehicleFromJson(*veh_it, where);
  if (auto it = j.find("segments"); it != j.end()) {
    if (!it->is_array()) throw InputError(fmt::format("{}: key 'segments': expected an array, found {}", where, it->dump()));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const Json& s = (*it)[i];
      const std::string path = fmt::format("segments[{}].", i);
      if (!s.is_object()) throw InputError(fmt::format("{}: key 'segments[{}]': expected an object", where, i));
      Segment seg;
      seg.start_s = RequireNumber(s, "start_s", where, path);
      seg.end_s = RequireNumber(s, "end_s", where, path);
      if (!(seg.end_s >= seg.start_s))
        throw InputError(fmt::format("{}: key '{}end_s': expected at least start_s ({}), found {}", where, path, seg.start_s, seg.end_s));
      auto road = s.find("road");
      if (road == s.end() || !road->is_string())
        throw InputError(fmt::format("{}: key '{}road': expected a string", where, path));
      seg.road = road->get<std::string>();
      if (s.contains("mu")) {
        seg.mu = RequireNumber(s, "mu", where, path);
        if (!InFrictionRange(seg.mu))
          throw InputError(fmt::format("{}: key '{}mu': expected a friction value in [{}, {}] (core/friction_range.h), found {}", where, path,
                                       kMuMin, kMuMax, seg.mu));
      }
      if (!m.segments.empty() && seg.start_s < m.segments.back().end_s)
        throw InputError(fmt::format("{}: key '{}start_s': segments must not overlap: {} is before the end of segments[{}] ({})", where, path,
                                     seg.start_s, i - 1, m.segments.back().end_s));
      m.segments.push_back(std::move(seg));
    }
  }
  if (auto it = j.find("source"); it != j.end()) m.source = *it;
  for (auto it = j.begin(); it != j.end(); ++it) {
    static const std::set<std::string> known = {"format", "name", "description", "sample_rate_hz", "samples",
                                                "vehicle", "segments", "source"};
    if (!known.count(it.key())) m.extra[it.key()] = it.value();
  }
  return m;
}

Json MetaToJson(const DatasetMeta& m, std::size_t rows) {
  Json j;
  j["format"] = kDatasetFormat;
  j["name"] = m.name;
  if (!m.description.empty()) j["description"] = m.description;
  if (m.sample_rate_hz) j["sample_rate_hz"] = *m.sample_rate_hz;
  j["samples"] = rows;
  j["vehicle"] = VehicleToJson(m.vehicle);
  Json segs = Json::array();
  for (const auto& s : m.segments) {
    Json o;
    o["start_s"] = s.start_s;
    o["end_s"] = s.end_s;
    o["road"] = s.road;
    if (!std::isnan(s.mu)) o["mu"] = s.mu;
    segs.push_back(std::move(o));
  }
  j["segments"] = std::move(segs);
  j["source"] = m.source;
  for (auto it = m.extra.begin(); it != m.extra.end(); ++it) j[it.key()] = it.value();
  return j;
}


}  // namespace

bool IsKnownColumn(const std::string& name) { return KnownColumns().count(name) > 0; }

int FormatNumber(double v, char* buf, int size) {
  if (std::isnan(v)) return 0;
  auto [ptr, ec] = std::to_chars(buf, buf + size, v);
  return ec == std::errc() ? static_cast<int>(ptr - buf) : 0;
}

nlohmann::ordered_json ParseJson(const std::string& text, const std::string& where) {
  // Nesting is limited while parsing (a deep document would overflow the
  // stack in the parser and later in every copy and dump of it).
  auto depth_limit = [&](int depth, Json::parse_event_t, Json&) {
    if (depth > kMaxJsonDepth) throw InputError(fmt::format("{}: JSON nested deeper than {} levels", where, kMaxJsonDepth));
    return true;
  };
  try {
    return Json::parse(text, depth_limit);
  } catch (const nlohmann::json::parse_error& e) {
    auto [line, col] = LineCol(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string msg = e.what();
    if (auto p = msg.find("error while parsing"); p != std::string::npos) msg = msg.substr(p);
    throw InputError(fmt::format("{}:{}:{}: invalid JSON: {}", where, line, col, msg));
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number out of range (1e999)
    throw InputError(fmt::format("{}: invalid JSON: {}", where, e.what()));
  }
}

DatasetMeta ReadMetadata(const std::string& json_path) {
  const Json j = ParseJson(ReadInputFile(json_path, kMaxMetadataJsonBytes, "a dataset's metadata"), json_path);
  try {
    return MetaFromJson(j, json_path);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", json_path, e.what()));
  }
}

Dataset ReadDataset(const std::string& stem_in, std::vector<std::string>* warnings) {
  const std::string stem = StemOf(stem_in);
  const std::string csv_path = stem + ".csv";
  const std::string json_path = stem + ".json";
  Dataset ds;
  ds.meta = ReadMetadata(json_path);
  if (warnings) {
    for (auto it = ds.meta.extra.begin(); it != ds.meta.extra.end(); ++it)
      warnings->push_back(fmt::format("{}: unknown key '{}' kept", json_path, it.key()));
  }

  std::ifstream in(csv_path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", csv_path));
  std::error_code size_ec;
  const auto file_size = std::filesystem::file_size(csv_path, size_ec);

  std::string line;
  std::size_t line_no = 0;
  bool header_seen = false;
  std::vector<std::string> names;
  std::vector<std::vector<double>*> cols;
  std::vector<int> positive_check;  // 1 where the column must be > 0
  std::vector<int> mu_check;        // 1 where the column is a friction value (true_mu_*): in the friction range or empty
  int t_index = -1;
  double last_t = -std::numeric_limits<double>::infinity();
  std::size_t bytes_read = 0;
  std::size_t rows = 0;
  bool reserved = false;

  bool ended = false;
  std::size_t data_bytes = 0;  // bytes of the data rows so far (comments and header excluded)
  while (true) {
    if (!ReadLine(in, line, &ended, csv_path, line_no + 1)) break;
    ++line_no;
    bytes_read += line.size() + 1;
    if (!ended) {
      if (line.find('\r') != std::string::npos)
        throw InputError(fmt::format("{}:{}: rows end with CR only (old Mac line ends); expected LF or CRLF", csv_path, line_no));
      throw InputError(fmt::format("{}:{}: file ends without a newline: truncated? expected every row to end with '\\n'",
                                   csv_path, line_no));
    }
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark is not part of the header
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!header_seen) {
      if (!line.empty() && line.front() == '#') {
        ds.comments.push_back(line.substr(1));
        continue;
      }
      // Header.
      std::set<std::string, std::less<>> seen;
      std::string_view rest(line);
      std::size_t col = 1;
      while (true) {
        auto comma = rest.find(',');
        std::string name(Trim(rest.substr(0, comma)));
        if (name.empty())
          throw InputError(fmt::format("{}:{}: header column {}: expected a column name, found an empty cell", csv_path, line_no, col));
        if (!seen.insert(name).second)
          throw InputError(fmt::format("{}:{}: header column {}: column '{}' appears twice", csv_path, line_no, col, Shown(name)));
        if (!IsCleanUtf8(name))
          throw InputError(fmt::format("{}:{}: header column {}: column name '{}' is not valid UTF-8 text", csv_path, line_no, col, Shown(name)));
        if (names.size() >= kMaxColumns)
          throw InputError(fmt::format("{}:{}: header: more than {} columns (the limit; docs/dataset-format.md)", csv_path, line_no, kMaxColumns));
        names.push_back(name);
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
        ++col;
      }
      for (const auto& n : names) ds.AddEmptyColumn(n);
      for (std::size_t i = 0; i < names.size(); ++i) {
        cols.push_back(&ds.mutable_column(i));
        const bool fz = names[i].rfind("fz_", 0) == 0 || names[i].rfind("true_fz_", 0) == 0;
        positive_check.push_back(fz ? 1 : 0);
        mu_check.push_back(names[i].rfind("true_mu_", 0) == 0 ? 1 : 0);
        if (names[i] == "t") t_index = static_cast<int>(i);
      }
      // Required columns.
      std::vector<std::string> missing;
      for (const char* req : {"t", "ax", "ay", "yaw_rate", "steer"})
        if (!ds.Has(req)) missing.push_back(req);
      bool all_omega = true;
      for (auto w : kWheelNames) all_omega = all_omega && ds.Has("omega_" + std::string(w));
      if (!ds.Has("vx") && !all_omega) missing.push_back("vx (or all four omega_*)");
      if (!missing.empty()) {
        std::string list;
        for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
        throw InputError(fmt::format("{}:{}: header: required column(s) missing: {}", csv_path, line_no, list));
      }
      if (warnings) {
        std::string unknown;
        for (const auto& n : names)
          if (!IsKnownColumn(n)) unknown += (unknown.empty() ? "" : ", ") + n;
        if (!unknown.empty()) warnings->push_back(fmt::format("{}: unknown columns kept: {}", csv_path, unknown));
      }
      header_seen = true;
      continue;
    }
    // Data row.
    if (line.empty()) throw InputError(fmt::format("{}:{}: empty line: expected {} cells", csv_path, line_no, names.size()));
    std::string_view rest(line);
    std::size_t c = 0;
    while (true) {
      auto comma = rest.find(',');
      std::string_view cell = rest.substr(0, comma);
      if (c >= names.size()) {
        std::size_t count = c + 1 + static_cast<std::size_t>(std::count(rest.begin(), rest.end(), ','));
        throw InputError(fmt::format("{}:{}: row has {} cells, expected {}", csv_path, line_no, count, names.size()));
      }
      double v;
      if (!ParseCell(cell, &v))
        throw InputError(fmt::format("{}:{}: column '{}': expected a number, found '{}'", csv_path, line_no, names[c], Shown(cell)));
      if (positive_check[c] && !(v > 0.0) && !std::isnan(v))
        throw InputError(fmt::format("{}:{}: column '{}': expected a positive vertical load, found '{}'", csv_path, line_no, names[c], Shown(Trim(cell))));
      if (mu_check[c] && !std::isnan(v) && !InFrictionRange(v))
        throw InputError(fmt::format("{}:{}: column '{}': expected a friction value in [{}, {}] (core/friction_range.h), found '{}'", csv_path,
                                     line_no, names[c], kMuMin, kMuMax, Shown(Trim(cell))));
      if (static_cast<int>(c) == t_index) {
        if (std::isnan(v)) throw InputError(fmt::format("{}:{}: column 't': expected a time, found an empty cell", csv_path, line_no));
        if (!(v > last_t))
          throw InputError(fmt::format("{}:{}: column 't': expected time strictly increasing (after {}), found '{}'", csv_path, line_no, last_t, Shown(Trim(cell))));
        last_t = v;
      }
      cols[c]->push_back(v);
      ++c;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (c != names.size()) throw InputError(fmt::format("{}:{}: row has {} cells, expected {}", csv_path, line_no, c, names.size()));
    ++rows;
    if (rows > kMaxDatasetRows)
      throw InputError(fmt::format("{}:{}: more than {} rows, the limit of a dataset (docs/dataset-format.md, \"Limits\")", csv_path, line_no,
                                   kMaxDatasetRows));
    data_bytes += line.size() + 1;
    // Reserve once from the size of the rest of the file over the bytes per
    // data row so far (comment lines do not count: a million of them before
    // the header made the estimate absurd), so the columns do not over-allocate.
    if (!reserved && rows == 256 && !size_ec && file_size > bytes_read) {
      const double per_row = static_cast<double>(data_bytes) / static_cast<double>(rows);
      const auto estimate = std::min<std::size_t>(
          static_cast<std::size_t>(static_cast<double>(file_size - bytes_read) / per_row * 1.02) + rows + 16, kMaxDatasetRows + 1);
      for (auto* col : cols) col->reserve(estimate);
      reserved = true;
    }
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", csv_path));
  if (!header_seen) throw InputError(fmt::format("{}:{}: expected a header row, found end of file", csv_path, line_no + 1));
  if (rows == 0) throw InputError(fmt::format("{}:{}: no data rows after the header (a dataset has at least one sample)", csv_path, line_no + 1));
  if (ds.meta.samples && *ds.meta.samples != rows)
    throw InputError(fmt::format("{}:{}: file has {} rows, expected {} (key 'samples' of {}): truncated?", csv_path, line_no, rows,
                                 *ds.meta.samples, json_path));
  return ds;
}

std::string MetadataToText(const DatasetMeta& meta, std::size_t rows) { return MetaToJson(meta, rows).dump(2) + "\n"; }

void WriteDataset(const Dataset& ds, const std::string& stem_in) {
  if (stem_in == "-") throw InputError("--out -: a dataset is two files (NAME.csv and NAME.json); give a stem DIR/NAME");
  const std::string stem = StemOf(stem_in);
  // Both files through the output helper (core/output.h): atomic replacement,
  // the system's reason on failure, no temporary left behind.
  OutputFile csv(stem + ".csv");
  OutputFile json(stem + ".json");
  std::string buf;
  buf.reserve(1 << 20);
  for (const auto& c : ds.comments) buf += "#" + c + "\n";
  for (std::size_t c = 0; c < ds.num_columns(); ++c) {
    if (c) buf += ',';
    buf += ds.names()[c];
  }
  buf += '\n';
  char num[64];
  const std::size_t n = ds.rows();
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < ds.num_columns(); ++c) {
      if (c) buf += ',';
      buf.append(num, static_cast<std::size_t>(FormatNumber(ds.column(c)[r], num, sizeof num)));
    }
    buf += '\n';
    if (buf.size() > (1 << 20) - 4096) {
      csv.Write(buf);
      buf.clear();
    }
  }
  csv.Write(buf);
  json.Write(MetadataToText(ds.meta, ds.rows()));
  csv.Commit();
  json.Commit();
}

}  // namespace mubench
