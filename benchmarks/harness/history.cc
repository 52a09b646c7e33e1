#include "benchmarks/harness/history.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/sha256.h"
#include "core/error.h"
#include "core/text_escape.h"

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

// A tiny RAII layer over the SQLite C API: every value is a bound parameter,
// never text spliced into SQL.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::string& where) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) Fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& Bind(int i, const std::string& v) {
    Check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& Bind(int i, std::int64_t v) {
    Check(sqlite3_bind_int64(s_, i, v));
    return *this;
  }
  Stmt& Bind(int i, double v) {
    Check(std::isnan(v) ? sqlite3_bind_null(s_, i) : sqlite3_bind_double(s_, i, v));
    return *this;
  }
  Stmt& BindNull(int i) {
    Check(sqlite3_bind_null(s_, i));
    return *this;
  }
  /// true while there is a row.
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
    return false;
  }
  void Run() {
    while (Step()) {
    }
    Reset();
  }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string Text(int c) const {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s_, c))) : std::string();
  }
  std::int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }
  double Real(int c) const { return sqlite3_column_double(s_, c); }
  bool Null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) Fail("bind");
  }
  [[noreturn]] void Fail(const char* what) {
    throw InputError(fmt::format("{}: database {} failed: {}", where_, what, sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string where_;
};

void Exec(sqlite3* db, const char* sql, const std::string& where) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw InputError(fmt::format("{}: {}", where, msg));
  }
}

// Schema version 1 (docs/history.md).
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs(
  id INTEGER PRIMARY KEY,
  content_hash TEXT NOT NULL UNIQUE,
  suite TEXT NOT NULL,
  schema TEXT NOT NULL,
  schema_major INTEGER NOT NULL,
  score_version TEXT NOT NULL,
  score_major INTEGER NOT NULL,
  git_commit TEXT NOT NULL,
  commit_date TEXT,
  run_date TEXT,
  host TEXT,
  build_type TEXT,
  compiler TEXT,
  reference_workload_ns REAL,
  job_count INTEGER NOT NULL,
  source TEXT,
  added_at TEXT NOT NULL);
CREATE TABLE jobs(
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  job INTEGER NOT NULL,
  dataset TEXT NOT NULL,
  force TEXT NOT NULL,
  estimator TEXT NOT NULL,
  wheel TEXT NOT NULL,
  PRIMARY KEY(run_id, job));
CREATE TABLE metrics(
  run_id INTEGER NOT NULL,
  job INTEGER NOT NULL,
  segment INTEGER NOT NULL,
  road TEXT,
  metric TEXT NOT NULL,
  value REAL,
  PRIMARY KEY(run_id, job, segment, metric),
  FOREIGN KEY(run_id, job) REFERENCES jobs(run_id, job) ON DELETE CASCADE);
CREATE INDEX jobs_by_estimator ON jobs(estimator, force);
CREATE INDEX metrics_by_name ON metrics(metric, segment);
)sql";

std::string UtcNow() {
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return date;
}

int MajorOf(const std::string& version) {
  const std::string m = VersionMajor(version);
  return m.empty() ? -1 : std::stoi(m);
}

std::string StrOr(const J& obj, const char* key) {
  return obj.is_object() && obj.contains(key) && obj[key].is_string() ? obj[key].get<std::string>() : std::string();
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

}  // namespace

struct HistoryDb::Impl {
  sqlite3* db = nullptr;
  ~Impl() {
    if (db) sqlite3_close(db);
  }
};

