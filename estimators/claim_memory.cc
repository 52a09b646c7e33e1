#include "estimators/claim_memory.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/friction_range.h"

namespace mubench {

void ClaimMemoryOptions::Bind(OptionBinder& b) {
  b.Add("claim_memory_m", &memory_m, "distance a claim outlives its last evidence, m (docs/estimators.md, \"Claim memory\")");
  b.Add("claim_estimate_share", &estimate_share, "a sample at this share of a claimed mu is evidence for the estimate");
  b.Add("claim_bound_share", &bound_share, "a sample at this share of a claimed bound is evidence for it");
  b.Add("claim_fallback_speed_mps", &fallback_speed_mps, "speed assumed where a sample has none, m/s");
}

bool ClaimMemoryOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(memory_m > 0 && memory_m <= 1e6)) return fail(fmt::format("claim_memory_m must be in (0, 1e6] m, found {}", memory_m));
  if (!(estimate_share > 0 && estimate_share <= 1)) return fail(fmt::format("claim_estimate_share must be in (0, 1], found {}", estimate_share));
  if (!(bound_share > 0 && bound_share <= 1)) return fail(fmt::format("claim_bound_share must be in (0, 1], found {}", bound_share));
  if (!(fallback_speed_mps > 0 && fallback_speed_mps < 1e3))
    return fail(fmt::format("claim_fallback_speed_mps must be in (0, 1000) m/s, found {}", fallback_speed_mps));
  return true;
}

void ClaimMemory::Reset() {
  odometer_ = 0.0;
  last_t_ = 0.0;
  started_ = false;
  window_.clear();
  stamps_.clear();
}

MuEstimate ClaimMemory::Apply(const TireSample& s, MuEstimate e) {
  if (s.discontinuity) Reset();
  // Distance since the last sample; time that does not advance (or is not
  // finite) adds nothing.
  if (started_ && std::isfinite(s.t_s) && s.t_s > last_t_) {
    const double v = std::isfinite(s.speed_mps) ? std::abs(s.speed_mps) : o_.fallback_speed_mps;
    odometer_ += v * (s.t_s - last_t_);
  }
  // Time only moves on (a sample stamped earlier, such as a bad one at t = 0,
  // does not rewind the clock; a source that restarts says so with a discontinuity).
  if (std::isfinite(s.t_s) && (!started_ || s.t_s > last_t_)) last_t_ = s.t_s, started_ = true;
  const double fx = std::isfinite(s.fx_n) ? s.fx_n : 0.0;
  const double use = std::sqrt(fx * fx + s.fy_n * s.fy_n) / s.fz_n;  // not std::hypot: 10x its cost, no overflow at forces
  // A use beyond the friction range (a lifted wheel's tiny load, a glitch)
  // is no evidence of anything.
  if (std::isfinite(use) && s.fz_n > 0 && use <= kMuMax) {
    while (!window_.empty() && window_.back().use <= use) window_.pop_back();
    window_.push_back({odometer_, use});
  }
  while (!window_.empty() && window_.front().at_m < odometer_ - o_.memory_m) window_.pop_front();
  if (std::isfinite(s.t_s) && s.t_s >= last_t_) stamps_.push_back({odometer_, s.t_s});
  while (stamps_.size() > 1 && stamps_.front().at_m < odometer_ - o_.memory_m) stamps_.pop_front();
  if (!e.evidence_from_s && !stamps_.empty()) {
    e.evidence_from_s = SpanStart();
    e.evidence_to_s = last_t_;
  }
  const double shown = RecentUse();
  // The claim's level and whether the memory holds evidence for it.
  bool supported = true;
  double lower = 0.0;
  if (e.status == MuStatus::kConverged && e.mu && std::isfinite(*e.mu)) {
    supported = shown >= o_.estimate_share * *e.mu;
    lower = e.mu_lower && std::isfinite(*e.mu_lower) ? std::min(*e.mu_lower, *e.mu) : *e.mu;
  } else if (e.status == MuStatus::kLowerBound && e.mu_lower && std::isfinite(*e.mu_lower) && *e.mu_lower > 0) {
    supported = shown >= o_.bound_share * *e.mu_lower;
    lower = *e.mu_lower;
  }
  if (supported) return e;
  // What the samples of the memory show alone.
  const double bound = std::min(shown, lower);
  e.mu.reset();
  e.mu_upper.reset();
  if (bound > 0) {
    e.status = MuStatus::kLowerBound;
    e.mu_lower = bound;
  } else {
    e.status = MuStatus::kNoData;
    e.mu_lower.reset();
  }
  if (e.road_p) {
    // The road class is known no better than the bound says: equally likely
    // among the classes that reach above it.
    int n = 0;
    for (std::size_t k = 0; k < e.road_p->size(); ++k) n += kRoadClassUpper[k] > bound;
    for (std::size_t k = 0; k < e.road_p->size(); ++k) (*e.road_p)[k] = kRoadClassUpper[k] > bound ? 1.0 / n : 0.0;
  }
  e.claim_expired = true;
  if (!stamps_.empty()) {
    e.evidence_from_s = SpanStart();
    e.evidence_to_s = last_t_;
  }
  return e;
}

}  // namespace mubench
