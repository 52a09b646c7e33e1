#include "benchmarks/harness/timing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/quantile.h"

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

}  // namespace

void AddJobTiming(const JobTiming& t, J& job) {
  const double n = static_cast<double>(std::max<std::size_t>(t.samples, 1));
  std::vector<double> per_sample, solves, fits;
  J compute = J::array(), solve = J::array(), fit = J::array();
  for (const auto& r : t.runs) {
    per_sample.push_back(r.compute_ns / n);
    solves.insert(solves.end(), r.solve_ns.begin(), r.solve_ns.end());
    fits.insert(fits.end(), r.fit_ns.begin(), r.fit_ns.end());
    compute.push_back(Ns(r.compute_ns));
    J s = J::array(), f = J::array();
    for (double x : r.solve_ns) s.push_back(Ns(x));
    for (double x : r.fit_ns) f.push_back(Ns(x));
    solve.push_back(s);
    fit.push_back(f);
  }
  const double ps = per_sample.empty() ? 0.0 : Quantile(per_sample, 0.5);
  job["per_sample_ns"] = std::round(ps * 10) / 10;
  job["observer_ns_per_sample"] = std::round(t.observer_ns / n * 10) / 10;
  job["end_to_end_ns_per_sample"] = std::round((ps + t.observer_ns / n) * 10) / 10;
  job["solves"] = t.runs.empty() ? 0 : t.runs.front().solve_ns.size();
  job["solve_p50_ns"] = NsOrNull(solves, 0.5);
  job["solve_p99_ns"] = NsOrNull(solves, 0.99);
  job["solve_max_ns"] = solves.empty() ? J(nullptr) : Ns(Max(solves));
  job["fit_p50_ns"] = NsOrNull(fits, 0.5);
  job["fit_p99_ns"] = NsOrNull(fits, 0.99);
  job["fit_max_ns"] = fits.empty() ? J(nullptr) : Ns(Max(fits));
  job["timing"] = {{"samples", t.samples}, {"observer_ns", Ns(t.observer_ns)}, {"compute_ns", compute}, {"solve_ns", solve}, {"fit_ns", fit}};
}

void TimingPools::Add(const J& j) {
  if (!j.contains("timing") || !j["timing"].is_object()) return;
  const J& t = j["timing"];
  const auto key = std::make_pair(j.value("estimator", ""), j.value("force", ""));
  if (!pools_.count(key)) order_.push_back(key);
  Pool& p = pools_[key];
  const auto compute = Numbers(t.value("compute_ns", J()));
  // Repetitions pool index by index; a job with fewer limits the pool to them.
  const std::size_t reps = p.jobs == 0 ? compute.size() : std::min(p.compute.size(), compute.size());
  p.compute.resize(reps, 0.0);
  p.solve.resize(reps);
  p.fit.resize(reps);
  for (std::size_t r = 0; r < reps; ++r) {
    p.compute[r] += compute[r];
    const auto s = Numbers(t["solve_ns"].is_array() && r < t["solve_ns"].size() ? t["solve_ns"][r] : J());
    const auto f = Numbers(t["fit_ns"].is_array() && r < t["fit_ns"].size() ? t["fit_ns"][r] : J());
    p.solve[r].insert(p.solve[r].end(), s.begin(), s.end());
    p.fit[r].insert(p.fit[r].end(), f.begin(), f.end());
    if (r == 0) p.solves += s.size();
  }
  ++p.jobs;
  p.samples += t.value("samples", std::size_t{0});
  p.observer_ns += t.value("observer_ns", 0.0);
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
        s50.push_back(Quantile(p.solve[r], 0.5));
        s99.push_back(Quantile(p.solve[r], 0.99));
        smax.push_back(Max(p.solve[r]));
      }
      if (!p.fit[r].empty()) {
        f50.push_back(Quantile(p.fit[r], 0.5));
        f99.push_back(Quantile(p.fit[r], 0.99));
        fmax.push_back(Max(p.fit[r]));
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