HistoryDb::HistoryDb(const std::string& path, Mode mode) : impl_(std::make_unique<Impl>()), path_(path) {
  struct stat st{};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && !S_ISREG(st.st_mode)) throw InputError(fmt::format("{}: not a regular file (a history database is one SQLite file)", path));
  if (!exists && mode == Mode::kReadOnly)
    throw InputError(fmt::format("{}: no history database here (add a run first: mubench history add RESULTS.json --db {})", path, path));
  const int flags = mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &impl_->db, flags, nullptr) != SQLITE_OK)
    throw InputError(fmt::format("{}: cannot open the history database: {}", path, impl_->db ? sqlite3_errmsg(impl_->db) : "out of memory"));
  sqlite3* db = impl_->db;
  sqlite3_busy_timeout(db, 10000);  // another mubench adding a run: wait for it
  sqlite3_extended_result_codes(db, 1);
  // The first read tells a database from another file ("file is not a database").
  int version = 0;
  std::int64_t tables = 0;
  try {
    Stmt s(db, "PRAGMA user_version", path);
    if (s.Step()) version = static_cast<int>(s.Int(0));
  } catch (const InputError&) {
    if ((sqlite3_errcode(db) & 0xff) == SQLITE_BUSY || (sqlite3_errcode(db) & 0xff) == SQLITE_LOCKED)
      throw InputError(fmt::format("{}: the history database is locked by another process (waited 10 s): {}", path, sqlite3_errmsg(db)));
    throw InputError(fmt::format("{}: not a history database ({})", path, sqlite3_errmsg(db)));
  }
  {
    Stmt s(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table'", path);
    if (s.Step()) tables = s.Int(0);
  }
  if (version > kHistorySchemaVersion)
    throw InputError(fmt::format("{}: history schema version {} is newer than this mubench reads ({}); use a newer mubench", path, version,
                                 kHistorySchemaVersion));
  if (version == 0) {
    if (tables > 0) throw InputError(fmt::format("{}: an SQLite database, but not a mubench history (no schema version)", path));
    if (mode == Mode::kReadOnly) throw InputError(fmt::format("{}: an empty database, not a mubench history", path));
    Exec(db, "BEGIN IMMEDIATE", path);
    try {
      // Another mubench may have created the schema while this one waited for
      // the write lock: read the version again inside the transaction.
      std::int64_t now = 0;
      {
        Stmt again(db, "PRAGMA user_version", path);
        if (again.Step()) now = again.Int(0);
      }
      if (now > 0) {
        Exec(db, "COMMIT", path);
        Exec(db, "PRAGMA foreign_keys = ON", path);
        return;
      }
      Exec(db, kSchemaSql, path);
      Stmt m(db, "INSERT INTO meta(key, value) VALUES (?1, ?2)", path);
      m.Bind(1, std::string("application")).Bind(2, std::string("mubench.history")).Run();
      m.Bind(1, std::string("schema_version")).Bind(2, std::to_string(kHistorySchemaVersion)).Run();
      m.Bind(1, std::string("created_at")).Bind(2, UtcNow()).Run();
      Exec(db, fmt::format("PRAGMA user_version = {}", kHistorySchemaVersion).c_str(), path);  // a constant, not data
      Exec(db, "COMMIT", path);
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  } else {
    Stmt s(db, "SELECT value FROM meta WHERE key = 'application'", path);
    if (!s.Step() || s.Text(0) != "mubench.history")
      throw InputError(fmt::format("{}: an SQLite database, but not a mubench history (meta.application)", path));
  }
  Exec(db, "PRAGMA foreign_keys = ON", path);
}

HistoryDb::~HistoryDb() = default;

std::string ResultsContentHash(const J& results) {
  // nlohmann::json keeps its keys sorted: its compact dump is canonical.
  const nlohmann::json canonical = nlohmann::json::parse(results.dump());
  return Sha256Hex(canonical.dump());
}

HistoryDb::Added HistoryDb::Add(const J& r, const std::string& source, const std::string& commit_override) {
  sqlite3* db = impl_->db;
  Added out;
  out.hash = ResultsContentHash(r);
  Exec(db, "BEGIN IMMEDIATE", path_);
  try {
    {
      Stmt s(db, "SELECT id FROM runs WHERE content_hash = ?1", path_);
      s.Bind(1, out.hash);
      if (s.Step()) {
        out.run_id = s.Int(0);
        s.Reset();
        Exec(db, "ROLLBACK", path_);
        return out;
      }
    }
    const J& prov = r["provenance"];
    const std::string schema = r["schema"].get<std::string>(), score = r["score_version"].get<std::string>();
    {
      Stmt s(db,
             "INSERT INTO runs(content_hash, suite, schema, schema_major, score_version, score_major, git_commit, commit_date, run_date, "
             "host, build_type, compiler, reference_workload_ns, job_count, source, added_at) "
             "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)",
             path_);
      auto text_or_null = [&](int i, const std::string& v) {
        if (v.empty()) s.BindNull(i);
        else s.Bind(i, v);
      };
      s.Bind(1, out.hash).Bind(2, r["suite"].get<std::string>()).Bind(3, schema).Bind(4, std::int64_t{MajorOf(schema)});
      s.Bind(5, score).Bind(6, std::int64_t{MajorOf(score)});
      const std::string commit = commit_override.empty() ? StrOr(prov, "git_commit") : commit_override;
      s.Bind(7, commit.empty() ? std::string("unknown") : commit);
      text_or_null(8, StrOr(prov, "git_commit_date"));
      text_or_null(9, StrOr(prov, "date"));
      text_or_null(10, StrOr(prov, "host"));
      text_or_null(11, StrOr(prov, "build_type"));
      text_or_null(12, StrOr(prov, "compiler"));
      s.Bind(13, r["reference_workload_ns"].get<double>());
      s.Bind(14, static_cast<std::int64_t>(r["jobs"].size()));
      s.Bind(15, source).Bind(16, UtcNow());
      s.Run();
      out.run_id = sqlite3_last_insert_rowid(db);
    }
    Stmt job(db, "INSERT INTO jobs(run_id, job, dataset, force, estimator, wheel) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", path_);
    Stmt metric(db, "INSERT INTO metrics(run_id, job, segment, road, metric, value) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", path_);
    auto put = [&](std::int64_t ji, std::int64_t segment, const std::string& road, const std::string& name, const J& v) {
      if (!v.is_number() && !v.is_null()) return;
      metric.Bind(1, out.run_id).Bind(2, ji).Bind(3, segment);
      if (segment < 0) metric.BindNull(4);
      else metric.Bind(4, road);
      metric.Bind(5, name);
      if (v.is_null()) metric.BindNull(6);
      else metric.Bind(6, v.get<double>());
      metric.Run();
      ++out.values;
    };
    const J& jobs = r["jobs"];
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const J& j = jobs[i];
      const auto ji = static_cast<std::int64_t>(i);
      job.Bind(1, out.run_id).Bind(2, ji).Bind(3, j["dataset"].get<std::string>()).Bind(4, j["force"].get<std::string>());
      job.Bind(5, j["estimator"].get<std::string>()).Bind(6, j["wheel"].get<std::string>()).Run();
      // Every number of the job: its metrics, timing summaries, and the
      // numbers of its nested objects (road, conformance) as "object.key";
      // per segment the segment's metrics.
      for (const auto& [k, v] : j.items()) {
        if (k == "timing" || k == "series" || k == "segments") continue;
        if (v.is_object()) {
          for (const auto& [k2, v2] : v.items()) put(ji, -1, "", fmt::format("{}.{}", k, k2), v2);
        } else {
          put(ji, -1, "", k, v);
        }
      }
      if (j.contains("segments") && j["segments"].is_array())
        for (std::size_t s = 0; s < j["segments"].size(); ++s) {
          const J& seg = j["segments"][s];
          if (!seg.is_object()) continue;
          const std::string road = StrOr(seg, "road");
          for (const auto& [k, v] : seg.items()) put(ji, static_cast<std::int64_t>(s), road, k, v);
        }
    }
    out.jobs = jobs.size();
    Exec(db, "COMMIT", path_);
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  out.added = true;
  return out;
}

std::vector<HistoryRun> HistoryDb::Runs(const std::string& suite) const {
  Stmt s(impl_->db,
         "SELECT id, content_hash, suite, schema, schema_major, score_version, score_major, git_commit, commit_date, run_date, host, "
         "build_type, reference_workload_ns, job_count FROM runs WHERE (?1 IS NULL OR suite = ?1) ORDER BY id",
         path_);
  if (suite.empty()) s.BindNull(1);
  else s.Bind(1, suite);
  std::vector<HistoryRun> runs;
  while (s.Step()) {
    HistoryRun h;
    h.id = s.Int(0);
    h.hash = s.Text(1);
    h.suite = s.Text(2);
    h.schema = s.Text(3);
    h.schema_major = static_cast<int>(s.Int(4));
    h.score_version = s.Text(5);
    h.score_major = static_cast<int>(s.Int(6));
    h.commit = s.Text(7);
    h.commit_date = s.Text(8);
    h.run_date = s.Text(9);
    h.host = s.Text(10);
    h.build_type = s.Text(11);
    h.reference_workload_ns = s.Real(12);
    h.jobs = s.Int(13);
    runs.push_back(std::move(h));
  }
  return runs;
}

std::vector<HistoryJobValue> HistoryDb::JobValues(const std::vector<std::string>& metrics) const {
  Stmt s(impl_->db,
         "SELECT m.run_id, j.dataset, j.force, j.estimator, j.wheel, m.metric, m.value FROM metrics m "
         "JOIN jobs j ON j.run_id = m.run_id AND j.job = m.job WHERE m.segment = -1 AND m.metric = ?1 AND m.value IS NOT NULL "
         "ORDER BY m.run_id, m.job",
         path_);
  std::vector<HistoryJobValue> out;
  for (const auto& name : metrics) {
    s.Bind(1, name);
    while (s.Step()) out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), s.Text(5), s.Real(6)});
    s.Reset();
  }
  return out;
}

