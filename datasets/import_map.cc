#include "datasets/import_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/input_file.h"
#include "core/vehicle_params.h"
#include "datasets/expression.h"
#include "datasets/shipped_maps.h"
#include "datasets/vehicle_presets.h"
#include "datasets/yaml_document.h"

namespace mubench {

namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

class MapContext {
 public:
  MapContext(const std::string& text, std::string path) : path_(std::move(path)) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
  }

  MapMark Mark(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {};
    return {m.line + 1, m.column + 1};
  }

  [[noreturn]] void Fail(const MapMark& m, const std::string& what) const {
    if (m.line > 0) throw InputError(fmt::format("{}:{}:{}: {}", path_, m.line, m.column, what));
    throw InputError(fmt::format("{}: {}", path_, what));
  }
  [[noreturn]] void Fail(const YAML::Node& n, const std::string& what) const { Fail(Mark(n), what); }

  // Where a scalar's text begins: one past the opening quote of a quoted scalar.
  MapMark TextMark(const YAML::Node& n) const {
    MapMark m = Mark(n);
    if (m.line > 0 && static_cast<std::size_t>(m.line) <= lines_.size()) {
      const std::string& l = lines_[static_cast<std::size_t>(m.line - 1)];
      const auto c = static_cast<std::size_t>(m.column - 1);
      if (c < l.size() && (l[c] == '"' || l[c] == '\'')) ++m.column;
    }
    return m;
  }

  double Number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, fmt::format("key '{}': expected a number", key));
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, fmt::format("key '{}': expected a number, found '{}'", key, n.Scalar()));
    }
    if (!std::isfinite(v)) Fail(n, fmt::format("key '{}': expected a finite number, found '{}'", key, n.Scalar()));
    return v;
  }

  double Positive(const YAML::Node& n, const std::string& key) const {
    const double v = Number(n, key);
    if (!(v > 0.0)) Fail(n, fmt::format("key '{}': expected a positive number, found {}", key, v));
    return v;
  }

  bool Bool(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, fmt::format("key '{}': expected true or false", key));
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, fmt::format("key '{}': expected true or false, found '{}'", key, n.Scalar()));
    }
  }

  std::string String(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, fmt::format("key '{}': expected a string", key));
    return n.Scalar();
  }

  // Visits the keys of a map, rejecting unknown and repeated ones.
  void Keys(const YAML::Node& map, const std::string& section, const std::vector<std::string>& valid,
            const std::function<void(const std::string&, const YAML::Node& key, const YAML::Node& value)>& fn) const {
    if (!map.IsMap()) Fail(map, fmt::format("key '{}': expected a map of keys ({})", section, Join(valid)));
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      const std::string full = section.empty() ? k : section + "." + k;
      if (std::find(valid.begin(), valid.end(), k) == valid.end())
        Fail(kv.first, fmt::format("unknown key '{}'; valid: {}", full, Join(valid)));
      if (!seen.insert(k).second) Fail(kv.first, fmt::format("key '{}' appears twice", full));
      fn(k, kv.first, kv.second);
    }
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> lines_;
};

// Parses an expression for its syntax; an error names the offending character.
void CheckExpression(const MapContext& ctx, const std::string& text, const MapMark& at, const std::string& key,
                     const std::map<std::string, double, std::less<>>& constants) {
  try {
    Expression::Parse(text, constants);
  } catch (const ExpressionSyntaxError& e) {
    MapMark m = at;
    if (m.line > 0 && text.find('\n') == std::string::npos) m.column += static_cast<int>(e.offset());
    ctx.Fail(m, fmt::format("key '{}': expression '{}': {} (at character {})", key, text, e.what(), e.offset() + 1));
  }
}

