#include "benchmarks/harness/results_schema.h"

#include <cmath>
#include <vector>

namespace mubench {

namespace {

using J = nlohmann::ordered_json;

J OptJ(const std::optional<double>& v) { return v && std::isfinite(*v) ? J(*v) : J(nullptr); }
J NumJ(double v) { return std::isfinite(v) ? J(v) : J(nullptr); }

std::size_t CountAt(const J& j, const char* k) {
  const auto it = j.find(k);
  return it != j.end() && it->is_number_unsigned() ? it->get<std::size_t>() : 0;
}

// One metric of a struct T: its key and its member (a number that may be
// absent, a number, or a count). The writer and the reader go through the
// same table, so a key is named once.
template <class T>
struct Field {
  const char* key;
  std::optional<double> T::*opt = nullptr;
  double T::*num = nullptr;
  std::size_t T::*count = nullptr;
  double missing = 0.0;  ///< a number's value when absent on reading
};

template <class T>
void Put(const std::vector<Field<T>>& fields, const T& s, J& o) {
  for (const auto& f : fields) {
    if (f.opt) o[f.key] = OptJ(s.*f.opt);
    else if (f.num) o[f.key] = f.missing != f.missing ? NumJ(s.*f.num) : J(s.*f.num);
    else o[f.key] = s.*f.count;
  }
}

template <class T, class U>
void Get(const std::vector<Field<T>>& fields, const J& o, U& s) {
  for (const auto& f : fields) {
    if (f.opt) s.*f.opt = NumberAt(o, f.key);
    else if (f.num) s.*f.num = NumberAt(o, f.key).value_or(f.missing);
    else s.*f.count = CountAt(o, f.key);
  }
}

using S = ScoreSummary;
// The score and diagnostics shared by a job and a segment, in results.json's order.
const std::vector<Field<S>> kSummary = {
    {key::kScore, nullptr, &S::score, nullptr, NAN},  // NaN (null): nothing scored
    {key::kIntervalScore, &S::interval_score},
    {key::kIsWidth, &S::is_width},
    {key::kIsBelow, &S::is_below},
    {key::kIsAbove, &S::is_above},
    {key::kAvailability, nullptr, &S::availability},
    {key::kFailed, nullptr, &S::failed},
    {key::kBoundAboveTruth, &S::bound_above_truth},
    {key::kPinballLower, &S::pinball_lower},
    {key::kRoadClassRps, &S::road_class_rps},
    {key::kCoverage, &S::coverage},
    {key::kWindows, nullptr, nullptr, &S::windows},
    {key::kIntervalWidth, &S::interval_width},
    {key::kForceError, &S::force_error_n},
    {key::kSamples, nullptr, nullptr, &S::samples},
    {key::kConverged, nullptr, nullptr, &S::converged},
};
// A job's own, after the summary.
const std::vector<Field<JobMetrics>> kJob = {
    {key::kMae, &JobMetrics::mae},
    {key::kRmse, &JobMetrics::rmse},
    {key::kConvergenceTime, &JobMetrics::convergence_time_s},
    {key::kClaimedShare, &JobMetrics::claimed_share},
    {key::kClaimPointBelow, &JobMetrics::claim_point_below},
    {key::kClaimBelowBound, &JobMetrics::claim_below_bound},
    {key::kClaimTooWide, &JobMetrics::claim_too_wide},
    {key::kBelowCarBound, &JobMetrics::below_car_bound},
    {key::kWrongClaims, &JobMetrics::wrong_claims},
    {key::kWrongClaimSamples, nullptr, nullptr, &JobMetrics::wrong_claim_samples},
    {key::kCoverageLow, &JobMetrics::coverage_low},
    {key::kCoverageHigh, &JobMetrics::coverage_high},
};
// A segment's own, after the summary.
const std::vector<Field<SegmentMetrics>> kSegment = {
    {key::kFinalEstimate, &SegmentMetrics::final_estimate},
    {key::kMeanSecondHalf, &SegmentMetrics::mean_second_half},
    {key::kAbsError, &SegmentMetrics::abs_error},
    {key::kRmse, &SegmentMetrics::rmse},
    {key::kBias, &SegmentMetrics::bias},
    {key::kConvergenceTime, &SegmentMetrics::convergence_time_s},
};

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
  Put(kSummary, static_cast<const S&>(m), j);
  Put(kJob, m, j);
  j[key::kConformance] = {{"low_answers", m.conformance.low_answers}, {"low_wrong", m.conformance.low_wrong},
                          {"low_uncovered", m.conformance.low_uncovered}, {"near_answers", m.conformance.near_answers},
                          {"near_mae", OptJ(m.conformance.near_mae)}};
  j[key::kRoad] = ToJson(m.road);
  J segs = J::array();
  for (const auto& s : m.segments) {
    J o;
    o[key::kRoad] = s.road;
    o[key::kTrueMu] = NumJ(s.true_mu);
    Put(kSummary, static_cast<const S&>(s), o);
    Put(kSegment, s, o);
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
  Get(kSummary, j, m);
  Get(kJob, j, m);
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
      Get(kSummary, o, s);
      Get(kSegment, o, s);
      m.segments.push_back(std::move(s));
    }
  return m;
}

}  // namespace mubench
