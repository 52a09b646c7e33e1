#include "benchmarks/harness/report.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <tuple>
#include <mutex>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "benchmarks/harness/ranking.h"
#include "benchmarks/harness/results_schema.h"
#include "benchmarks/harness/timing.h"
#include "core/error.h"
#include "core/provenance.h"
#include "core/quantile.h"
#include "core/text_escape.h"
#include "estimators/dugoff_window.h"


namespace mubench {

namespace {

using J = nlohmann::ordered_json;

std::uint64_t Fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string Fmt(const J& v, const char* spec = "{:.3f}") {
  if (v.is_null()) return "-";
  return fmt::format(fmt::runtime(spec), v.get<double>());
}

J Num(double v) { return std::isnan(v) ? J(nullptr) : J(v); }

std::string Key(const J& j) {
  return fmt::format("{}|{}|{}|{}", j["dataset"].get<std::string>(), j["force"].get<std::string>(),
                     j["estimator"].get<std::string>(), j["wheel"].get<std::string>());
}


// results.json as results.dump(1) lays it out, in three parts: the keys
// before "jobs" with the list's opening, one job at a time, the keys after.
std::string ResultsJsonHead(const J& before, bool no_jobs) {
  std::string text = "{\n";
  if (!before.empty()) {
    text = before.dump(1);
    text.resize(text.size() - 2);  // the closing "\n}"
    text += ",\n";
  }
  return text + (no_jobs ? " \"jobs\": []" : " \"jobs\": [\n");
}

// One job, indented as an element of the top-level "jobs" list.
std::string ResultsJsonJob(const J& job) {
  const std::string one = job.dump(1);
  std::string piece = "  ";
  piece.reserve(one.size() + one.size() / 8);
  for (char c : one) {
    piece += c;
    if (c == '\n') piece += "  ";
  }
  return piece;
}

std::string ResultsJsonTail(const J& after) { return after.empty() ? "\n}\n" : ",\n" + after.dump(1).substr(2) + "\n"; }

}  // namespace

// mu estimate vs time for every estimator of one dataset x force x wheel
// (`jobs`, non-empty, with their series), with the truth.
std::string MuPlotSvg(const std::vector<const J*>& jobs, const std::vector<JobSeries>& data) {
  const double W = 900, H = 420, L = 60, R = 180, T = 30, B = 50;
  double tmax = 1, mumax = 1.0;
  const std::string dataset = jobs.front()->at("dataset"), wheel = jobs.front()->at("wheel");
  std::string force = "sensors";
  for (const auto* j : jobs)
    if (j->at("force") != "sensors") force = j->at("force");
  for (const auto& d : data)
    for (const auto& p : d) tmax = std::max(tmax, p[0]);
  auto X = [&](double t) { return L + (W - L - R) * t / tmax; };
  auto Y = [&](double mu) { return T + (H - T - B) * (1 - std::min(mu, mumax) / mumax); };
  std::string s = fmt::format("<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' font-size='12'>\n", W, H);
  s += fmt::format("<text x='{}' y='18'>{} - forces {} - wheel {}: mu estimate vs time</text>\n", L, Xml(dataset), Xml(force), Xml(wheel));
  s += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#888'/>\n", L, T, W - L - R, H - T - B);
  for (double mu = 0; mu <= mumax + 1e-9; mu += 0.2)
    s += fmt::format("<text x='{}' y='{}' text-anchor='end'>{:.1f}</text><line x1='{}' x2='{}' y1='{}' y2='{}' stroke='#eee'/>\n", L - 5,
                     Y(mu) + 4, mu, L, W - R, Y(mu), Y(mu));
  for (int k = 0; k <= 5; ++k)
    s += fmt::format("<text x='{}' y='{}' text-anchor='middle'>{:.0f} s</text>\n", X(tmax * k / 5), H - B + 18, tmax * k / 5);
  static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79"};
  // Truth (from the first job).
  if (!jobs.empty()) {
    std::string d;
    for (const auto& p : data[0])
      if (!std::isnan(p[3])) d += fmt::format("{}{:.1f},{:.1f} ", d.empty() ? "M" : "L", X(p[0]), Y(p[3]));
    s += fmt::format("<path d='{}' fill='none' stroke='black' stroke-width='2'/>\n", d);
    s += fmt::format("<text x='{}' y='{}'>truth</text>\n", W - R + 10, T + 10);
  }
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const char* c = colors[k % 11];
    std::string d;
    bool pen = false;
    for (const auto& p : data[k]) {
      if (std::isnan(p[1])) {
        pen = false;
        continue;
      }
      d += fmt::format("{}{:.1f},{:.1f} ", pen ? "L" : "M", X(p[0]), Y(p[1]));
      pen = true;
    }
    s += fmt::format("<path d='{}' fill='none' stroke='{}' stroke-width='1.3'/>\n", d, c);
    s += fmt::format("<text x='{}' y='{}' fill='{}'>{}</text>\n", W - R + 10, T + 26 + 15 * k, c, Xml((*jobs[k])["estimator"].get<std::string>()));
  }
  s += "</svg>\n";
  return s;
}

namespace {

// One plot per dataset x force x wheel of the jobs `idx` (in job order), with
// the vehicle-level jobs of that dataset and wheel, found in one pass.
void WritePlots(const J& jobs, const std::vector<std::size_t>& idx, const std::function<JobSeries(std::size_t)>& series_of, OutputFolder& out,
                std::set<std::string>& names) {
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::size_t>> plots;
  std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> vehicle_level;
  for (std::size_t i : idx) {
    const J& j = jobs[i];
    if (j["force"] != "sensors")
      plots[{j["dataset"].get<std::string>(), j["force"].get<std::string>(), j["wheel"].get<std::string>()}].push_back(i);
    else
      vehicle_level[{j["dataset"].get<std::string>(), j["wheel"].get<std::string>()}].push_back(i);
  }
  // Labels are untrusted text: each becomes one safe file-name component, at
  // most 200 bytes (a long label is cut and a number keeps it apart), and two
  // labels that become the same name ("a/b", "a_b") get -2, -3, ... .
  auto unique_name = [&](const std::string& raw) {
    std::string base = SafeFileName(raw);
    if (base.size() > 200) base = base.substr(0, 196);
    if (base.size() > 4 && base.compare(base.size() - 4, 4, ".svg") == 0) base.resize(base.size() - 4);
    std::string name = base + ".svg";
    for (int n = 2; !names.insert(name).second; ++n) name = fmt::format("{}-{}.svg", base, n);
    return name;
  };
  for (auto& [k, members] : plots) {
    const auto& [d, f, w] = k;
    const auto it = vehicle_level.find({d, w});
    if (it != vehicle_level.end()) {
      members.insert(members.end(), it->second.begin(), it->second.end());
      std::sort(members.begin(), members.end());  // in job order
    }
    std::vector<const J*> group;
    std::vector<JobSeries> data;
    bool any = false;
    for (std::size_t i : members) {
      group.push_back(&jobs[i]);
      data.push_back(series_of(i));
      any = any || !data.back().empty();
    }
    // An instance k > 0 keeps no series (docs/metrics.md, "Instances"): no plot.
    if (!any) continue;
    out.Write("plots/" + unique_name(fmt::format("mu-{}-{}-{}.svg", d, f, w)), MuPlotSvg(group, data));
  }
}

std::string LeaderboardCsv(const J& results) {
  // One row per job: its identity, the score and its parts, the diagnostics, the timing summary.
  static const std::vector<const char*> kNumbers = {
      key::kScore,         key::kIntervalScore, key::kIsWidth,         key::kIsBelow,      key::kIsAbove,        key::kMae,
      key::kRmse,          key::kConvergenceTime, key::kAvailability,  key::kFailed,       key::kBoundAboveTruth, key::kPinballLower,
      key::kRoadClassRps,  key::kCoverage,      key::kCoverageLow,     key::kCoverageHigh, key::kWindows,        key::kIntervalWidth,
      key::kForceError,    "per_sample_ns",     "end_to_end_ns_per_sample", "solve_p99_ns"};
  std::string csv = "dataset,force,estimator,wheel";
  for (const char* k : kNumbers) csv += std::string(",") + k;
  csv += "\n";
  for (const auto& j : results[key::kJobs]) {
    csv += fmt::format("{},{},{},{}", CsvField(StringAt(j, key::kDataset)), CsvField(StringAt(j, key::kForce)), CsvField(StringAt(j, key::kEstimator)),
                       CsvField(StringAt(j, key::kWheel)));
    for (const char* k : kNumbers) {
      const auto v = NumberAt(j, k);
      csv += v ? fmt::format(",{}", *v) : std::string(",");
    }
    csv += "\n";
  }
  return csv;
}

std::string ErrorBars(const J& results) {
  // Mean absolute error per road state, per estimator (forces pooled).
  std::map<std::string, std::map<std::string, std::pair<double, int>>> acc;  // estimator -> road -> (sum, n)
  std::set<std::string> roads;
  for (const auto& j : results["jobs"])
    for (const auto& s : j["segments"]) {
      if (s["abs_error"].is_null()) continue;
      auto& a = acc[j["estimator"].get<std::string>()][s["road"].get<std::string>()];
      a.first += s["abs_error"].get<double>();
      ++a.second;
      roads.insert(s["road"].get<std::string>());
    }
  const double W = 900, H = 380, L = 60, T = 30, B = 60;
  std::string s = fmt::format("<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' font-size='12'>\n", W, H);
  s += fmt::format("<text x='{}' y='18'>mean |error| of the converged estimates per road state, when estimated</text>\n", L);
  const double ymax = 0.5;
  auto Y = [&](double e) { return T + (H - T - B) * (1 - std::min(e, ymax) / ymax); };
  for (double e = 0; e <= ymax + 1e-9; e += 0.1)
    s += fmt::format("<text x='{}' y='{}' text-anchor='end'>{:.1f}</text><line x1='{}' x2='{}' y1='{}' y2='{}' stroke='#eee'/>\n", L - 5, Y(e) + 4, e, L, W - 10, Y(e), Y(e));
  const double group = (W - L - 10) / std::max<std::size_t>(1, roads.size());
  const double bar = group / (acc.size() + 1);
  static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79"};
  int r = 0;
  for (const auto& road : roads) {
    int k = 0;
    for (const auto& [est, m] : acc) {
      auto it = m.find(road);
      if (it != m.end()) {
        const double e = it->second.first / it->second.second;
        const double x = L + r * group + k * bar;
        s += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='{}'><title>{} {}: {:.3f}</title></rect>\n", x,
                         Y(e), bar * 0.9, Y(0) - Y(e), colors[k % 11], Xml(est), Xml(road), e);
      }
      ++k;
    }
    s += fmt::format("<text x='{:.1f}' y='{}' text-anchor='middle'>{}</text>\n", L + r * group + group / 2, H - B + 18, Xml(road));
    ++r;
  }
  int k = 0;
  for (const auto& [est, m] : acc)
    s += fmt::format("<text x='{:.1f}' y='{}' fill='{}'>{}</text>\n", L + 120.0 * (k % 7), H - 24 + 14 * (k / 7), colors[k % 11], Xml(est)), ++k;
  s += "</svg>\n";
  return s;
}

}  // namespace

