#include "benchmarks/harness/timing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/quantile.h"
#include "core/stopwatch.h"
#include "estimators/dugoff_window.h"

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

// Timings are whole nanoseconds in the files: finer is noise.
J Ns(double v) { return J(std::llround(v)); }
J NsOrNull(const std::vector<double>& v, double q) { return v.empty() ? J(nullptr) : Ns(Quantile(v, q)); }
J Median(std::vector<double> v) { return v.empty() ? J(nullptr) : Ns(QuantileInPlace(v, 0.5)); }
double Max(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

std::vector<double> Numbers(const J& a) {
  std::vector<double> v;
  if (a.is_array())
    for (const auto& x : a)
      if (x.is_number()) v.push_back(x.get<double>());
  return v;
}

// A repetition's solve (or fit) times as stored: the values themselves up to
// kRawTimes, beyond that a histogram with kBucketsPerDoubling buckets per
// doubling (2.2 % wide) and the exact maximum, so a job that solves at every
// sample does not store every time. Pools merge either form.
constexpr std::size_t kRawTimes = 256;
constexpr std::size_t kRawPool = 100000;  // a pool's exact values at most; beyond, its histogram
constexpr double kBucketsPerDoubling = 32;

int Bucket(double ns) { return static_cast<int>(std::floor(kBucketsPerDoubling * std::log2(std::max(ns, 1.0)))); }
double BucketValue(int b) { return std::exp2((b + 0.5) / kBucketsPerDoubling); }

J TimesJson(const std::vector<double>& v) {
  if (v.size() <= kRawTimes) {
    J a = J::array();
    for (double x : v) a.push_back(Ns(x));
    return a;
  }
  std::map<int, std::size_t> h;
  for (double x : v) ++h[Bucket(x)];
  J buckets = J::array();
  for (const auto& [b, c] : h) buckets.push_back({b, c});
  return {{"count", v.size()}, {"max_ns", Ns(Max(v))}, {"buckets_per_doubling", kBucketsPerDoubling}, {"histogram", buckets}};
}

}  // namespace

void TimeSet::Add(const J& part) {
  if (part.is_array()) {
    for (const auto& x : part)
      if (x.is_number()) {
        const double v = x.get<double>();
        ++count_;
        max_ = std::max(max_, v);
        if (hist_.empty()) raw_.push_back(v);
        else ++hist_[Bucket(v)];
        if (raw_.size() > kRawPool) {  // a large pool keeps a histogram, not every time
          for (double y : raw_) ++hist_[Bucket(y)];
          raw_.clear();
        }
      }
    return;
  }
  if (!part.is_object() || !part.contains("histogram") || !part["histogram"].is_array()) return;
  for (double v : raw_) ++hist_[Bucket(v)];  // from now on the pool is a histogram
  raw_.clear();
  for (const auto& bc : part["histogram"])
    if (bc.is_array() && bc.size() == 2 && bc[0].is_number_integer() && bc[1].is_number_unsigned() && std::abs(bc[0].get<long long>()) < 100000) {
      hist_[bc[0].get<int>()] += bc[1].get<std::size_t>();
      count_ += bc[1].get<std::size_t>();
    }
  if (part.contains("max_ns") && part["max_ns"].is_number()) max_ = std::max(max_, part["max_ns"].get<double>());
}

double TimeSet::Quantile(double q) const {
  if (count_ == 0) return 0.0;
  if (hist_.empty()) return mubench::Quantile(raw_, q);
  const auto k = static_cast<std::size_t>(std::floor(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_ - 1)));
  std::size_t seen = 0;
  for (const auto& [b, c] : hist_) {
    seen += c;
    if (seen > k) return std::min(BucketValue(b), max_);
  }
  return max_;
}