std::vector<HistoryMean> HistoryDb::Means(const std::string& metric, const std::string& estimator, const std::string& suite) const {
  Stmt s(impl_->db,
         "SELECT m.run_id, j.estimator, j.force, avg(m.value), count(m.value) FROM metrics m "
         "JOIN jobs j ON j.run_id = m.run_id AND j.job = m.job JOIN runs r ON r.id = m.run_id "
         "WHERE m.segment = -1 AND m.metric = ?1 AND m.value IS NOT NULL AND (?2 IS NULL OR j.estimator = ?2) AND (?3 IS NULL OR r.suite = ?3) "
         "GROUP BY m.run_id, j.estimator, j.force ORDER BY m.run_id, j.estimator, j.force",
         path_);
  s.Bind(1, metric);
  if (estimator.empty()) s.BindNull(2);
  else s.Bind(2, estimator);
  if (suite.empty()) s.BindNull(3);
  else s.Bind(3, suite);
  std::vector<HistoryMean> out;
  while (s.Step()) out.push_back({s.Int(0), s.Text(1), s.Text(2), s.Real(3), static_cast<int>(s.Int(4))});
  return out;
}

std::vector<std::string> GitTopoOrder() {
  std::vector<std::string> out;
  std::FILE* p = ::popen("git rev-list --topo-order HEAD 2>/dev/null", "r");
  if (!p) return out;
  char line[128];
  while (std::fgets(line, sizeof line, p)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    if (!s.empty()) out.push_back(s);
  }
  if (::pclose(p) != 0) out.clear();
  return out;
}