JobSeries SeriesOf(const JobResult& r) {
  JobSeries s;
  const std::size_t stride = std::max<std::size_t>(1, r.samples.size() / 600);
  for (std::size_t i = 0; i < r.samples.size(); i += stride) {
    const auto& x = r.samples[i];
    s.push_back({x.t, x.mu.value_or(kNaN), x.mu_lower.value_or(kNaN), x.true_mu, x.mu_upper.value_or(kNaN)});
  }
  return s;
}

namespace {

J SeriesJson(const JobSeries& s) {
  J a = J::array();
  for (const auto& p : s) a.push_back({p[0], Num(p[1]), Num(p[2]), Num(p[3]), Num(p[4])});
  return a;
}

}  // namespace

JobSeries SeriesFromJson(const J& a) {
  JobSeries s;
  if (!a.is_array()) return s;
  for (const auto& p : a) {
    SeriesPoint x{kNaN, kNaN, kNaN, kNaN, kNaN};
    for (std::size_t k = 0; k < 5 && p.is_array() && k < p.size(); ++k)
      if (p[k].is_number()) x[k] = p[k].get<double>();
    s.push_back(x);
  }
  return s;
}

JobSeries SeriesSource::Get(std::size_t i) const {
  if (apart_) return (*apart_)[i];
  const J& j = results_["jobs"][i];
  return SeriesFromJson(j.contains("series") ? j["series"] : J());
}

J JobJson(const JobResult& job, bool with_series) {
  if (!job.not_run.empty())
    return {{"dataset", job.dataset}, {"force", job.force}, {"estimator", job.estimator}, {"wheel", job.wheel}, {"not_run", job.not_run}};
  J j = ToJson(Score(job));
  if (!job.instance_of.empty()) {
    j["instance_of"] = job.instance_of;
    j["instance"] = job.instance;
  }
  j["answers_hash"] = AnswersHash(job.samples);
  AddJobTiming(job.timing, j);
  // Instances k > 0 are scored, not plotted: their series would multiply results.json.
  if (with_series) j["series"] = SeriesJson(job.instance > 0 ? JobSeries{} : SeriesOf(job));
  return j;
}

J BuildResults(const Suite& suite, const std::vector<JobResult>& jobs, int shard_index, int shard_count) {
  J arr = J::array(), not_run = J::array();
  for (const auto& job : jobs) (job.not_run.empty() ? arr : not_run).push_back(JobJson(job));
  J r = BuildResults(suite, std::move(arr), shard_index, shard_count);
  r["not_run"] = std::move(not_run);
  return r;
}

namespace {

// The reference workload of a run (schema 3.4: after the jobs, from the
// passes they timed; a run whose jobs timed none measures five passes now).
void AddReference(ReferenceSummary ref, J& r) {
  if (ref.passes == 0) {
    std::vector<double> wall, cpu;
    for (int i = 0; i < 5; ++i) {
      const ReferencePass p = TimeReferencePass();
      wall.push_back(p.wall_ns);
      cpu.push_back(p.cpu_ns);
    }
    ref.wall_ns = Quantile(wall, 0.5);
    ref.cpu_ns = Quantile(cpu, 0.5);
  }
  r["reference_workload_ns"] = std::round(ref.wall_ns);
  r["reference_workload_cpu_ns"] = std::round(ref.cpu_ns);
  r["reference_workload_passes"] = ref.passes;
}

}  // namespace

J BuildResults(const Suite& suite, J jobs, int shard_index, int shard_count) {
  J r = ResultsHeader(suite, shard_index, shard_count);
  TimingPools pools;
  for (const auto& j : jobs) pools.Add(j);
  AddReference(pools.Reference(), r);
  r["jobs"] = std::move(jobs);
  r["timing"] = pools.Rows();
  r["rows"] = RowsJson(Rank(r));
  r["stability"] = StabilityJson(StabilityOf(r));
  return r;
}

J ResultsHeader(const Suite& suite, int shard_index, int shard_count, int repeat_updates) {
  J r;
  r["schema"] = kResultsSchema;
  r["score_version"] = kScoreVersion;
  r["suite"] = suite.name;
  r["suite_description"] = suite.description;
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  J seeds = J::array();
  for (const auto& d : suite.datasets) seeds.push_back({{"dataset", d.label}, {"seed", d.seed}});
  // From the build (core/provenance.h). git_commit_date (schema 3.2): the
  // commit's date, so a history orders runs by commit; build_flavour and
  // compiler_flags (3.4).
  const BuildProvenance& b = Provenance();
  r["provenance"] = {{"git_commit", b.commit}, {"git_commit_date", b.commit_date.empty() ? J(nullptr) : J(b.commit_date)},
                     {"build_type", b.build_type}, {"build_flavour", b.flavour}, {"compiler", b.compiler}, {"compiler_flags", b.flags},
                     {"date", date},  {"host", host}, {"suite_hash", fmt::format("{:016x}", Fnv1a(suite.source_text))},
                     {"seeds", seeds}, {"shard", fmt::format("{}/{}", shard_index, shard_count)}};
  // A run slowed on purpose to test the gate is marked as such (schema 3.4).
  if (repeat_updates > 1) r["provenance"]["test_repeat_updates"] = repeat_updates;
  // The split (schema 4.3): dev as written, or the held-out test split with a hash of its seed.
  r["provenance"]["split"] = suite.split;
  if (suite.split != "dev") r["provenance"]["split_seed_hash"] = suite.split_seed_hash;
  // What each dataset is (for tables by tire family and vehicle).
  J datasets = J::array();
  for (const auto& d : suite.datasets) {
    J o;
    o["label"] = d.label;
    o["file"] = d.file;
    o["scenario"] = d.file.empty() ? J(d.scenario) : J(nullptr);
    o["roads"] = d.roads;
    o["tire"] = d.file.empty() ? J(d.tire.empty() ? "mf_default" : d.tire) : J(nullptr);
    o["vehicle"] = d.file.empty() ? J(d.vehicle.empty() ? "midsize" : d.vehicle) : J(nullptr);
    if (!d.instance_of.empty()) {
      // An instance (suite key `instances`): what it drew.
      o["instance_of"] = d.instance_of;
      o["instance"] = d.instance;
      o["seed"] = d.seed;
      J mu = J::array();
      for (double m : d.road_mu) mu.push_back(std::isfinite(m) ? J(m) : J(nullptr));
      o["road_mu"] = mu;
      J params = J::object();
      for (const auto& [k, v] : d.params) params[k] = v;
      o["params"] = params;
      J tire = J::object();
      for (const auto& [k, v] : d.tire_params) tire[k] = v;
      o["tire_params"] = tire;
      J mismatch = J::object();
      for (const auto& [k, v] : d.vehicle_mismatch) mismatch[k] = v;
      o["vehicle_mismatch"] = mismatch;
      o["instance_axes"] = d.instance_axes;
    }
    datasets.push_back(o);
  }
  r["datasets"] = datasets;
  return r;
}