ReferencePass TimeReferencePass() {
  // Built once per thread: the pass times the cost evaluations only.
  thread_local const DugoffWindow w = [] {
    DugoffWindow x;
    for (int i = 0; i < 2000; ++i) {
      const double a = 0.001 + 0.1 * (i % 100) / 100.0;
      x.Add({0, -1000.0 - i, 4000.0, a, 60000.0});
    }
    return x;
  }();
  volatile double sink = 0;
  const Stopwatch sw;
  for (int k = 0; k < 200; ++k) sink = sink + w.Cost(0.3 + 1e-4 * k);
  return {sw.WallNs(), sw.CpuNs()};
}

void AddJobTiming(const JobTiming& t, J& job) {
  const double n = static_cast<double>(std::max<std::size_t>(t.samples, 1));
  std::vector<double> per_sample, per_sample_cpu, solves, fits, solves_cpu;
  J compute = J::array(), compute_cpu = J::array(), solve = J::array(), fit = J::array(), solve_cpu = J::array();
  J reference = J::array(), reference_cpu = J::array();
  for (const auto& r : t.runs) {
    per_sample.push_back(r.compute_ns / n);
    per_sample_cpu.push_back(r.compute_cpu_ns / n);
    solves.insert(solves.end(), r.solve_ns.begin(), r.solve_ns.end());
    fits.insert(fits.end(), r.fit_ns.begin(), r.fit_ns.end());
    solves_cpu.insert(solves_cpu.end(), r.solve_cpu_ns.begin(), r.solve_cpu_ns.end());
    compute.push_back(Ns(r.compute_ns));
    compute_cpu.push_back(Ns(r.compute_cpu_ns));
    solve.push_back(TimesJson(r.solve_ns));
    fit.push_back(TimesJson(r.fit_ns));
    solve_cpu.push_back(TimesJson(r.solve_cpu_ns));
    reference.push_back(Ns(r.reference_ns));
    reference_cpu.push_back(Ns(r.reference_cpu_ns));
  }
  const double ps = per_sample.empty() ? 0.0 : Quantile(per_sample, 0.5);
  const double ps_cpu = per_sample_cpu.empty() ? 0.0 : Quantile(per_sample_cpu, 0.5);
  job["per_sample_ns"] = std::round(ps * 10) / 10;
  job["per_sample_cpu_ns"] = std::round(ps_cpu * 10) / 10;
  job["observer_ns_per_sample"] = std::round(t.observer_ns / n * 10) / 10;
  job["observer_cpu_ns_per_sample"] = std::round(t.observer_cpu_ns / n * 10) / 10;
  job["end_to_end_ns_per_sample"] = std::round((ps + t.observer_ns / n) * 10) / 10;
  job["end_to_end_cpu_ns_per_sample"] = std::round((ps_cpu + t.observer_cpu_ns / n) * 10) / 10;
  job["solves"] = t.runs.empty() ? 0 : t.runs.front().solve_ns.size();
  job["solve_p50_ns"] = NsOrNull(solves, 0.5);
  job["solve_p99_ns"] = NsOrNull(solves, 0.99);
  job["solve_max_ns"] = solves.empty() ? J(nullptr) : Ns(Max(solves));
  job["solve_p50_cpu_ns"] = NsOrNull(solves_cpu, 0.5);
  job["solve_p99_cpu_ns"] = NsOrNull(solves_cpu, 0.99);
  job["fit_p50_ns"] = NsOrNull(fits, 0.5);
  job["fit_p99_ns"] = NsOrNull(fits, 0.99);
  job["fit_max_ns"] = fits.empty() ? J(nullptr) : Ns(Max(fits));
  job["timing"] = {{"samples", t.samples},         {"observer_ns", Ns(t.observer_ns)}, {"observer_cpu_ns", Ns(t.observer_cpu_ns)},
                   {"compute_ns", compute},        {"compute_cpu_ns", compute_cpu},    {"solve_ns", solve},
                   {"solve_cpu_ns", solve_cpu},    {"fit_ns", fit},                    {"reference_ns", reference},
                   {"reference_cpu_ns", reference_cpu}};
}