// expr: TEXT or [TEXT, TEXT, ...] (alternatives, the first the log can compute is used).
void Alternatives(const MapContext& ctx, const YAML::Node& n, const std::string& key, ColumnRule& rule,
                  const std::map<std::string, double, std::less<>>& constants) {
  auto one = [&](const YAML::Node& s, const std::string& k) {
    if (!s.IsScalar() || s.Scalar().empty())
      ctx.Fail(s, fmt::format("key '{}': expected an expression over the log's columns, e.g. Car.ay or \"`Speed (km/h)` / 3.6\"", k));
    rule.alternatives.push_back(s.Scalar());
    rule.marks.push_back(ctx.TextMark(s));
    CheckExpression(ctx, s.Scalar(), rule.marks.back(), k, constants);
  };
  if (n.IsSequence()) {
    if (n.size() == 0) ctx.Fail(n, fmt::format("key '{}': expected at least one expression", key));
    for (std::size_t i = 0; i < n.size(); ++i) one(n[i], fmt::format("{}[{}]", key, i));
  } else {
    one(n, key);
  }
}

// A column entry: EXPR, [EXPR, ...], or {expr:, scale:, sign:, flip:, optional:}.
ColumnRule ParseRule(const MapContext& ctx, const std::string& name, const YAML::Node& key_node, const YAML::Node& n,
                     const std::string& key, const std::map<std::string, double, std::less<>>& constants,
                     const std::vector<std::string>& extra_keys = {},
                     const std::function<void(const std::string&, const YAML::Node&)>& extra = nullptr) {
  ColumnRule rule;
  rule.key = key;
  rule.name = name;
  rule.mark = ctx.Mark(key_node);
  if (!n.IsMap()) {
    Alternatives(ctx, n, key, rule, constants);
    return rule;
  }
  std::vector<std::string> valid = {"expr", "scale", "sign", "flip", "optional"};
  valid.insert(valid.end(), extra_keys.begin(), extra_keys.end());
  bool has_sign = false, has_flip = false;
  ctx.Keys(n, key, valid, [&](const std::string& k, const YAML::Node& kn, const YAML::Node& v) {
    const std::string full = key + "." + k;
    if (k == "expr") {
      Alternatives(ctx, v, full, rule, constants);
    } else if (k == "scale") {
      rule.scale = ctx.Number(v, full);
      if (rule.scale == 0.0) ctx.Fail(v, fmt::format("key '{}': expected a non-zero factor", full));
    } else if (k == "sign") {
      const double s = ctx.Number(v, full);
      if (s != 1.0 && s != -1.0) ctx.Fail(v, fmt::format("key '{}': expected 1 or -1, found {}", full, v.Scalar()));
      if (has_flip) ctx.Fail(kn, fmt::format("key '{}': give sign or flip, not both", full));
      rule.sign *= s;
      has_sign = true;
    } else if (k == "flip") {
      if (has_sign) ctx.Fail(kn, fmt::format("key '{}': give sign or flip, not both", full));
      if (ctx.Bool(v, full)) rule.sign *= -1.0;
      has_flip = true;
    } else if (k == "optional") {
      rule.optional = ctx.Bool(v, full);
    } else {
      extra(k, v);
    }
  });
  return rule;
}

const std::vector<std::string>& VehicleKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    const auto j = VehicleToJson(VehicleParams{});
    for (auto it = j.begin(); it != j.end(); ++it) out.push_back(it.key());
    return out;
  }();
  return keys;
}

}  // namespace