void ValidateResults(const J& r, const std::string& where, bool shard_ok) {
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", where, what)); };
  if (!r.is_object()) fail("expected a results object (mubench results.json)");
  if (!r.contains("schema") || !r["schema"].is_string() || VersionMajor(r["schema"].get<std::string>()) != VersionMajor(kResultsSchema))
    fail(fmt::format("key 'schema': expected \"{}\" (major {}), found {}", kResultsSchema, VersionMajor(kResultsSchema),
                     r.contains("schema") ? r["schema"].dump() : "none"));
  if (!r.contains("score_version") || !r["score_version"].is_string() ||
      VersionMajor(r["score_version"].get<std::string>()) != VersionMajor(kScoreVersion))
    fail(fmt::format("key 'score_version': expected \"{}\" (major {}), found {}", kScoreVersion, VersionMajor(kScoreVersion),
                     r.contains("score_version") ? r["score_version"].dump() : "none"));
  if (!r.contains("suite") || !r["suite"].is_string()) fail("key 'suite': expected the suite's name");
  if (!r.contains("reference_workload_ns") || !r["reference_workload_ns"].is_number() || !(r["reference_workload_ns"].get<double>() > 0))
    fail("key 'reference_workload_ns': expected a positive number");
  if (!r.contains("jobs") || !r["jobs"].is_array()) fail("key 'jobs': expected a list of jobs");
  if (r["jobs"].empty()) fail("key 'jobs': no jobs (an empty run proves nothing)");
  if (!r.contains("provenance") || !r["provenance"].is_object()) fail("key 'provenance': expected an object");
  if (!r.contains("timing") || !r["timing"].is_array()) fail("key 'timing': expected the pooled timings (a list)");
  for (std::size_t i = 0; i < r["timing"].size(); ++i) {
    const J& t = r["timing"][i];
    if (!t.is_object()) fail(fmt::format("timing[{}]: expected an object", i));
    for (const char* k : {"estimator", "force"})
      if (!t.contains(k) || !t[k].is_string()) fail(fmt::format("timing[{}].{}: expected a string", i, k));
    for (const char* k : {"per_sample_ns", "end_to_end_ns_per_sample"})
      if (!t.contains(k) || !t[k].is_number()) fail(fmt::format("timing[{}].{}: expected a number", i, k));
    for (const char* k : {"solves", "repetitions"})
      if (!t.contains(k) || !t[k].is_number_unsigned()) fail(fmt::format("timing[{}].{}: expected a whole number", i, k));
    if (!t.contains("by_repetition") || !t["by_repetition"].is_object()) fail(fmt::format("timing[{}].by_repetition: expected an object", i));
    if (t.contains("comparable") && !t["comparable"].is_boolean()) fail(fmt::format("timing[{}].comparable: expected true or false", i));
    for (const char* k : {"per_sample_cpu_ns", "solve_p99_cpu_ns", "reference_cpu_ns"}) {  // schema 3.4, optional
      if (!t["by_repetition"].contains(k)) continue;
      const J& a = t["by_repetition"][k];
      if (!a.is_array() || a.size() > 100) fail(fmt::format("timing[{}].by_repetition.{}: expected a list of at most 100 numbers", i, k));
      for (const auto& x : a)
        if (!(x.is_null() || (x.is_number() && x.get<double>() >= 0)))
          fail(fmt::format("timing[{}].by_repetition.{}: expected non-negative numbers or null", i, k));
    }
    for (const char* k : {"per_sample_ns", "solve_p99_ns"}) {
      const J& a = t["by_repetition"].contains(k) ? t["by_repetition"][k] : J();
      if (!a.is_array()) fail(fmt::format("timing[{}].by_repetition.{}: expected a list of numbers", i, k));
      if (a.size() > 100) fail(fmt::format("timing[{}].by_repetition.{}: {} repetitions, at most 100", i, k, a.size()));
      for (const auto& x : a)
        if (!x.is_number() || !(x.get<double>() >= 0)) fail(fmt::format("timing[{}].by_repetition.{}: expected non-negative numbers", i, k));
    }
  }
  for (const char* k : {"suite_hash", "git_commit", "host"})
    if (r["provenance"].contains(k) && !r["provenance"][k].is_string()) fail(fmt::format("provenance.{}: expected a string", k));
  if (r["provenance"].contains("shard") && !r["provenance"]["shard"].is_string()) fail("provenance.shard: expected a string");
  if (r["provenance"].contains("git_commit_date") && !r["provenance"]["git_commit_date"].is_string() && !r["provenance"]["git_commit_date"].is_null())
    fail("provenance.git_commit_date: expected a string or null");
  if (!r.contains("suite_description") || !r["suite_description"].is_string()) fail("key 'suite_description': expected a string");
  auto number_or_null = [](const J& v) { return v.is_number() || v.is_null(); };
  std::set<std::string> job_keys;
  for (std::size_t i = 0; i < r["jobs"].size(); ++i) {
    const J& j = r["jobs"][i];
    if (!j.is_object()) fail(fmt::format("jobs[{}]: expected an object", i));
    for (const char* k : {"dataset", "force", "estimator", "wheel"})
      if (!j.contains(k) || !j[k].is_string()) fail(fmt::format("jobs[{}].{}: expected a string", i, k));
    // Each job once: a file with every job twice would count each twice.
    const std::string job_key = nlohmann::json::array({j["dataset"], j["force"], j["estimator"], j["wheel"]}).dump();
    if (!job_keys.insert(job_key).second)
      fail(fmt::format("jobs[{}]: the job ({}, {}, {}, {}) appears twice", i, j["dataset"].get<std::string>(), j["force"].get<std::string>(),
                       j["estimator"].get<std::string>(), j["wheel"].get<std::string>()));
    // Values in their ranges (docs/metrics.md): shares in [0, 1], errors,
    // widths and times not negative, the score at most 100 and above -1e4
    // (an interval score is at most 2 + 40 on the friction range).
    auto in_range = [&](const char* k, double lo, double hi) {
      if (j.contains(k) && j[k].is_number() && !(j[k].get<double>() >= lo && j[k].get<double>() <= hi))
        fail(fmt::format("jobs[{}].{}: expected a number in [{}, {}], found {}", i, k, lo, hi, j[k].dump()));
    };
    constexpr double kInf = std::numeric_limits<double>::max();
    in_range("score", -1e4, 100.0);
    for (const char* k : {key::kAvailability, key::kFailed, key::kCoverage}) in_range(k, 0.0, 1.0);
    for (const char* k : {key::kMae, key::kRmse, key::kIntervalScore, key::kIsWidth, key::kIsBelow, key::kIsAbove, key::kBoundAboveTruth,
                          key::kPinballLower, key::kRoadClassRps, key::kIntervalWidth, key::kConvergenceTime, key::kForceError, key::kWindows,
                          "per_sample_ns", "end_to_end_ns_per_sample", "solve_p99_ns", "solve_max_ns"})
      in_range(k, 0.0, kInf);
    for (const char* k : {key::kAvailability, key::kFailed, "per_sample_ns", "end_to_end_ns_per_sample", key::kWindows})
      if (!j.contains(k) || !j[k].is_number()) fail(fmt::format("jobs[{}].{}: expected a number", i, k));
    if (!j.contains("score") || !number_or_null(j["score"])) fail(fmt::format("jobs[{}].score: expected a number or null (nothing scored)", i));
    if (j.contains("conformance") && !j["conformance"].is_object()) fail(fmt::format("jobs[{}].conformance: expected an object", i));
    for (const char* k : {key::kMae, key::kRmse, key::kIntervalScore, key::kIsWidth, key::kIsBelow, key::kIsAbove, key::kBoundAboveTruth,
                          key::kPinballLower, key::kRoadClassRps, key::kCoverage, key::kIntervalWidth, key::kConvergenceTime, key::kForceError,
                          "solve_p99_ns", "solve_max_ns"})
      if (!j.contains(k) || !number_or_null(j[k])) fail(fmt::format("jobs[{}].{}: expected a number or null", i, k));
    if (!j.contains("timing") || !j["timing"].is_object()) fail(fmt::format("jobs[{}].timing: expected the job's raw timings (an object)", i));
    {
      const J& t = j["timing"];
      if (!t.contains("samples") || !t["samples"].is_number_unsigned()) fail(fmt::format("jobs[{}].timing.samples: expected a whole number", i));
      if (!t.contains("observer_ns") || !t["observer_ns"].is_number() || !(t["observer_ns"].get<double>() >= 0))
        fail(fmt::format("jobs[{}].timing.observer_ns: expected a non-negative number", i));
      std::size_t reps = 0;
      for (const char* k : {"compute_ns", "solve_ns", "fit_ns"}) {
        if (!t.contains(k) || !t[k].is_array() || t[k].size() > 100)
          fail(fmt::format("jobs[{}].timing.{}: expected a list of at most 100 repetitions", i, k));
        if (std::string(k) == "compute_ns") reps = t[k].size();
        else if (t[k].size() != reps) fail(fmt::format("jobs[{}].timing.{}: {} repetitions, compute_ns has {}", i, k, t[k].size(), reps));
      }
      for (const auto& x : t["compute_ns"])
        if (!x.is_number() || !(x.get<double>() >= 0)) fail(fmt::format("jobs[{}].timing.compute_ns: expected non-negative numbers", i));
      for (const char* k : {"solve_ns", "fit_ns"})
        for (const auto& part : t[k]) {
          const bool values = part.is_array() && std::all_of(part.begin(), part.end(), [](const J& x) { return x.is_number() && x.get<double>() >= 0; });
          const bool histogram = part.is_object() && part.contains("histogram") && part["histogram"].is_array() && part.contains("max_ns") &&
                                 part["max_ns"].is_number() &&
                                 std::all_of(part["histogram"].begin(), part["histogram"].end(), [](const J& bc) {
                                   // bucket 32 log2(max(ns, 1)): 0 up to about 3,200 for any time a run can take
                                   return bc.is_array() && bc.size() == 2 && bc[0].is_number_unsigned() && bc[0].get<std::uint64_t>() < 100000 &&
                                          bc[1].is_number_unsigned();
                                 });
          if (!values && !histogram)
            fail(fmt::format("jobs[{}].timing.{}: expected per repetition a list of non-negative times or a histogram", i, k));
        }
    }
    if (!j.contains("segments") || !j["segments"].is_array()) fail(fmt::format("jobs[{}].segments: expected a list", i));
    for (std::size_t k = 0; k < j["segments"].size(); ++k) {
      const J& g = j["segments"][k];
      if (!g.is_object() || !g.contains("road") || !g["road"].is_string())
        fail(fmt::format("jobs[{}].segments[{}]: expected an object with a road", i, k));
      for (const char* f : {"true_mu", "mean_second_half", "abs_error", "force_error_n"})
        if (!g.contains(f) || !number_or_null(g[f])) fail(fmt::format("jobs[{}].segments[{}].{}: expected a number or null", i, k, f));
    }
    if (!j.contains("series") || !j["series"].is_array()) fail(fmt::format("jobs[{}].series: expected a list", i));
    for (std::size_t k = 0; k < j["series"].size(); ++k) {
      const J& p = j["series"][k];
      if (!p.is_array() || p.size() < 4 || !p[0].is_number() || !number_or_null(p[1]) || !number_or_null(p[2]) || !number_or_null(p[3]))
        fail(fmt::format("jobs[{}].series[{}]: expected [t, mu, mu_lower, true_mu, ...]", i, k));
    }
  }
  {
    std::set<std::pair<std::string, std::string>> pools;
    for (const auto& t : r["timing"]) pools.insert({t["estimator"].get<std::string>(), t["force"].get<std::string>()});
    for (const auto& j : r["jobs"])
      if (!pools.count({j["estimator"].get<std::string>(), j["force"].get<std::string>()}))
        fail(fmt::format("key 'timing': no pool for estimator '{}' on forces '{}'", j["estimator"].get<std::string>(), j["force"].get<std::string>()));
  }
  const std::string shard = r.contains("provenance") && r["provenance"].is_object() && r["provenance"].contains("shard") &&
                                    r["provenance"]["shard"].is_string()
                                ? r["provenance"]["shard"].get<std::string>()
                                : "";
  if (!shard_ok && !shard.empty() && shard != "merged" && shard.find('/') != std::string::npos && shard.substr(shard.find('/')) != "/1")
    fail(fmt::format("provenance.shard: '{}' is one shard of a run; merge the shards first", shard));
}