std::vector<HistoryRun> OrderRuns(std::vector<HistoryRun> runs, const std::vector<std::string>& topo) {
  // Position in the topological order (0 = oldest), matched by prefix.
  std::map<std::string, std::size_t> pos;
  bool all_found = !topo.empty();
  for (const auto& r : runs) {
    if (pos.count(r.commit)) continue;
    bool found = false;
    // A build of a changed tree ("HASH-dirty") sits at its commit.
    const std::string hash = r.commit.ends_with("-dirty") ? r.commit.substr(0, r.commit.size() - 6) : r.commit;
    if (hash.size() >= 4)
      for (std::size_t i = 0; i < topo.size(); ++i)
        if (topo[i].compare(0, hash.size(), hash) == 0) {
          pos[r.commit] = topo.size() - 1 - i;
          found = true;
          break;
        }
    all_found = all_found && found;
  }
  auto date = [](const HistoryRun& r) { return r.commit_date.empty() ? r.run_date : r.commit_date; };
  std::stable_sort(runs.begin(), runs.end(), [&](const HistoryRun& a, const HistoryRun& b) {
    if (all_found && pos.at(a.commit) != pos.at(b.commit)) return pos.at(a.commit) < pos.at(b.commit);
    if (!all_found && date(a) != date(b)) return date(a) < date(b);
    return std::tie(a.run_date, a.id) < std::tie(b.run_date, b.id);
  });
  return runs;
}

std::vector<std::size_t> StepSegments(const std::vector<double>& y, double penalty) {
  const std::size_t n = y.size();
  if (n == 0) return {};
  // cost[i][j]: L1 cost of one segment y[i..j] about its median.
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      const std::vector<double> seg(y.begin() + static_cast<std::ptrdiff_t>(i), y.begin() + static_cast<std::ptrdiff_t>(j + 1));
      const double m = Median(seg);
      double c = 0;
      for (double v : seg) c += std::abs(v - m);
      cost[i][j] = c;
    }
  // best[j]: the least cost of y[0..j-1]; from[j]: the start of its last segment.
  std::vector<double> best(n + 1, 0.0);
  std::vector<std::size_t> from(n + 1, 0);
  for (std::size_t j = 1; j <= n; ++j) {
    best[j] = cost[0][j - 1];
    from[j] = 0;
    for (std::size_t i = 1; i < j; ++i) {
      const double c = best[i] + penalty + cost[i][j - 1];
      if (c < best[j] - 1e-12) best[j] = c, from[j] = i;
    }
  }
  std::vector<std::size_t> starts;
  for (std::size_t j = n; j > 0; j = from[j]) {
    starts.push_back(from[j]);
    if (from[j] == 0) break;
  }
  std::reverse(starts.begin(), starts.end());
  return starts;
}