ImportMap ParseImportMap(const std::string& text, const std::string& path,
                         const std::vector<std::pair<std::string, double>>& constant_overrides, const std::string& where) {
  MapContext ctx(text, path);
  const YAML::Node root = LoadYamlDocument(text, path);
  if (!root.IsMap()) throw InputError(fmt::format("{}: expected a map of keys at the top level (docs/import.md)", path));
  ImportMap map;
  map.path = path;
  map.name = std::filesystem::path(path).stem().string();

  // Constants first: every expression may use them, wherever it stands.
  if (const YAML::Node c = root["constants"]) {
    if (!c.IsMap()) ctx.Fail(c, "key 'constants': expected a map NAME: NUMBER");
    for (const auto& kv : c) {
      const std::string k = kv.first.Scalar();
      const std::string full = "constants." + k;
      bool ok = !k.empty() && (std::isalpha(static_cast<unsigned char>(k[0])) || k[0] == '_');
      for (char ch : k) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.');
      if (!ok || k.back() == '.') ctx.Fail(kv.first, fmt::format("key '{}': a constant's name is a bare name ([A-Za-z_][A-Za-z0-9_.]*)", full));
      if (map.constants.count(k)) ctx.Fail(kv.first, fmt::format("key '{}' appears twice", full));
      map.constants[k] = ctx.Number(kv.second, full);
    }
  }
  for (const auto& [k, v] : constant_overrides) {
    if (!map.constants.count(k)) {
      std::vector<std::string> names;
      for (const auto& [n, x] : map.constants) names.push_back(n);
      throw InputError(fmt::format("{} {}: {} has no constant '{}'; its constants: {}", where, k, path, k,
                                   names.empty() ? "(none)" : Join(names)));
    }
    map.constants[k] = v;
  }

  const std::vector<std::string> top = {"format", "name", "description", "csv", "time", "resample", "constants",
                                        "columns", "vehicle", "vehicle_preset", "segments"};
  bool has_time = false, has_columns = false;
  ctx.Keys(root, "", top, [&](const std::string& k, const YAML::Node& kn, const YAML::Node& v) {
    if (k == "format") {
      if (ctx.String(v, k) != kImportMapFormat)
        ctx.Fail(v, fmt::format("key 'format': expected \"{}\", found \"{}\"", kImportMapFormat, v.Scalar()));
    } else if (k == "name") {
      map.name = ctx.String(v, k);
    } else if (k == "description") {
      map.description = ctx.String(v, k);
    } else if (k == "csv") {
      ctx.Keys(v, "csv", {"delimiter", "decimal", "units_row", "skip_lines", "empty_cells"},
               [&](const std::string& ck, const YAML::Node&, const YAML::Node& cv) {
                 const std::string full = "csv." + ck;
                 const std::string s = ctx.String(cv, full);
                 if (ck == "delimiter") {
                   if (s == "auto") map.delimiter = 0;
                   else if (s == "," || s == ";" || s == "|" || s == " ") map.delimiter = s[0];
                   else if (s == "\t" || s == "\\t" || s == "tab") map.delimiter = '\t';
                   else ctx.Fail(cv, fmt::format("key '{}': expected auto, \",\", \";\", \"\\t\", \" \" or \"|\", found '{}'", full, s));
                 } else if (ck == "decimal") {
                   if (s != "." && s != ",") ctx.Fail(cv, fmt::format("key '{}': expected \".\" or \",\", found '{}'", full, s));
                   map.decimal = s[0];
                 } else if (ck == "units_row") {
                   if (s == "auto") map.units_row = ImportMap::UnitsRow::kAuto;
                   else map.units_row = ctx.Bool(cv, full) ? ImportMap::UnitsRow::kYes : ImportMap::UnitsRow::kNo;
                 } else if (ck == "skip_lines") {
                   const double n = ctx.Number(cv, full);
                   if (!(n >= 0.0) || n != std::floor(n) || n > 1e6)
                     ctx.Fail(cv, fmt::format("key '{}': expected a whole number of lines, found {}", full, s));
                   map.skip_lines = static_cast<std::size_t>(n);
                 } else {
                   if (s != "error" && s != "keep") ctx.Fail(cv, fmt::format("key '{}': expected error or keep, found '{}'", full, s));
                   map.keep_empty_cells = s == "keep";
                 }
               });
      if (map.delimiter != 0 && map.delimiter == map.decimal)
        ctx.Fail(v, "key 'csv.decimal': the decimal mark cannot be the delimiter");
    } else if (k == "time") {
      has_time = true;
      map.time_mark = ctx.Mark(kn);
      std::optional<double> rate;
      std::optional<double> start;
      ColumnRule rule = ParseRule(ctx, "t", kn, v, "time", map.constants, {"rate_hz", "start_s", "zero"},
                                  [&](const std::string& tk, const YAML::Node& tv) {
                                    if (tk == "rate_hz") rate = ctx.Positive(tv, "time.rate_hz");
                                    else if (tk == "start_s") start = ctx.Number(tv, "time.start_s");
                                    else map.time_zero = ctx.Bool(tv, "time.zero");
                                  });
      if (rule.optional) ctx.Fail(kn, "key 'time.optional': time is never optional");
      if (rate && !rule.alternatives.empty()) ctx.Fail(kn, "key 'time': give expr (a time column) or rate_hz (a fixed rate), not both");
      if (!rate && rule.alternatives.empty())
        ctx.Fail(kn, "key 'time': expected expr (a time column, e.g. time: Time) or rate_hz (a fixed rate)");
      if (start && !rate) ctx.Fail(kn, "key 'time.start_s': only with rate_hz");
      if (rate) {
        map.time_rate_hz = *rate;
        map.time_start_s = start.value_or(0.0);
      } else {
        map.time = std::move(rule);
      }
    } else if (k == "resample") {
      map.resample_mark = ctx.Mark(kn);
      Resampler::Options o;
      bool has_rate = false;
      ctx.Keys(v, "resample", {"rate_hz", "passband", "stopband", "attenuation_db"},
               [&](const std::string& rk, const YAML::Node&, const YAML::Node& rv) {
                 const std::string full = "resample." + rk;
                 if (rk == "rate_hz") {
                   o.rate_hz = ctx.Positive(rv, full);
                   has_rate = true;
                 } else if (rk == "passband") {
                   o.passband_fraction = ctx.Positive(rv, full);
                 } else if (rk == "stopband") {
                   o.stopband_fraction = ctx.Positive(rv, full);
                 } else {
                   o.attenuation_db = ctx.Positive(rv, full);
                 }
               });
      if (!has_rate) ctx.Fail(kn, "key 'resample.rate_hz': required key is missing (the output rate, Hz)");
      if (!(o.passband_fraction < o.stopband_fraction))
        ctx.Fail(kn, fmt::format("key 'resample.passband': expected less than the stopband ({}), found {}", o.stopband_fraction,
                                 o.passband_fraction));
      if (!(o.stopband_fraction <= 2.0))
        ctx.Fail(kn, fmt::format("key 'resample.stopband': expected at most 2 (fractions of the new Nyquist), found {}", o.stopband_fraction));
      if (!(o.attenuation_db >= 20.0 && o.attenuation_db <= 200.0))
        ctx.Fail(kn, fmt::format("key 'resample.attenuation_db': expected a number in [20, 200], found {}", o.attenuation_db));
      map.resample = o;
    } else if (k == "constants") {
      // read above
    } else if (k == "columns") {
      has_columns = true;
      if (!v.IsMap()) ctx.Fail(v, "key 'columns': expected a map DATASET_COLUMN: EXPRESSION (docs/import.md)");
      std::set<std::string> seen;
      for (const auto& kv : v) {
        const std::string name = kv.first.Scalar();
        const std::string full = "columns." + name;
        if (name.empty()) ctx.Fail(kv.first, "key 'columns': a column needs a name");
        if (name == "t") ctx.Fail(kv.first, "key 'columns.t': the time column comes from the key 'time'");
        if (!seen.insert(name).second) ctx.Fail(kv.first, fmt::format("key '{}' appears twice", full));
        for (char ch : name)
          if (ch == ',' || ch == '"' || static_cast<unsigned char>(ch) < 0x20)
            ctx.Fail(kv.first, fmt::format("key '{}': a dataset column's name cannot hold commas, quotes or control characters", full));
        map.columns.push_back(ParseRule(ctx, name, kv.first, kv.second, full, map.constants));
        if (map.columns.back().alternatives.empty())
          ctx.Fail(kv.second, fmt::format("key '{}': expected 'expr' (an expression over the log's columns, or a list of them)", full));
      }
    } else if (k == "vehicle") {
      const auto& valid = VehicleKeys();
      ctx.Keys(v, "vehicle", valid, [&](const std::string& vk, const YAML::Node& vkn, const YAML::Node& vv) {
        map.vehicle.emplace_back(vk, ctx.Positive(vv, "vehicle." + vk));
        map.vehicle_marks.push_back(ctx.Mark(vkn));
      });
    } else if (k == "vehicle_preset") {
      map.vehicle_preset = ctx.String(v, k);
      map.vehicle_preset_mark = ctx.Mark(v);
      try {
        GetVehiclePreset(map.vehicle_preset, "key 'vehicle_preset'");
      } catch (const InputError& e) {
        ctx.Fail(v, e.what());
      }
    } else if (k == "segments") {
      if (!v.IsSequence()) ctx.Fail(v, "key 'segments': expected a list of {start_s, end_s, road, mu}");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string sk = fmt::format("segments[{}]", i);
        Segment seg;
        seg.end_s = std::numeric_limits<double>::infinity();
        bool has_road = false;
        ctx.Keys(v[i], sk, {"start_s", "end_s", "road", "mu"}, [&](const std::string& f, const YAML::Node&, const YAML::Node& fv) {
          const std::string full = sk + "." + f;
          if (f == "start_s") seg.start_s = ctx.Number(fv, full);
          else if (f == "end_s") seg.end_s = ctx.Number(fv, full);
          else if (f == "road") {
            seg.road = ctx.String(fv, full);
            has_road = true;
          } else {
            seg.mu = ctx.Number(fv, full);
            if (!(seg.mu >= 0.0)) ctx.Fail(fv, fmt::format("key '{}': expected a non-negative friction, found {}", full, seg.mu));
          }
        });
        if (!has_road) ctx.Fail(v[i], fmt::format("key '{}.road': required key is missing (dry, wet, snow, ice or free text)", sk));
        if (!(seg.end_s >= seg.start_s))
          ctx.Fail(v[i], fmt::format("key '{}.end_s': expected at least start_s ({}), found {}", sk, seg.start_s, seg.end_s));
        map.segments.push_back(std::move(seg));
      }
    }
  });
  if (!has_time) throw InputError(fmt::format("{}: key 'time': required key is missing (time: COLUMN, or time: {{rate_hz: HZ}})", path));
  if (!has_columns) throw InputError(fmt::format("{}: key 'columns': required key is missing", path));

  // The dataset format's required columns (dataset-format.md): a map that cannot make them is wrong.
  auto find = [&](const std::string& n) -> const ColumnRule* {
    for (const auto& r : map.columns)
      if (r.name == n) return &r;
    return nullptr;
  };
  for (const char* req : {"ax", "ay", "yaw_rate", "steer"}) {
    const ColumnRule* r = find(req);
    if (!r) throw InputError(fmt::format("{}: key 'columns.{}': required key is missing (dataset-format.md requires t, ax, ay, "
                                         "yaw_rate, steer, and vx or all four omega_*)", path, req));
    if (r->optional) ctx.Fail(r->mark, fmt::format("key '{}.optional': '{}' is a required column of the dataset format", r->key, req));
  }
  const ColumnRule* vx = find("vx");
  bool omega = true;
  for (const char* w : {"omega_fl", "omega_fr", "omega_rl", "omega_rr"}) omega = omega && find(w) && !find(w)->optional;
  if (!omega && (!vx || vx->optional)) {
    if (vx) ctx.Fail(vx->mark, "key 'columns.vx.optional': vx is required unless all four omega_* are given and not optional");
    throw InputError(fmt::format("{}: key 'columns.vx': required key is missing (or all four omega_*)", path));
  }
  return map;
}