J MergeResults(const std::vector<J>& shards) {
  if (shards.empty()) throw InputError("merge: no results given");
  // Every shard I/N of one suite and one commit, each once.
  std::set<int> seen;
  int count = -1;
  for (const auto& s : shards) {
    const std::string sh = s["provenance"].value("shard", "");
    const auto slash = sh.find('/');
    if (slash == std::string::npos) throw InputError(fmt::format("merge: results '{}' are not a shard (provenance.shard '{}')", s.value("suite", "?"), sh));
    // "I/N" with whole numbers 0 <= I < N (atoi would read "0/x" as a split into 0 shards).
    auto whole = [&](const std::string& t) {
      if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(fmt::format("merge: provenance.shard: expected I/N with whole numbers, found '{}'", sh));
      return std::stoi(t);
    };
    const int i = whole(sh.substr(0, slash)), n = whole(sh.substr(slash + 1));
    if (n < 1 || i >= n) throw InputError(fmt::format("merge: provenance.shard: expected I/N with 0 <= I < N, found '{}'", sh));
    if (count < 0) count = n;
    if (n != count) throw InputError(fmt::format("merge: shards of different splits ({} and /{})", sh, count));
    if (!seen.insert(i).second) throw InputError(fmt::format("merge: shard {} given twice", sh));
    for (const char* k : {"split", "split_seed_hash"}) {
      auto text = [&](const J& r) {
        const J& pv = r["provenance"];
        return pv.contains(k) && pv[k].is_string() ? pv[k].get<std::string>() : std::string(std::strcmp(k, "split") == 0 ? "dev" : "");
      };
      if (text(s) != text(shards.front()))
        throw InputError(fmt::format("merge: shards of different held-out splits (provenance.{} '{}' and '{}')", k, text(s), text(shards.front())));
    }
    if (s["provenance"].value("git_commit", "") != shards.front()["provenance"].value("git_commit", ""))
      throw InputError(fmt::format("merge: shards of different commits ({} and {}): a merged run must come from one build",
                                   s["provenance"].value("git_commit", "none"), shards.front()["provenance"].value("git_commit", "none")));
  }
  for (int i = 0; i < count; ++i)
    if (!seen.count(i)) throw InputError(fmt::format("merge: shard {}/{} is missing", i, count));
  J out = shards.front();
  J jobs = J::array();
  std::set<std::string> keys;
  double ref = 0;
  // Shard I holds the suite's jobs I, I + N, I + 2N, ... in order: taking
  // one job of each shard in turn gives the single-machine run's order, so
  // the merged leaderboards and plots list them as it does.
  std::vector<const J*> by_index(count, nullptr);
  for (const auto& s : shards) by_index[std::atoi(s["provenance"].value("shard", "").c_str())] = &s;
  std::size_t longest = 0;
  for (const J* s : by_index) longest = std::max(longest, (*s)["jobs"].size());
  for (std::size_t p = 0; p < longest; ++p)
    for (const J* s : by_index)
      if (p < (*s)["jobs"].size()) {
        const J& j = (*s)["jobs"][p];
        if (!keys.insert(Key(j)).second) throw InputError(fmt::format("merge: job {} appears twice", Key(j)));
        jobs.push_back(j);
      }
  for (const auto& s : shards) {
    if (VersionMajor(s.value("schema", "")) != VersionMajor(out.value("schema", "")) ||
        VersionMajor(s.value("score_version", "")) != VersionMajor(out.value("score_version", "")))
      throw InputError("merge: results of different schema or score-version majors");
    if (s["suite"] != out["suite"] || s["provenance"].value("suite_hash", "") != out["provenance"].value("suite_hash", ""))
      throw InputError("merge: results of different suites");
    ref = std::max(ref, s["reference_workload_ns"].get<double>());
  }
  // Timings pool across shards only when they were taken alike: one host, one
  // repetition count (else each shard's reference workload would be needed).
  std::set<std::string> hosts;
  std::set<std::size_t> reps;
  for (const auto& sh : shards) {
    hosts.insert(sh["provenance"].value("host", ""));
    for (const auto& t : sh["timing"]) reps.insert(t.value("repetitions", std::size_t{0}));
  }
  TimingPools pools;
  for (const auto& j : jobs) pools.Add(j);
  J timing = pools.Rows();
  if (hosts.size() > 1 || reps.size() > 1)
    for (auto& t : timing) t["comparable"] = false;
  out["jobs"] = jobs;
  out["timing"] = timing;
  J not_run = J::array();
  for (const J* s : by_index)
    if (s->contains("not_run") && (*s)["not_run"].is_array())
      for (const auto& j : (*s)["not_run"]) not_run.push_back(j);
  out["not_run"] = not_run;
  // The reference passes the jobs timed, pooled as the jobs are (shards of
  // schema 3.3 and older have none: the slowest shard's reference).
  if (pools.Reference().passes > 0) {
    AddReference(pools.Reference(), out);
  } else {
    out["reference_workload_ns"] = ref;
    out.erase("reference_workload_cpu_ns");
    out["reference_workload_passes"] = 0;
  }
  out["provenance"]["shard"] = "merged";
  out["rows"] = RowsJson(Rank(out));
  out["stability"] = StabilityJson(StabilityOf(out));
  return out;
}