void TimingPools::Add(const J& j) {
  if (!j.contains("timing") || !j["timing"].is_object()) return;
  const J& t = j["timing"];
  // Read defensively (results read back from files are validated, but a pool must never crash on one).
  auto field = [&](const char* k) { return t.contains(k) ? t[k] : J(); };
  const auto key = std::make_pair(j.contains("estimator") && j["estimator"].is_string() ? j["estimator"].get<std::string>() : "",
                                  j.contains("force") && j["force"].is_string() ? j["force"].get<std::string>() : "");
  if (!pools_.count(key)) order_.push_back(key);
  Pool& p = pools_[key];
  const auto compute = Numbers(field("compute_ns"));
  const auto compute_cpu = Numbers(field("compute_cpu_ns"));
  const auto reference_cpu = Numbers(field("reference_cpu_ns"));
  const J solve = field("solve_ns"), fit = field("fit_ns"), solve_cpu = field("solve_cpu_ns");
  // CPU timings (schema 3.4) pool only while every job of the pool has them.
  p.cpu = p.cpu && compute_cpu.size() == compute.size() && reference_cpu.size() == compute.size() && solve_cpu.is_array() &&
          solve_cpu.size() == compute.size();
  // Repetitions pool index by index; a job with fewer limits the pool to them.
  const std::size_t reps = p.jobs == 0 ? compute.size() : std::min(p.compute.size(), compute.size());
  p.compute.resize(reps, 0.0);
  p.compute_cpu.resize(reps, 0.0);
  p.solve.resize(reps);
  p.fit.resize(reps);
  p.solve_cpu.resize(reps);
  p.reference_cpu.resize(reps);
  for (std::size_t r = 0; r < reps; ++r) {
    p.compute[r] += compute[r];
    const std::size_t before = p.solve[r].count();
    p.solve[r].Add(solve.is_array() && r < solve.size() ? solve[r] : J());
    p.fit[r].Add(fit.is_array() && r < fit.size() ? fit[r] : J());
    if (r == 0) p.solves += p.solve[r].count() - before;
    if (p.cpu) {
      p.compute_cpu[r] += compute_cpu[r];
      p.solve_cpu[r].Add(solve_cpu[r]);
      p.reference_cpu[r].push_back(reference_cpu[r]);
    }
  }
  ++p.jobs;
  const J samples = field("samples"), observer = field("observer_ns"), observer_cpu = field("observer_cpu_ns");
  if (samples.is_number_unsigned()) p.samples += samples.get<std::size_t>();
  if (observer.is_number() && observer.get<double>() >= 0) p.observer_ns += observer.get<double>();
  if (observer_cpu.is_number() && observer_cpu.get<double>() >= 0) p.observer_cpu_ns += observer_cpu.get<double>();
  for (double x : Numbers(field("reference_ns")))
    if (x > 0) reference_wall_.push_back(x);
  for (double x : reference_cpu)
    if (x > 0) reference_cpu_.push_back(x);
}

ReferenceSummary TimingPools::Reference() const {
  ReferenceSummary r;
  r.passes = reference_wall_.size();
  if (!reference_wall_.empty()) r.wall_ns = Quantile(reference_wall_, 0.5);
  if (!reference_cpu_.empty()) r.cpu_ns = Quantile(reference_cpu_, 0.5);
  return r;
}