std::vector<std::string> ShippedMapNames() {
  std::vector<std::string> out;
  for (const auto& [name, text] : ShippedMapTable()) out.emplace_back(name);
  return out;
}

const char* FindShippedMap(const std::string& name) {
  for (const auto& [n, text] : ShippedMapTable())
    if (name == n) return text;
  return nullptr;
}

std::string LoadImportMapText(const std::string& name_or_path, std::string* path) {
  const bool looks_like_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".yaml") ||
                               name_or_path.ends_with(".yml");
  std::error_code ec;
  if (looks_like_path || std::filesystem::is_regular_file(name_or_path, ec)) {
    std::ifstream in(name_or_path, std::ios::binary);
    if (!in || std::filesystem::is_directory(name_or_path, ec))
      throw InputError(fmt::format("--map {}: cannot open file (shipped maps: {})", name_or_path, Join(ShippedMapNames())));
    std::string text = ReadInputFile(name_or_path, kMaxYamlBytes, "an import map");
    *path = name_or_path;
    return text;
  }
  if (const char* text = FindShippedMap(name_or_path)) {
    *path = fmt::format("maps/{}.yaml", name_or_path);
    return text;
  }
  throw InputError(fmt::format("--map: unknown map '{}': neither a file nor a shipped map; shipped: {}", name_or_path,
                               Join(ShippedMapNames())));
}

}  // namespace mubench