std::string CrossTireTable(const J& results) {
  // Per estimator x tire family x vehicle, pooled over manoeuvres, forces and
  // wheels: answers below 0.6 utilisation more than 0.15 off (or whose
  // interval misses the truth), the mean error near the limit, coverage.
  if (!results.contains("datasets") || !results["datasets"].is_array()) return "";
  std::map<std::string, std::pair<std::string, std::string>> kind;  // dataset -> (tire, vehicle)
  std::set<std::string> tires;
  for (const auto& d : results["datasets"])
    if (d.is_object() && d.contains("label") && d["label"].is_string() && d.contains("tire") && d["tire"].is_string() &&
        d.contains("vehicle") && d["vehicle"].is_string()) {
      kind[d["label"].get<std::string>()] = {d["tire"].get<std::string>(), d["vehicle"].get<std::string>()};
      tires.insert(d["tire"].get<std::string>());
    }
  if (tires.size() < 2) return "";
  struct Cell {
    std::size_t low = 0, wrong = 0, uncovered = 0, near = 0, windows = 0, covered = 0;
    double near_err = 0;
  };
  std::map<std::tuple<std::string, std::string, std::string>, Cell> cells;
  for (const auto& j : results["jobs"]) {
    auto it = kind.find(j["dataset"].get<std::string>());
    if (it == kind.end() || !j.contains("conformance") || !j["conformance"].is_object()) continue;
    Cell& c = cells[{j["estimator"].get<std::string>(), it->second.first, it->second.second}];
    const J& k = j["conformance"];
    auto count = [&](const char* key) { return k.contains(key) && k[key].is_number_unsigned() ? k[key].get<std::size_t>() : std::size_t{0}; };
    c.low += count("low_answers");
    c.wrong += count("low_wrong");
    c.uncovered += count("low_uncovered");
    const auto n = count("near_answers");
    c.near += n;
    if (n && k.contains("near_mae") && k["near_mae"].is_number()) c.near_err += k["near_mae"].get<double>() * static_cast<double>(n);
    if (j.contains("windows") && j["windows"].is_number_unsigned() && j.contains("coverage") && j["coverage"].is_number()) {
      const auto w = j["windows"].get<std::size_t>();
      c.windows += w;
      c.covered += static_cast<std::size_t>(std::llround(j["coverage"].get<double>() * static_cast<double>(w)));
    }
  }
  std::string md = "\n## Across tires (per estimator x tire x vehicle; manoeuvres, forces and wheels pooled)\n\n";
  md += "Below 0.6: converged samples whose window's peak utilisation stayed below 0.6, and how many were more than "
        "0.15 off / had the truth outside their interval (the goal: none). Near the limit: converged samples whose "
        "window was above 0.9 utilisation for at least a fifth of it, and their mean |error|. Coverage: windows whose "
        "90 % interval held the truth, with the 95 % Wilson interval of the share.\n\n";
  md += "| estimator | tire | vehicle | below 0.6: answers | > 0.15 off | truth outside | near limit: answers | mean abs error | coverage | 95 % CI |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, c] : cells) {
    const auto& [est, tire, veh] = key;
    const auto ci = WilsonInterval(c.covered, c.windows);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", MdCell(est), MdCell(tire), MdCell(veh), c.low, c.wrong, c.uncovered, c.near,
                      c.near ? fmt::format("{:.3f}", c.near_err / static_cast<double>(c.near)) : "-",
                      c.windows ? fmt::format("{}/{} = {:.2f}", c.covered, c.windows, static_cast<double>(c.covered) / static_cast<double>(c.windows)) : "-",
                      c.windows ? fmt::format("{:.2f}-{:.2f}", ci.first, ci.second) : "-");
  }
  return md;
}

namespace {

// Road state, road changes and grip warnings per estimator x force source,
// pooled over datasets and wheels (benchmarks/harness/road_metrics.h).
std::string RoadTable(const J& results) {
  struct Row {
    std::size_t jobs = 0, state_n = 0, changes = 0, observable = 0, long_n = 0, long_det = 0, long_est = 0, short_n = 0,
                short_det = 0, false_n = 0, warnings = 0, critical = 0;
    double state_right = 0, brier_sum = 0, delay_s = 0, delay_m = 0, hold = 0, hold_max = 0, uniform_s = 0, warn_right = 0,
           warn_false = 0, critical_warned = 0;
    std::size_t brier_n = 0, delay_n = 0, hold_n = 0;
  };
  std::map<std::pair<std::string, std::string>, Row> rows;
  bool any = false;
  auto num = [](const J& o, const char* k) { return o.contains(k) && o[k].is_number() ? o[k].get<double>() : NAN; };
  auto cnt = [](const J& o, const char* k) { return o.contains(k) && o[k].is_number_unsigned() ? o[k].get<std::size_t>() : std::size_t{0}; };
  for (const auto& j : results["jobs"]) {
    if (!j.contains("road") || !j["road"].is_object()) continue;
    const J& o = j["road"];
    any = true;
    Row& r = rows[{j["estimator"].get<std::string>(), j["force"].get<std::string>()}];
    ++r.jobs;
    const std::size_t sn = cnt(o, "state_samples");
    r.state_n += sn;
    if (std::isfinite(num(o, "state_accuracy"))) r.state_right += num(o, "state_accuracy") * static_cast<double>(sn);
    if (std::isfinite(num(o, "brier"))) r.brier_sum += num(o, "brier") * static_cast<double>(sn), r.brier_n += sn;
    r.changes += cnt(o, "changes");
    r.observable += cnt(o, "observable_changes");
    r.long_n += cnt(o, "long_changes");
    r.long_det += cnt(o, "long_detected_1s");
    r.long_est += cnt(o, "long_estimated_2s");
    r.short_n += cnt(o, "short_changes");
    r.short_det += cnt(o, "short_detected");
    if (std::isfinite(num(o, "delay_s"))) r.delay_s += num(o, "delay_s"), r.delay_m += num(o, "delay_m"), ++r.delay_n;
    if (std::isfinite(num(o, "holdover_s"))) r.hold += num(o, "holdover_s"), ++r.hold_n;
    if (std::isfinite(num(o, "holdover_max_s"))) r.hold_max = std::max(r.hold_max, num(o, "holdover_max_s"));
    r.false_n += cnt(o, "false_changes");
    if (std::isfinite(num(o, "uniform_s"))) r.uniform_s += num(o, "uniform_s");
    const std::size_t w = cnt(o, "warnings");
    r.warnings += w;
    if (std::isfinite(num(o, "warn_right"))) r.warn_right += num(o, "warn_right") * static_cast<double>(w);
    if (std::isfinite(num(o, "warn_false"))) r.warn_false += num(o, "warn_false") * static_cast<double>(w);
    const std::size_t c = cnt(o, "critical");
    r.critical += c;
    if (std::isfinite(num(o, "critical_warned"))) r.critical_warned += num(o, "critical_warned") * static_cast<double>(c);
  }
  if (!any) return "";
  auto share = [](double k, std::size_t n) { return n ? fmt::format("{:.3f}", k / static_cast<double>(n)) : std::string("-"); };
  std::string md =
      "\n## Road state, road changes and grip warnings (per estimator and force source, pooled over datasets and wheels; docs/metrics.md)\n\n"
      "State acc.: share of observable samples (truth not within 0.05 of a class limit) whose reported road state is right. "
      "Changes: true changes of class, observable (the new road's utilisation passes 0.6) / long (3 s or more of new road): "
      "detected within 1 s of the onset, estimate within 0.05 within 2 s; short ones detected at all. Delay and hold-over: "
      "mean of the jobs' medians. False: change events more than 5 s after any true change, per 10 min of such driving. "
      "Warnings: grip warnings (mu_used >= 0.8 mu_lower) right (truth's utilisation >= 0.8) / false (< 0.6), and the share "
      "of samples at >= 0.8 utilisation that were warned.\n\n"
      "| estimator | forces | state acc. (n) | Brier | changes: observable / long | long: detected 1 s / estimate 2 s | short detected | delay (s / m) | hold-over (s, max) | false / 10 min (min driven) | warnings right / false (n) | critical warned |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [k, r] : rows) {
    md += fmt::format("| {} | {} | {} ({}) | {} | {} / {} | {} / {} | {} / {} | {} | {} | {} ({}) | {} / {} ({}) | {} |\n", MdCell(k.first),
                      MdCell(k.second), share(r.state_right, r.state_n), r.state_n,
                      r.brier_n ? fmt::format("{:.3f}", r.brier_sum / static_cast<double>(r.brier_n)) : std::string("-"),
                      r.observable, r.long_n, r.long_det, r.long_est, r.short_det, r.short_n,
                      r.delay_n ? fmt::format("{:.2f} / {:.1f}", r.delay_s / static_cast<double>(r.delay_n), r.delay_m / static_cast<double>(r.delay_n)) : std::string("-"),
                      r.hold_n ? fmt::format("{:.2f}, {:.2f}", r.hold / static_cast<double>(r.hold_n), r.hold_max) : std::string("-"),
                      r.uniform_s > 0 ? fmt::format("{:.2f}", static_cast<double>(r.false_n) * 600.0 / r.uniform_s) : std::string("-"),
                      fmt::format("{:.1f}", r.uniform_s / 60.0), share(r.warn_right, r.warnings), share(r.warn_false, r.warnings),
                      r.warnings, share(r.critical_warned, r.critical));
  }
  return md;
}

}  // namespace

// The jobs that did not run and why (their estimator's inputs are missing),
// grouped by estimator, force and reason.
std::string NotRunTable(const J& results) {
  if (!results.contains("not_run") || !results["not_run"].is_array() || results["not_run"].empty()) return "";
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::string>> groups;
  for (const auto& j : results["not_run"])
    if (j.is_object())
      groups[{j.value("estimator", "?"), j.value("force", "?"), j.value("not_run", "?")}].push_back(j.value("dataset", "?") + " " + j.value("wheel", "?"));
  std::string md = fmt::format("\n## Not run ({} jobs)\n\nThese estimators need a signal that these tires and sources do not have, so their rows "
                               "are absent, not zero.\n\n| estimator | forces | jobs | why |\n|---|---|---|---|\n",
                               results["not_run"].size());
  for (const auto& [k, list] : groups) {
    std::string where;
    for (std::size_t i = 0; i < list.size() && i < 6; ++i) where += (i ? ", " : "") + list[i];
    if (list.size() > 6) where += fmt::format(", and {} more", list.size() - 6);
    md += fmt::format("| {} | {} | {} ({}) | {} |\n", MdCell(std::get<0>(k)), MdCell(std::get<1>(k)), list.size(), MdCell(where), MdCell(std::get<2>(k)));
  }
  return md;
}

