#include "benchmarks/harness/metrics.h"

#include <algorithm>
#include <cmath>

namespace mubench {

namespace {

constexpr double kWrong = 0.15;       // error of a confident wrong number
constexpr double kObservable = 0.6;   // peak utilisation below which abstaining is right

bool WithinBand(double mu, double truth) { return std::abs(mu - truth) <= std::max(0.05, 0.1 * truth); }

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

std::optional<double> Opt(const nlohmann::ordered_json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace

std::string RoadClass(double mu) {
  if (mu >= 0.75) return "dry";
  if (mu >= 0.4) return "wet";
  if (mu >= 0.12) return "snow";
  return "ice";
}

JobMetrics Score(const JobResult& r) {
  JobMetrics m;
  m.dataset = r.dataset;
  m.force = r.force;
  m.estimator = r.estimator;
  m.wheel = r.wheel;
  std::vector<Segment> segs = r.segments;
  if (segs.empty() && !r.samples.empty()) segs.push_back({r.samples.front().t, r.samples.back().t, "all", r.samples.front().true_mu});
  double err_abs = 0, err_sq = 0, conv_time = 0;
  std::size_t n_conv = 0, n_all = 0, n_unobs = 0, n_abst = 0, n_over = 0, n_class = 0, n_cls = 0, n_ct = 0;
  double f_err = 0;
  std::size_t n_ferr = 0;
  for (const auto& seg : segs) {
    SegmentMetrics s;
    s.road = seg.road;
    s.true_mu = seg.mu;
    double se = 0, sb = 0, sum2 = 0, last = NAN, fe = 0;
    std::size_t n2 = 0, nfe = 0, n_class_ok = 0, abstained = 0;
    std::optional<double> entered;
    const double mid = 0.5 * (seg.start_s + seg.end_s);
    for (const auto& x : r.samples) {
      if (x.t < seg.start_s - 1e-9 || x.t > seg.end_s + 1e-9) continue;
      ++s.samples;
      const double truth = std::isnan(x.true_mu) ? seg.mu : x.true_mu;
      const bool unobservable = !std::isnan(x.utilisation) && x.utilisation < kObservable;
      if (unobservable) {
        ++s.unobservable;
        if (x.status != MuStatus::kConverged) ++abstained;
      }
      if (x.fresh && x.force_error_n) {
        fe += *x.force_error_n;
        ++nfe;
      }
      if (x.status != MuStatus::kConverged || !x.mu || std::isnan(truth)) continue;
      ++s.converged;
      const double e = *x.mu - truth;
      se += e * e;
      sb += e;
      last = *x.mu;
      if (std::abs(e) > kWrong) ++n_over, s.overconfident += 1;
      if (RoadClass(*x.mu) == RoadClass(truth)) ++n_class_ok;
      if (x.t >= mid) sum2 += *x.mu, ++n2;
      if (WithinBand(*x.mu, truth)) {
        if (!entered) entered = x.t - seg.start_s;
      } else {
        entered.reset();  // left the band: it has not converged yet
      }
    }
    s.availability = s.samples ? static_cast<double>(s.converged) / s.samples : 0;
    if (s.converged) {
      s.final_estimate = last;
      s.rmse = std::sqrt(se / s.converged);
      s.bias = sb / s.converged;
      s.overconfident /= static_cast<double>(s.converged);
      s.classification = static_cast<double>(n_class_ok) / s.converged;
    }
    if (n2) {
      s.mean_second_half = sum2 / n2;
      if (!std::isnan(seg.mu)) s.abs_error = std::abs(*s.mean_second_half - seg.mu);
    }
    s.convergence_time_s = entered;
    if (s.unobservable) s.correct_abstention = static_cast<double>(abstained) / s.unobservable;
    if (nfe) s.force_error_n = fe / nfe;
    // Pool.
    n_all += s.samples;
    n_conv += s.converged;
    n_unobs += s.unobservable;
    n_abst += abstained;
    err_sq += se;
    if (s.abs_error) err_abs += *s.abs_error, ++n_cls;
    if (s.convergence_time_s) conv_time += *s.convergence_time_s, ++n_ct;
    n_class += n_class_ok;
    f_err += fe;
    n_ferr += nfe;
    m.segments.push_back(s);
  }
  m.availability = n_all ? static_cast<double>(n_conv) / n_all : 0;
  if (n_conv) {
    m.rmse = std::sqrt(err_sq / n_conv);
    m.overconfident = static_cast<double>(n_over) / n_conv;
    m.classification = static_cast<double>(n_class) / n_conv;
  }
  if (n_cls) m.mae = err_abs / n_cls;
  if (n_ct) m.convergence_time_s = conv_time / n_ct;
  if (n_unobs) m.correct_abstention = static_cast<double>(n_abst) / n_unobs;
  if (n_ferr) m.force_error_n = f_err / n_ferr;
  m.latency_median_ns = Quantile(r.latency_ns, 0.5);
  m.latency_p99_ns = Quantile(r.latency_ns, 0.99);
  m.latency_max_ns = r.latency_ns.empty() ? 0 : *std::max_element(r.latency_ns.begin(), r.latency_ns.end());
  // Composite (docs/metrics.md): accuracy where it answers, honesty, availability, classes.
  double accuracy = 0;
  std::size_t segs_scored = 0;
  for (const auto& s : m.segments) {
    if (std::isnan(s.true_mu)) continue;
    // A segment the data cannot determine (mostly below kObservable) counts
    // for accuracy only when the estimator answered anyway.
    const bool mostly_unobservable = 2 * s.unobservable >= s.samples;
    if (mostly_unobservable && !s.abs_error) continue;
    ++segs_scored;
    if (s.abs_error) accuracy += std::max(0.0, 1.0 - *s.abs_error / 0.2);
  }
  accuracy = segs_scored ? accuracy / segs_scored : 0;
  const double honesty = 0.5 * m.correct_abstention.value_or(1.0) + 0.5 * (1.0 - m.overconfident);
  m.score = 100.0 * (0.35 * accuracy + 0.35 * honesty + 0.15 * m.availability + 0.15 * m.classification.value_or(0.0));
  return m;
}

nlohmann::ordered_json ToJson(const JobMetrics& m) {
  using J = nlohmann::ordered_json;
  auto opt = [](const std::optional<double>& v) { return v ? J(*v) : J(nullptr); };
  J j;
  j["dataset"] = m.dataset;
  j["force"] = m.force;
  j["estimator"] = m.estimator;
  j["wheel"] = m.wheel;
  j["score"] = m.score;
  j["mae"] = opt(m.mae);
  j["rmse"] = opt(m.rmse);
  j["convergence_time_s"] = opt(m.convergence_time_s);
  j["availability"] = m.availability;
  j["correct_abstention"] = opt(m.correct_abstention);
  j["overconfident"] = m.overconfident;
  j["classification"] = opt(m.classification);
  j["force_error_n"] = opt(m.force_error_n);
  j["latency_median_ns"] = m.latency_median_ns;
  j["latency_p99_ns"] = m.latency_p99_ns;
  j["latency_max_ns"] = m.latency_max_ns;
  J segs = J::array();
  for (const auto& s : m.segments) {
    J o;
    o["road"] = s.road;
    o["true_mu"] = std::isnan(s.true_mu) ? J(nullptr) : J(s.true_mu);
    o["final_estimate"] = opt(s.final_estimate);
    o["mean_second_half"] = opt(s.mean_second_half);
    o["abs_error"] = opt(s.abs_error);
    o["rmse"] = opt(s.rmse);
    o["bias"] = opt(s.bias);
    o["convergence_time_s"] = opt(s.convergence_time_s);
    o["availability"] = s.availability;
    o["correct_abstention"] = opt(s.correct_abstention);
    o["overconfident"] = s.overconfident;
    o["classification"] = opt(s.classification);
    o["force_error_n"] = opt(s.force_error_n);
    o["samples"] = s.samples;
    o["unobservable"] = s.unobservable;
    o["converged"] = s.converged;
    segs.push_back(o);
  }
  j["segments"] = segs;
  return j;
}

JobMetrics JobMetricsFromJson(const nlohmann::ordered_json& j) {
  JobMetrics m;
  m.dataset = j.at("dataset").get<std::string>();
  m.force = j.at("force").get<std::string>();
  m.estimator = j.at("estimator").get<std::string>();
  m.wheel = j.at("wheel").get<std::string>();
  m.score = j.at("score").get<double>();
  m.mae = Opt(j, "mae");
  m.rmse = Opt(j, "rmse");
  m.convergence_time_s = Opt(j, "convergence_time_s");
  m.availability = j.at("availability").get<double>();
  m.correct_abstention = Opt(j, "correct_abstention");
  m.overconfident = j.at("overconfident").get<double>();
  m.classification = Opt(j, "classification");
  m.force_error_n = Opt(j, "force_error_n");
  m.latency_median_ns = j.at("latency_median_ns").get<double>();
  m.latency_p99_ns = j.at("latency_p99_ns").get<double>();
  m.latency_max_ns = j.at("latency_max_ns").get<double>();
  for (const auto& o : j.at("segments")) {
    SegmentMetrics s;
    s.road = o.at("road").get<std::string>();
    s.true_mu = o.at("true_mu").is_null() ? NAN : o.at("true_mu").get<double>();
    s.final_estimate = Opt(o, "final_estimate");
    s.mean_second_half = Opt(o, "mean_second_half");
    s.abs_error = Opt(o, "abs_error");
    s.rmse = Opt(o, "rmse");
    s.bias = Opt(o, "bias");
    s.convergence_time_s = Opt(o, "convergence_time_s");
    s.availability = o.at("availability").get<double>();
    s.correct_abstention = Opt(o, "correct_abstention");
    s.overconfident = o.at("overconfident").get<double>();
    s.classification = Opt(o, "classification");
    s.force_error_n = Opt(o, "force_error_n");
    s.samples = o.at("samples").get<std::size_t>();
    s.unobservable = o.at("unobservable").get<std::size_t>();
    s.converged = o.at("converged").get<std::size_t>();
    m.segments.push_back(s);
  }
  return m;
}

}  // namespace mubench