StepChange DetectStep(const std::vector<double>& y, const StepRule& rule) {
  StepChange out;
  if (y.size() < 2) return out;
  std::vector<double> diffs;
  for (std::size_t i = 1; i < y.size(); ++i) diffs.push_back(std::abs(y[i] - y[i - 1]));
  out.noise = diffs.size() >= 3 ? 1.4826 * Median(diffs) / std::sqrt(2.0) : 0.0;
  const double level = std::abs(Median(y));
  const double tol_at_level = rule.relative ? rule.tolerance * level : rule.tolerance;
  out.penalty = tol_at_level + 4 * out.noise;
  const auto starts = StepSegments(y, out.penalty);
  if (starts.size() < 2) return out;
  // Before: the nearest earlier segment of two or more points (a one-point
  // segment between two others is an outlier, not a level), else the previous one.
  const std::size_t c = starts.back();
  std::size_t k = starts.size() - 2;
  for (std::size_t i = starts.size() - 1; i-- > 0;)
    if (starts[i + 1] - starts[i] >= 2) {
      k = i;
      break;
    }
  out.index = c;
  out.before = Median(std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(starts[k]), y.begin() + static_cast<std::ptrdiff_t>(starts[k + 1])));
  out.after = Median(std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(c), y.end()));
  if (rule.recent > 0 && c + rule.recent < y.size()) return out;
  const double tol = rule.relative ? rule.tolerance * std::abs(out.before) : rule.tolerance;
  if (!(std::abs(out.after - out.before) > tol)) return out;
  out.found = true;
  out.regression = rule.higher_is_better ? out.after < out.before : out.after > out.before;
  return out;
}

HistoryCheckResult CheckHistory(const HistoryDb& db, const std::vector<std::string>& topo) {
  struct Checked {
    const char* metric;
    StepRule rule;
  };
  // The gate's absolute tolerances for the accuracy metrics; 5 % for time.
  const GateTolerances gate;
  const std::vector<Checked> checked = {{key::kScore, {gate.score, false, true, 5}},
                                        {key::kMae, {gate.mae, false, false, 5}},
                                        {key::kBoundAboveTruth, {gate.bound_above_truth, false, false, 5}},
                                        {"per_sample_ns", {0.05, true, false, 5}}};
  const auto runs = OrderRuns(db.Runs(), topo);
  std::map<std::int64_t, const HistoryRun*> by_id;
  std::map<std::int64_t, std::size_t> order;
  for (std::size_t i = 0; i < runs.size(); ++i) by_id[runs[i].id] = &runs[i], order[runs[i].id] = i;
  std::vector<std::string> names;
  for (const auto& c : checked) names.push_back(c.metric);
  // Series key: suite, majors, job, metric -> per commit (in run order) the values of its runs.
  using Key = std::tuple<std::string, int, int, std::string, std::string, std::string, std::string, std::string>;
  std::map<Key, std::vector<std::pair<std::size_t, double>>> series;
  for (const auto& v : db.JobValues(names)) {
    const HistoryRun& r = *by_id.at(v.run_id);
    double value = v.value;
    if (v.metric == "per_sample_ns") {  // as a ratio to the run's reference workload, as the gate compares times
      if (!(r.reference_workload_ns > 0)) continue;
      value /= r.reference_workload_ns;
    }
    series[{r.suite, r.schema_major, r.score_major, v.estimator, v.force, v.dataset, v.wheel, v.metric}].push_back({order.at(v.run_id), value});
  }
  HistoryCheckResult out;
  std::set<std::pair<std::string, std::string>> pairs;  // consecutive commits some series compared
  std::string regressions, improvements;
  int n_reg = 0, n_imp = 0;
  for (auto& [key, points] : series) {
    const auto& [suite, schema_major, score_major, est, force, dataset, wheel, metric] = key;
    std::sort(points.begin(), points.end());
    // One point per commit: the median of its runs (runs of one commit are adjacent in run order).
    std::vector<double> y;
    std::vector<std::string> commits;
    std::vector<double> same;
    for (std::size_t i = 0; i < points.size(); ++i) {
      same.push_back(points[i].second);
      const std::string& commit = runs[points[i].first].commit;
      if (i + 1 == points.size() || runs[points[i + 1].first].commit != commit) {
        y.push_back(Median(same));
        commits.push_back(commit);
        same.clear();
      }
    }
    ++out.series;
    for (std::size_t i = 1; i < commits.size(); ++i) pairs.insert({commits[i - 1], commits[i]});
    StepRule rule;
    for (const auto& c : checked)
      if (metric == c.metric) rule = c.rule;
    const StepChange s = DetectStep(y, rule);
    if (!s.found) continue;
    const std::string shown = metric == "per_sample_ns" ? "per_sample / reference" : metric;
    const std::string row = fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} .. {} | {:.4g} | {:.4g} | {} |\n", MdCell(suite),
                                        fmt::format("{}/{}", schema_major, score_major), MdCell(est), MdCell(force), MdCell(dataset),
                                        MdCell(wheel), shown, MdCell(commits[s.index - 1]), MdCell(commits[s.index]), s.before, s.after,
                                        s.regression ? "REGRESSION" : "improvement");
    if (s.regression) regressions += row, ++n_reg;
    else improvements += row, ++n_imp;
  }
  if (n_reg + n_imp > 0) {
    out.table = "| suite | schema/score major | estimator | forces | dataset | wheel | metric | step between commits | before (median) | after (median) | |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n" +
                regressions + improvements;
  }
  std::set<std::string> commits;
  for (const auto& r : runs) commits.insert(r.commit);
  out.commit_pairs = pairs.size();
  out.table += fmt::format("history check: {} runs of {} commits, {} series, {} commit pairs compared, {} step regressions, {} improvements\n",
                           runs.size(), commits.size(), out.series, out.commit_pairs, n_reg, n_imp);
  if (out.commit_pairs == 0)
    out.table += runs.empty() ? "history check: nothing compared: the history has no runs\n"
                              : "history check: nothing compared: no series has runs of two commits (add a run of another commit)\n";
  out.exit_code = n_reg > 0 ? 1 : 0;
  return out;
}