namespace {

std::string ScoreWithInterval(const RankRow& r) {
  if (!r.score.value()) return "-";
  if (!std::isfinite(r.score_ci95.first)) return fmt::format("{:.1f}", *r.score.value());
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", *r.score.value(), r.score_ci95.first, r.score_ci95.second);
}

std::string StabilityMarkdown(const SplitHalfStability& st) {
  if (st.rows < 2) return "";
  std::string md = "\n## Stability of the ranking\n\nKendall's tau-b between the rows' ranking on the even instances (0, 2, 4...) and on the "
                   "odd ones, each row's mean score rounded to 0.1 (closer rows are tied; docs/metrics.md, \"Rank groups\"): ";
  md += fmt::format("{:.3f} over all {} rows", st.tau_all, st.rows);
  for (const ForceTable t : kForceTables)
    if (st.tau.count(t)) md += fmt::format("; {} {:.3f} ({} rows)", ForceTableKey(t), st.tau.at(t), st.table_rows.at(t));
  return md + ". 1: the two halves rank the rows alike; 0: no relation.\n";
}

// One table per dataset entry (its instances pooled), beside the pooled one:
// rank, group, score and interval, median rank within the entry's jobs.
// Claims against their evidence (docs/estimators.md, "Claims and their
// evidence"), per estimator and force source over its jobs: the means of the
// per-job shares, the largest share below the car's bound, and the samples
// converged more than kWrongClaimError off the truth. The table a log without
// a friction truth is read by.
std::string ClaimsMarkdown(const J& results) {
  struct Row {
    std::size_t jobs = 0, wrong_samples = 0, truth_jobs = 0, car_jobs = 0;
    double claimed = 0, raised = 0, below = 0, wide = 0, wrong = 0, car = 0, car_max = 0;
  };
  std::map<std::pair<std::string, std::string>, Row> rows;
  auto num = [](const J& j, const char* k) { return j.contains(k) && j[k].is_number() ? std::optional<double>(j[k].get<double>()) : std::nullopt; };
  for (const auto& j : results["jobs"]) {
    if (!j.contains(key::kClaimedShare)) continue;  // a job that did not run, or a results file before schema 4.4
    Row& r = rows[{j.value("estimator", ""), j.value("force", "")}];
    ++r.jobs;
    r.claimed += num(j, key::kClaimedShare).value_or(0);
    r.raised += num(j, key::kClaimPointBelow).value_or(0);
    r.below += num(j, key::kClaimBelowBound).value_or(0);
    r.wide += num(j, key::kClaimTooWide).value_or(0);
    if (const auto w = num(j, key::kWrongClaims)) {
      r.wrong += *w;
      ++r.truth_jobs;
    }
    r.wrong_samples += static_cast<std::size_t>(num(j, key::kWrongClaimSamples).value_or(0));
    if (const auto c = num(j, key::kBelowCarBound)) {
      r.car += *c;
      r.car_max = std::max(r.car_max, *c);
      ++r.car_jobs;
    }
  }
  if (rows.empty()) return "";
  std::string md =
      "\n## Claims against their evidence (per estimator and force source, means over its jobs of each job's share of the time)\n\n"
      "Converged: a point claimed. The claim guard: a point below its span's model-free bound (raised to it inside its interval), "
      "an interval wholly below it (withdrawn), an interval wider than 0.2 (reported without its point; docs/estimators.md, \"Claims and their evidence\"). Below the car's "
      "bound: the wheel's claim wholly below sqrt(ax^2 + ay^2) / g - 0.05 (mean, and the largest job's). Wrong: converged more than 0.15 "
      "off the truth (share of the time with a truth, and samples).\n\n"
      "| estimator | forces | jobs | converged | point below the bound | interval below the bound | wider than 0.2 | below the car's bound (max) | wrong (samples) |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  auto pct = [](double v, std::size_t n) { return n ? fmt::format("{:.1f} %", 100.0 * v / static_cast<double>(n)) : std::string("-"); };
  for (const auto& [k, r] : rows) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", MdCell(k.first), MdCell(k.second), r.jobs, pct(r.claimed, r.jobs),
                      pct(r.raised, r.jobs), pct(r.below, r.jobs), pct(r.wide, r.jobs),
                      r.car_jobs ? fmt::format("{} ({:.2f} %)", pct(r.car, r.car_jobs), 100.0 * r.car_max) : std::string("-"),
                      r.truth_jobs ? fmt::format("{} ({})", pct(r.wrong, r.truth_jobs), r.wrong_samples) : std::string("-"));
  }
  return md;
}

std::string PerDatasetMarkdown(const J& results) {
  std::vector<std::string> entries;
  std::map<std::string, std::size_t> instances;
  if (results.contains("datasets") && results["datasets"].is_array())
    for (const auto& d : results["datasets"]) {
      if (!d.is_object()) continue;
      const std::string e = d.contains("instance_of") && d["instance_of"].is_string() ? d["instance_of"].get<std::string>()
                            : d.contains("label") && d["label"].is_string()          ? d["label"].get<std::string>()
                                                                                     : std::string("?");
      if (!instances.count(e)) entries.push_back(e);
      ++instances[e];
    }
  if (entries.size() < 2) return "";  // the pooled table is the one dataset's
  std::string md = "\n## Per dataset (each entry's instances pooled; rank, group, interval and median rank over its jobs alone)\n";
  for (const auto& e : entries) {
    const std::vector<RankRow> rows = Rank(results, [&](const J& j) { return EntryOf(j) == e; });
    if (rows.empty()) continue;
    md += fmt::format("\n### {} ({} instance{})\n\n", MdCell(e), instances[e], instances[e] == 1 ? "" : "s");
    md += "| table | rank | group | estimator | forces | n | score [95 % CI] | median rank | same answers as |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows)
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", ForceTableKey(r.table), r.rank, r.rank_group, MdCell(r.estimator),
                        MdCell(r.force), r.n_jobs, ScoreWithInterval(r), std::isfinite(r.median_rank) ? fmt::format("{:g}", r.median_rank) : "-",
                        r.same_answers_as.empty() ? "-" : MdCell(r.same_answers_as));
  }
  return md;
}

}  // namespace

std::string TerminalSummary(const J& results, const std::string& folder, std::size_t top) {
  const std::vector<RankRow> v = Rank(results);
  std::size_t jobs = results.contains("jobs") && results["jobs"].is_array() ? results["jobs"].size() : 0;
  std::string out = fmt::format("suite {}: {} jobs, {} rows, score version {} (higher is better; 100 the truth, 0 the prior)\n",
                                TerminalText(results.value("suite", std::string("?"))), jobs, v.size(), TerminalText(results.value("score_version", std::string("?"))));
  bool scored = false;
  for (const auto& r : v) scored = scored || r.n_jobs > 0;
  if (!scored && !v.empty())
    out += "\nno job has a friction truth to score against: leaderboard.md's \"Claims against their evidence\" shows what each row claims\n";
  for (const ForceTable t : kForceTables) {
    if (!scored) break;
    std::vector<const RankRow*> rows;
    for (const auto& r : v)
      if (r.table == t) rows.push_back(&r);
    if (rows.empty()) continue;
    const std::size_t shown = std::min(top, rows.size());
    std::size_t wg = 5, we = 9, wf = 6;
    for (std::size_t i = 0; i < shown; ++i) {
      wg = std::max(wg, rows[i]->rank_group.size());
      we = std::max(we, TerminalText(rows[i]->estimator).size());
      wf = std::max(wf, TerminalText(rows[i]->force).size());
    }
    out += fmt::format("\n{} (top {} of {})\n", ForceTableTitle(t), shown, rows.size());
    out += fmt::format("  {:>4}  {:<{}}  {:<{}}  {:<{}}  {:>4}  {}\n", "rank", "group", wg, "estimator", we, "forces", wf, "n", "score [95 % CI]");
    for (std::size_t i = 0; i < shown; ++i) {
      const RankRow& r = *rows[i];
      out += fmt::format("  {:>4}  {:<{}}  {:<{}}  {:<{}}  {:>4}  {}{}\n", r.rank, r.rank_group, wg, TerminalText(r.estimator), we, TerminalText(r.force), wf,
                         r.n_jobs, ScoreWithInterval(r), r.same_answers_as.empty() ? "" : "  (same answers as " + TerminalText(r.same_answers_as) + ")");
    }
  }
  const SplitHalfStability st = StabilityOf(results);
  if (st.rows >= 2) out += fmt::format("\nranking stability (Kendall tau-b, even vs odd instances): {:.2f} over {} rows\n", st.tau_all, st.rows);
  const std::string f = TerminalText(folder);
  out += fmt::format("\nfull tables: {}/leaderboard.md; per job: {}/leaderboard.csv; results: {}/results.json; plots: {}/plots/\n", f, f, f, f);
  return out;
}

std::string LeaderboardMarkdown(const J& results) { return LeaderboardMarkdown(results, SeriesSource(results)); }