J TimingPools::Rows() const {
  J out = J::array();
  for (const auto& key : order_) {
    const Pool& p = pools_.at(key);
    const double n = static_cast<double>(std::max<std::size_t>(p.samples, 1));
    std::vector<double> per_sample, s50, s99, smax, f50, f99, fmax;
    for (std::size_t r = 0; r < p.compute.size(); ++r) {
      per_sample.push_back(p.compute[r] / n);
      if (!p.solve[r].empty()) {
        s50.push_back(p.solve[r].Quantile(0.5));
        s99.push_back(p.solve[r].Quantile(0.99));
        smax.push_back(p.solve[r].max());
      }
      if (!p.fit[r].empty()) {
        f50.push_back(p.fit[r].Quantile(0.5));
        f99.push_back(p.fit[r].Quantile(0.99));
        fmax.push_back(p.fit[r].max());
      }
    }
    J row;
    row["estimator"] = key.first;
    row["force"] = key.second;
    row["jobs"] = p.jobs;
    row["samples"] = p.samples;
    row["repetitions"] = p.compute.size();
    row["solves"] = p.solves;
    const double ps = per_sample.empty() ? 0.0 : Quantile(per_sample, 0.5);
    row["per_sample_ns"] = std::round(ps * 10) / 10;
    row["observer_ns_per_sample"] = std::round(p.observer_ns / n * 10) / 10;
    row["end_to_end_ns_per_sample"] = std::round((ps + p.observer_ns / n) * 10) / 10;
    row["solve_p50_ns"] = Median(s50);
    row["solve_p99_ns"] = Median(s99);
    row["solve_max_ns"] = Median(smax);
    row["fit_p50_ns"] = Median(f50);
    row["fit_p99_ns"] = Median(f99);
    row["fit_max_ns"] = Median(fmax);
    J reps = {{"per_sample_ns", J::array()}, {"solve_p99_ns", J::array()}};
    for (double v : per_sample) reps["per_sample_ns"].push_back(std::round(v * 10) / 10);
    for (double v : s99) reps["solve_p99_ns"].push_back(Ns(v));
    // The thread CPU clock (schema 3.4): per repetition, the pool's per-sample
    // cost and sampled solve p99 with the median of the reference passes its
    // jobs timed right after that repetition (the gate's ratios).
    if (p.cpu && p.jobs > 0) {
      std::vector<double> ps_cpu, s50_cpu, s99_cpu, refs;
      J by_ps = J::array(), by_s99 = J::array(), by_ref = J::array();
      for (std::size_t r = 0; r < p.compute_cpu.size(); ++r) {
        ps_cpu.push_back(p.compute_cpu[r] / n);
        by_ps.push_back(std::round(ps_cpu.back() * 10) / 10);
        const double ref = p.reference_cpu[r].empty() ? 0.0 : Quantile(p.reference_cpu[r], 0.5);
        by_ref.push_back(Ns(ref));
        refs.insert(refs.end(), p.reference_cpu[r].begin(), p.reference_cpu[r].end());
        if (!p.solve_cpu[r].empty()) {
          s50_cpu.push_back(p.solve_cpu[r].Quantile(0.5));
          s99_cpu.push_back(p.solve_cpu[r].Quantile(0.99));
          by_s99.push_back(Ns(s99_cpu.back()));
        } else {
          by_s99.push_back(nullptr);  // no solve of this repetition was sampled
        }
      }
      const double pc = ps_cpu.empty() ? 0.0 : Quantile(ps_cpu, 0.5);
      row["per_sample_cpu_ns"] = std::round(pc * 10) / 10;
      row["observer_cpu_ns_per_sample"] = std::round(p.observer_cpu_ns / n * 10) / 10;
      row["end_to_end_cpu_ns_per_sample"] = std::round((pc + p.observer_cpu_ns / n) * 10) / 10;
      row["cpu_solves"] = p.solve_cpu.empty() ? 0 : p.solve_cpu.front().count();
      row["solve_p50_cpu_ns"] = Median(s50_cpu);
      row["solve_p99_cpu_ns"] = Median(s99_cpu);
      row["reference_cpu_ns"] = Median(refs);
      reps["per_sample_cpu_ns"] = by_ps;
      reps["solve_p99_cpu_ns"] = by_s99;
      reps["reference_cpu_ns"] = by_ref;
    }
    row["by_repetition"] = reps;
    out.push_back(row);
  }
  return out;
}

J PooledTiming(const J& jobs) {
  TimingPools pools;
  for (const auto& j : jobs) pools.Add(j);
  return pools.Rows();
}

}  // namespace mubench
