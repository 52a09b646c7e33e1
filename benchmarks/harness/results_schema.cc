#include "benchmarks/harness/results_schema.h"

#include <cmath>

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

J OptJ(const std::optional<double>& v) { return v && std::isfinite(*v) ? J(*v) : J(nullptr); }
J NumJ(double v) { return std::isfinite(v) ? J(v) : J(nullptr); }

std::size_t CountAt(const J& j, const char* k) {
  const auto it = j.find(k);
  return it != j.end() && it->is_number_unsigned() ? it->get<std::size_t>() : 0;
}

// The score and diagnostics shared by a job and a segment.
void PutSummary(const ScoreSummary& s, J& o) {
  o[key::kScore] = NumJ(s.score);
  o[key::kIntervalScore] = OptJ(s.interval_score);
  o[key::kIsWidth] = OptJ(s.is_width);
  o[key::kIsBelow] = OptJ(s.is_below);
  o[key::kIsAbove] = OptJ(s.is_above);
  o[key::kAvailability] = s.availability;
  o[key::kFailed] = s.failed;
  o[key::kBoundAboveTruth] = OptJ(s.bound_above_truth);
  o[key::kPinballLower] = OptJ(s.pinball_lower);
  o[key::kRoadClassRps] = OptJ(s.road_class_rps);
  o[key::kCoverage] = OptJ(s.coverage);
  o[key::kWindows] = s.windows;
  o[key::kIntervalWidth] = OptJ(s.interval_width);
  o[key::kForceError] = OptJ(s.force_error_n);
  o[key::kSamples] = s.samples;
  o[key::kConverged] = s.converged;
}

void GetSummary(const J& o, ScoreSummary& s) {
  s.score = NumberAt(o, key::kScore).value_or(NAN);
  s.interval_score = NumberAt(o, key::kIntervalScore);
  s.is_width = NumberAt(o, key::kIsWidth);
  s.is_below = NumberAt(o, key::kIsBelow);
  s.is_above = NumberAt(o, key::kIsAbove);
  s.availability = NumberAt(o, key::kAvailability).value_or(0.0);
  s.failed = NumberAt(o, key::kFailed).value_or(0.0);
  s.bound_above_truth = NumberAt(o, key::kBoundAboveTruth);
  s.pinball_lower = NumberAt(o, key::kPinballLower);
  s.road_class_rps = NumberAt(o, key::kRoadClassRps);
  s.coverage = NumberAt(o, key::kCoverage);
  s.windows = CountAt(o, key::kWindows);
  s.interval_width = NumberAt(o, key::kIntervalWidth);
  s.force_error_n = NumberAt(o, key::kForceError);
  s.samples = CountAt(o, key::kSamples);
  s.converged = CountAt(o, key::kConverged);
}

}  // namespace

std::string VersionMajor(const std::string& version) {
  // "mubench.results/M.m" (a schema of this project only) or "M.m".
  const auto slash = version.rfind('/');
  if (slash != std::string::npos && version.substr(0, slash) != "mubench.results") return "";
  const std::string v = slash == std::string::npos ? version : version.substr(slash + 1);
  const auto dot = v.find('.');
  const std::string major = v.substr(0, dot);
  if (major.empty() || major.find_first_not_of("0123456789") != std::string::npos) return "";
  return major;
}

std::optional<double> NumberAt(const J& j, const char* k) {
  if (!j.is_object()) return std::nullopt;
  const auto it = j.find(k);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::string StringAt(const J& j, const char* k, const std::string& fallback) {
  if (!j.is_object()) return fallback;
  const auto it = j.find(k);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

J ToJson(const JobMetrics& m) {
  J j;
  j[key::kDataset] = m.dataset;
  j[key::kForce] = m.force;
  j[key::kEstimator] = m.estimator;
  j[key::kWheel] = m.wheel;
  PutSummary(m, j);
  j[key::kMae] = OptJ(m.mae);
  j[key::kRmse] = OptJ(m.rmse);
  j[key::kConvergenceTime] = OptJ(m.convergence_time_s);
  j[key::kCoverageLow] = OptJ(m.coverage_low);
  j[key::kCoverageHigh] = OptJ(m.coverage_high);
  j[key::kConformance] = {{"low_answers", m.conformance.low_answers}, {"low_wrong", m.conformance.low_wrong},
                          {"low_uncovered", m.conformance.low_uncovered}, {"near_answers", m.conformance.near_answers},
                          {"near_mae", OptJ(m.conformance.near_mae)}};
  j[key::kRoad] = ToJson(m.road);
  J segs = J::array();
  for (const auto& s : m.segments) {
    J o;
    o[key::kRoad] = s.road;
    o[key::kTrueMu] = NumJ(s.true_mu);
    PutSummary(s, o);
    o[key::kFinalEstimate] = OptJ(s.final_estimate);
    o[key::kMeanSecondHalf] = OptJ(s.mean_second_half);
    o[key::kAbsError] = OptJ(s.abs_error);
    o[key::kRmse] = OptJ(s.rmse);
    o[key::kBias] = OptJ(s.bias);
    o[key::kConvergenceTime] = OptJ(s.convergence_time_s);
    segs.push_back(o);
  }
  j[key::kSegments] = segs;
  return j;
}

JobMetrics ReadJobMetrics(const J& j) {
  JobMetrics m;
  m.dataset = StringAt(j, key::kDataset, "?");
  m.force = StringAt(j, key::kForce, "?");
  m.estimator = StringAt(j, key::kEstimator, "?");
  m.wheel = StringAt(j, key::kWheel, "?");
  GetSummary(j, m);
  m.mae = NumberAt(j, key::kMae);
  m.rmse = NumberAt(j, key::kRmse);
  m.convergence_time_s = NumberAt(j, key::kConvergenceTime);
  m.coverage_low = NumberAt(j, key::kCoverageLow);
  m.coverage_high = NumberAt(j, key::kCoverageHigh);
  if (j.is_object() && j.contains(key::kConformance) && j[key::kConformance].is_object()) {
    const J& c = j[key::kConformance];
    m.conformance.low_answers = CountAt(c, "low_answers");
    m.conformance.low_wrong = CountAt(c, "low_wrong");
    m.conformance.low_uncovered = CountAt(c, "low_uncovered");
    m.conformance.near_answers = CountAt(c, "near_answers");
    m.conformance.near_mae = NumberAt(c, "near_mae");
  }
  if (j.is_object() && j.contains(key::kSegments) && j[key::kSegments].is_array())
    for (const J& o : j[key::kSegments]) {
      if (!o.is_object()) continue;
      SegmentMetrics s;
      s.road = StringAt(o, key::kRoad, "?");
      s.true_mu = NumberAt(o, key::kTrueMu).value_or(NAN);
      GetSummary(o, s);
      s.final_estimate = NumberAt(o, key::kFinalEstimate);
      s.mean_second_half = NumberAt(o, key::kMeanSecondHalf);
      s.abs_error = NumberAt(o, key::kAbsError);
      s.rmse = NumberAt(o, key::kRmse);
      s.bias = NumberAt(o, key::kBias);
      s.convergence_time_s = NumberAt(o, key::kConvergenceTime);
      m.segments.push_back(std::move(s));
    }
  return m;
}

}  // namespace mubench