std::string LeaderboardMarkdown(const J& results, const SeriesSource& series_source) {
  // Overall: a row per estimator x force source (ranking.h), ranked within its table.
  const std::vector<RankRow> v = Rank(results);
  std::string md = fmt::format("# Leaderboard: suite `{}`\n\n{}\n\nScore version {} (docs/metrics.md).\n\n", MdCell(results["suite"].get<std::string>()),
                               MdCell(results["suite_description"].get<std::string>()), MdCell(results.value("score_version", "?")));
  // Timing pooled per estimator and force source (benchmarks/harness/timing.h).
  std::map<std::pair<std::string, std::string>, const J*> timing;
  if (results.contains("timing") && results["timing"].is_array())
    for (const auto& t : results["timing"])
      if (t.is_object() && t.contains("estimator") && t["estimator"].is_string() && t.contains("force") && t["force"].is_string())
        timing[{t["estimator"].get<std::string>(), t["force"].get<std::string>()}] = &t;
  auto tcell = [&](const RankRow& r, const char* key, double scale, const char* spec) -> std::string {
    const auto it = timing.find({r.estimator, r.force});
    if (it == timing.end() || !it->second->contains(key) || !(*it->second)[key].is_number()) return "-";
    return fmt::format(fmt::runtime(spec), (*it->second)[key].get<double>() / scale);
  };
  auto cell = [](const RowMean& m, const char* spec) { return m.value() ? fmt::format(fmt::runtime(spec), *m.value()) : std::string("-"); };
  md += "Group: rows that share a letter were not separated by paired Wilcoxon signed-rank tests on the jobs both ran (every pair "
        "of the table, Holm-corrected, alpha 0.05); n: the row's scored jobs; the interval: a hierarchical bootstrap of the mean "
        "(datasets, then instances, then wheels); median rank: over its jobs, among the table's rows that ran each; same answers as: "
        "a row above whose answers agree to 1e-6 at every sample of every job (docs/metrics.md, \"Rank groups\").\n\n";
  md += "Score: the skill of the answers' 90 % intervals over knowing nothing, 100 (1 - mean interval score / the prior's), "
        "every sample with a known truth weighted by its duration; 100 is the truth as a point, 0 is the prior [0, 2] (or no answer), "
        "below 0 worse than that. A row's score is the mean of its jobs'. Interval score: its mean and parts (width + miss below "
        "the truth's side of a claim too high + miss above). Diagnostics, not in the score: MAE of the converged points; coverage "
        "of their intervals (one count per window, with its 95 % Wilson interval); the share of time the interval's lower end was "
        "above the truth (a claim of more grip than the road has); the pinball loss of that lower end at tau 0.05; the ranked "
        "probability score of the road class; availability (share of time converged). Per sample: the estimator's whole compute "
        "divided by its samples / end to end with its observer. Solve p99: the 99th percentile of the updates that solved, pooled "
        "over the suite's jobs. Timing: this machine, this run (the timing table below).\n";
  for (const ForceTable table : kForceTables) {
    bool any = false;
    for (const auto& r : v) any = any || r.table == table;
    if (!any) continue;
    md += fmt::format("\n## {}\n\n", ForceTableTitle(table));
    md += "| rank | group | estimator | forces | n | score [95 % CI] | median rank | same answers as | interval score (width + below + above) | MAE | "
          "90 % coverage [95 % CI] (windows) | lower end above truth | pinball (lower, 0.05) | road class RPS | availability | per sample (ns): "
          "estimator / end to end | solve p99 (us, n) |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : v) {
      if (r.table != table) continue;
      const auto cov = r.coverage();
      const auto ci = r.coverage_interval();
      const std::string covs = cov ? fmt::format("{:.2f} [{:.2f}, {:.2f}] ({})", *cov, ci.first, ci.second, r.windows) : "-";
      const std::string is = r.interval_score.value()
                                 ? fmt::format("{:.3f} ({} + {} + {})", *r.interval_score.value(), cell(r.is_width, "{:.3f}"), cell(r.is_below, "{:.3f}"),
                                               cell(r.is_above, "{:.3f}"))
                                 : "-";
      const std::string solve = tcell(r, "solve_p99_ns", 1000.0, "{:.1f}");
      const std::string solves = tcell(r, "solves", 1.0, "{:.0f}");
      const std::string score = ScoreWithInterval(r);
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.rank, r.rank_group,
                        MdCell(r.estimator), MdCell(r.force), r.n_jobs, score,
                        std::isfinite(r.median_rank) ? fmt::format("{:g}", r.median_rank) : "-",
                        r.same_answers_as.empty() ? "-" : MdCell(r.same_answers_as), is, cell(r.mae, "{:.3f}"), covs, cell(r.bound_above_truth, "{:.3f}"),
                        cell(r.pinball_lower, "{:.4f}"), cell(r.road_class_rps, "{:.3f}"), cell(r.availability, "{:.2f}"),
                        tcell(r, "per_sample_ns", 1.0, "{:.0f}") + " / " + tcell(r, "end_to_end_ns_per_sample", 1.0, "{:.0f}"),
                        solve == "-" ? "-" : fmt::format("{} ({})", solve, solves));
    }
  }
  md += StabilityMarkdown(StabilityOf(results));
  md += PerDatasetMarkdown(results);
  md += ClaimsMarkdown(results);
  if (!timing.empty()) {
    md += "\n## Timing (pooled per estimator and force source; medians over the repetitions)\n\n";
    md += "Estimator: the estimator's own updates per sample; observer: the force source's Update calls per sample, on samples built "
          "beforehand (0 where the estimator runs its own filters); solve and fit (the solver alone) percentiles in microseconds over n "
          "solves per repetition; wall clock. CPU: the same on the thread's CPU clock, which a busy machine's preemptions do not advance "
          "(the gate compares these); its solve percentiles are over the n sampled solves (core/stopwatch.h, docs/metrics.md \"Timing\").";
    if (results.contains("reference_workload_cpu_ns") && results["reference_workload_cpu_ns"].is_number())
      md += fmt::format(" Reference workload: {:.0f} us wall, {:.0f} us CPU (median of {} passes, one after each repetition of each job).",
                        results.value("reference_workload_ns", 0.0) / 1000, results["reference_workload_cpu_ns"].get<double>() / 1000,
                        results.value("reference_workload_passes", 0));
    md += "\n\n| estimator | forces | estimator (ns/sample) | observer (ns/sample) | end to end (ns/sample) | solve p50 | solve p99 | solve max | fit p50 | "
          "fit p99 | fit max | n | CPU: estimator / observer (ns/sample) | CPU: solve p50 / p99 (n sampled) | repetitions |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : v) {
      if (!timing.count({r.estimator, r.force})) continue;
      const std::string cpu = tcell(r, "per_sample_cpu_ns", 1.0, "{:.0f}");
      const std::string cpu_solve = tcell(r, "solve_p99_cpu_ns", 1000.0, "{:.1f}");
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", MdCell(r.estimator), MdCell(r.force),
                        tcell(r, "per_sample_ns", 1.0, "{:.0f}"), tcell(r, "observer_ns_per_sample", 1.0, "{:.0f}"),
                        tcell(r, "end_to_end_ns_per_sample", 1.0, "{:.0f}"), tcell(r, "solve_p50_ns", 1000.0, "{:.1f}"),
                        tcell(r, "solve_p99_ns", 1000.0, "{:.1f}"), tcell(r, "solve_max_ns", 1000.0, "{:.1f}"),
                        tcell(r, "fit_p50_ns", 1000.0, "{:.1f}"), tcell(r, "fit_p99_ns", 1000.0, "{:.1f}"),
                        tcell(r, "fit_max_ns", 1000.0, "{:.1f}"), tcell(r, "solves", 1.0, "{:.0f}"),
                        cpu == "-" ? "-" : cpu + " / " + tcell(r, "observer_cpu_ns_per_sample", 1.0, "{:.0f}"),
                        cpu_solve == "-" ? "-"
                                         : fmt::format("{} / {} ({})", tcell(r, "solve_p50_cpu_ns", 1000.0, "{:.1f}"), cpu_solve,
                                                       tcell(r, "cpu_solves", 1.0, "{:.0f}")),
                        tcell(r, "repetitions", 1.0, "{:.0f}"));
    }
  }
  // Per road state: mean estimate over the segment's second half and its error.
  md += "\n## Per road state (mean estimate over each segment's second half, and the mean |error| over its converged samples; `-`: no estimate, the data gave only a bound; instance 0 of each dataset)\n\n";
  std::set<std::string> roads;
  for (const auto& j : results["jobs"])
    for (const auto& s : j["segments"]) roads.insert(s["road"].get<std::string>());
  md += "| estimator | forces | dataset | wheel |";
  for (const auto& r : roads) md += fmt::format(" {} |", MdCell(r));
  md += "\n|---|---|---|---|";
  for (std::size_t i = 0; i < roads.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& j : results["jobs"]) {
    if (NumberAt(j, "instance").value_or(0) > 0) continue;  // instances k > 0 are in the pooled rows, not listed
    md += fmt::format("| {} | {} | {} | {} |", MdCell(j["estimator"].get<std::string>()), MdCell(j["force"].get<std::string>()),
                      MdCell(j["dataset"].get<std::string>()), MdCell(j["wheel"].get<std::string>()));
    for (const auto& road : roads) {
      std::string cell = " |";
      for (const auto& s : j["segments"])
        if (s["road"] == road)
          cell = fmt::format(" {} (true {}, err {}) |", Fmt(s["mean_second_half"]), Fmt(s["true_mu"], "{:.2f}"), Fmt(s["abs_error"]));
      md += cell;
    }
    md += "\n";
  }
  md += RoadTable(results);
  md += CrossTireTable(results);
  if (results["suite"] == "paper") {
    md += "\n## Next to the seed paper (front-left wheel; seed Table I: estimate, mean force error; Table II: windows 1, 2)\n\n";
    md += "| road (true mu) | seed Table I | seed Table II | lm on ukf: windows 1, 2 | lm-seed on ukf: windows 1, 2 | mean force error lm on ukf (N) |\n";
    md += "|---|---|---|---|---|---|\n";
    const std::vector<std::array<const char*, 4>> seed = {{"dry", "0.9361, 70.7 N", "0.9362, 0.9088", "0.9"},
                                                          {"wet", "0.9301 (printed), 174.8 N", "0.6354, 0.6350", "0.6"},
                                                          {"snow", "0.2284, 641.0 N", "0.3686, 0.2282", "0.2"},
                                                          {"ice", "0.0667, 179.6 N", "0.0987, 0.0794", "0.05"}};
    // The estimate a window fit produced: held from the window's last sample
    // (2000 and 4000 samples into each road's run) until the next fit.
    auto windows = [&](const std::string& est, const std::string& road, bool force_err) -> std::string {
      for (std::size_t ji = 0; ji < results["jobs"].size(); ++ji) {
        const J& j = results["jobs"][ji];
        if (j["estimator"] != est || j["force"] != "ukf" || j["wheel"] != "fl") continue;
        if (force_err) {
          for (const auto& seg : j["segments"])
            if (seg["road"] == road) return Fmt(seg["force_error_n"], "{:.0f}");
          return "-";
        }
        const JobSeries series = series_source.Get(ji);
        double first = -1;
        for (const auto& p : series)
          if (!std::isnan(p[3]) && RoadClass(p[3]) == road) {
            first = p[0];
            break;
          }
        std::string out;
        for (int w = 1; w <= 2; ++w) {
          const double target = first + (2000.0 * w - 1) / 426.0;
          std::string v = "-";
          for (const auto& p : series)
            if (p[0] >= target - 1e-9) {
              v = !std::isnan(p[1]) ? fmt::format("{:.4f}", p[1]) : !std::isnan(p[2]) ? fmt::format("bound {:.3f}", p[2]) : "-";
              break;
            }
          out += (w == 1 ? "" : ", ") + v;
        }
        return out;
      }
      return "-";
    };
    for (const auto& s : seed)
      md += fmt::format("| {} ({}) | {} | {} | {} | {} | {} |\n", s[0], s[3], s[1], s[2], windows("lm", s[0], false),
                        windows("lm-seed", s[0], false), windows("lm", s[0], true));
  }
  md += NotRunTable(results);
  return md;
}