std::string ShowHistory(const HistoryDb& db, const std::vector<std::string>& topo, const std::string& estimator, const std::string& suite,
                        const std::string& metric) {
  const auto runs = OrderRuns(db.Runs(suite), topo);
  const auto means = db.Means(metric, estimator, suite);
  // suite -> estimator -> run -> force -> mean
  std::map<std::int64_t, const HistoryRun*> by_id;
  for (const auto& r : runs) by_id[r.id] = &r;
  std::map<std::string, std::map<std::string, std::map<std::int64_t, std::map<std::string, double>>>> table;
  std::map<std::string, std::map<std::string, std::set<std::string>>> forces;
  for (const auto& m : means) {
    const auto it = by_id.find(m.run_id);
    if (it == by_id.end()) continue;
    table[it->second->suite][m.estimator][m.run_id][m.force] = m.mean;
    forces[it->second->suite][m.estimator].insert(m.force);
  }
  if (table.empty()) {
    if (!estimator.empty())
      throw InputError(fmt::format("{}: no values of '{}' for estimator '{}'{}", db.path(), metric, estimator,
                                   suite.empty() ? "" : fmt::format(" in suite '{}'", suite)));
    throw InputError(fmt::format("{}: no values of metric '{}'{}", db.path(), metric, suite.empty() ? "" : fmt::format(" in suite '{}'", suite)));
  }
  std::string md;
  for (const auto& [s, ests] : table)
    for (const auto& [est, by_run] : ests) {
      md += fmt::format("## Suite `{}`, estimator `{}`: {} (mean over datasets and wheels)\n\n", MdCell(s), MdCell(est), MdCell(metric));
      md += "| commit | commit date | run date | host |";
      for (const auto& f : forces[s][est]) md += fmt::format(" {} |", MdCell(f));
      md += "\n|---|---|---|---|";
      for (std::size_t i = 0; i < forces[s][est].size(); ++i) md += "---|";
      md += "\n";
      for (const auto& r : runs) {
        const auto it = by_run.find(r.id);
        if (it == by_run.end()) continue;
        md += fmt::format("| {} | {} | {} | {} |", MdCell(r.commit), MdCell(r.commit_date.empty() ? "-" : r.commit_date), MdCell(r.run_date),
                          MdCell(r.host));
        for (const auto& f : forces[s][est]) {
          const auto v = it->second.find(f);
          md += v == it->second.end() ? " - |" : fmt::format(" {:.4g} |", v->second);
        }
        md += "\n";
      }
      md += "\n";
    }
  return md;
}

}  // namespace mubench