void WriteRunFolder(const J& results, OutputFolder& out) {
  // results.json in pieces, one job at a time: never held whole as text.
  const SeriesSource series(results);
  {
    J before, after;
    bool past = false;
    for (const auto& [k, v] : results.items()) {
      if (k == "jobs") past = true;
      else (past ? after : before)[k] = v;
    }
    const J& jobs = results["jobs"];
    out.Write("results.json", ResultsJsonHead(before, jobs.empty()));
    for (std::size_t i = 0; i < jobs.size(); ++i) out.Append("results.json", ResultsJsonJob(jobs[i]) + (i + 1 < jobs.size() ? ",\n" : "\n ]"));
    out.Append("results.json", ResultsJsonTail(after));
  }
  out.Write("leaderboard.md", LeaderboardMarkdown(results, series));
  out.Write("leaderboard.csv", LeaderboardCsv(results));
  std::vector<std::size_t> all(results["jobs"].size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::set<std::string> plot_names;
  WritePlots(results["jobs"], all, [&](std::size_t i) { return series.Get(i); }, out, plot_names);
  out.Write("plots/error-per-road.svg", ErrorBars(results));
  nlohmann::ordered_json marker;
  marker["written_by"] = "mubench";
  marker["schema"] = results.contains("schema") ? results["schema"] : J();
  out.Commit(marker.dump() + "\n");
}

struct RunWriter::State {
  OutputFolder& out;
  std::mutex mu;
  J head;
  bool paper = false;
  std::map<std::size_t, std::pair<J, JobSeries>> pending;  // finished, waiting for the jobs before them
  std::size_t next = 0;
  J jobs = J::array();  // metrics only
  J not_run = J::array();  // jobs whose estimator's inputs this tire and source lack
  std::vector<JobSeries> kept;  // series the leaderboard reads (paper table), by job index
  TimingPools timing;
  std::string group_dataset;
  std::vector<std::size_t> group;  // this dataset's jobs, for its plots
  std::map<std::size_t, JobSeries> group_series;
  std::set<std::string> plot_names;  // the plots written so far (names kept apart across groups)
  std::string leaderboard;
  explicit State(OutputFolder& o) : out(o) {}

  void FlushGroup() {
    if (group.empty()) return;
    WritePlots(jobs, group, [&](std::size_t i) { return group_series.at(i); }, out, plot_names);
    group.clear();
    group_series.clear();
  }
};

RunWriter::RunWriter(const Suite& suite, OutputFolder& out, int shard_index, int shard_count, int repeat_updates)
    : s_(std::make_unique<State>(out)) {
  s_->head = ResultsHeader(suite, shard_index, shard_count, repeat_updates);
  s_->paper = suite.name == "paper";
}

RunWriter::~RunWriter() = default;

void RunWriter::Add(std::size_t index, const JobResult& job) {
  J j = JobJson(job, false);
  JobSeries series = job.not_run.empty() && job.instance == 0 ? SeriesOf(job) : JobSeries{};
  std::lock_guard<std::mutex> lock(s_->mu);
  State& st = *s_;
  st.pending.emplace(index, std::make_pair(std::move(j), std::move(series)));
  for (auto it = st.pending.find(st.next); it != st.pending.end(); it = st.pending.find(st.next)) {
    auto [jj, ser] = std::move(it->second);
    st.pending.erase(it);
    if (jj.contains("not_run")) {  // listed apart: no metrics to write or rank
      st.not_run.push_back(std::move(jj));
      ++st.next;
      continue;
    }
    const std::size_t at = st.jobs.size();  // its place among the jobs that ran
    if (at == 0) st.out.Write("results.json", ResultsJsonHead(st.head, false));
    else st.out.Append("results.json", ",\n");
    J full = jj;
    full["series"] = SeriesJson(ser);
    st.out.Append("results.json", ResultsJsonJob(full));  // the list closes in Finish: more jobs may follow
    st.timing.Add(jj);
    jj.erase("timing");  // the raw timings are pooled; the leaderboard needs the summary only
    const std::string dataset = jj["dataset"].get<std::string>();
    if (dataset != st.group_dataset) {
      st.FlushGroup();
      st.group_dataset = dataset;
    }
    st.group.push_back(at);
    if (st.paper && jj["force"] == "ukf" && jj["wheel"] == "fl" && (jj["estimator"] == "lm" || jj["estimator"] == "lm-seed")) {
      st.kept.resize(at + 1);
      st.kept[at] = ser;
    }
    st.group_series.emplace(at, std::move(ser));
    st.jobs.push_back(std::move(jj));
    ++st.next;
  }
}

J RunWriter::Finish() {
  State& st = *s_;
  std::lock_guard<std::mutex> lock(st.mu);
  if (!st.pending.empty()) throw InputError(fmt::format("internal: job {} never finished", st.next));
  if (st.jobs.empty()) st.out.Write("results.json", ResultsJsonHead(st.head, true));
  else st.out.Append("results.json", "\n ]");
  J after;
  after["timing"] = st.timing.Rows();
  after["not_run"] = st.not_run;
  AddReference(st.timing.Reference(), after);
  {
    J jobs_only;
    jobs_only["jobs"] = st.jobs;
    after["rows"] = RowsJson(Rank(jobs_only));
    after["stability"] = StabilityJson(StabilityOf(jobs_only));
  }
  st.out.Append("results.json", ResultsJsonTail(after));
  st.FlushGroup();
  J results = st.head;
  results["jobs"] = std::move(st.jobs);
  for (const char* k : {"timing", "not_run", "reference_workload_ns", "reference_workload_cpu_ns", "reference_workload_passes", "rows", "stability"})
    results[k] = after[k];
  st.kept.resize(results["jobs"].size());
  const SeriesSource series(results, &st.kept);
  st.leaderboard = LeaderboardMarkdown(results, series);
  st.out.Write("leaderboard.md", st.leaderboard);
  st.out.Write("leaderboard.csv", LeaderboardCsv(results));
  st.out.Write("plots/error-per-road.svg", ErrorBars(results));
  nlohmann::ordered_json marker;
  marker["written_by"] = "mubench";
  marker["schema"] = results["schema"];
  st.out.Commit(marker.dump() + "\n");
  return results;
}

const std::string& RunWriter::leaderboard() const { return s_->leaderboard; }

void WriteRunFolder(const J& results, const std::string& dir, bool force) {
  OutputFolder out(dir, force);
  WriteRunFolder(results, out);
}

}  // namespace mubench
