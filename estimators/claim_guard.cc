#include "estimators/claim_guard.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/friction_range.h"

namespace mubench {

namespace {

// Phi^-1(1 - q) for a small tail q, by Newton's method on the normal tail.
double UpperNormalQuantile(double q) {
  double z = std::sqrt(-2.0 * std::log(q));  // a start above the root
  for (int i = 0; i < 60; ++i) {
    const double tail = 0.5 * std::erfc(z / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    const double step = (tail - q) / pdf;  // d tail / dz = -pdf
    z += step;
    if (std::abs(step) < 1e-12) break;
  }
  return z;
}

constexpr int kTableBits = 15;  // n = 1, 2, 4, ..., 2^14 (EvidenceBound::kCapacity)

const std::array<double, kTableBits>& QuantileTable() {
  static const std::array<double, kTableBits> table = [] {
    std::array<double, kTableBits> t{};
    for (int k = 0; k < kTableBits; ++k) t[static_cast<std::size_t>(k)] = UpperNormalQuantile(-std::expm1(std::log(0.99) / std::ldexp(1.0, k)));
    return t;
  }();
  return table;
}

}  // namespace

double NoiseMaxQuantile(std::size_t n) {
  const auto& table = QuantileTable();
  if (n <= 1) return table[0];
  // Linear in log2(n) between the powers of two: the quantile grows like
  // sqrt(2 ln n), so the chord is within 0.01 of the curve.
  const double k = std::log2(static_cast<double>(n));
  if (k >= kTableBits - 1) return table[kTableBits - 1];
  const int lo = static_cast<int>(k);
  const double f = k - lo;
  return table[static_cast<std::size_t>(lo)] * (1 - f) + table[static_cast<std::size_t>(lo + 1)] * f;
}

EvidenceBound::EvidenceBound() : ring_(kCapacity) {}

void EvidenceBound::Reset() {
  taken_ = 0;
  max_use_.clear();
  max_sigma_.clear();
  has_from_ = false;
  from_ = 0.0;
  first_ = 0;
  last_t_ = last_use_ = prev_use_ = diff_abs_ = diff_sigma_ = 0.0;
  diffs_ = 0;
}

void EvidenceBound::UseOf(const TireSample& s, double diff_sigma, double* use, double* sigma) {
  *use = NAN;
  *sigma = NAN;
  // A sample is evidence where every value of it is finite (IsUsable's
  // test without the slip-angle floor: the use needs no slip angle, but a
  // sample with a broken one is a broken sample).
  if (!(s.fz_n > 0) || !std::isfinite(s.fz_n) || !std::isfinite(s.fy_n) || !std::isfinite(s.t_s) || !std::isfinite(s.alpha_rad) ||
      !std::isfinite(s.fx_n))
    return;
  const double fx = s.fx_n;
  const double f = std::sqrt(fx * fx + s.fy_n * s.fy_n);
  const double u = f / s.fz_n;
  if (!std::isfinite(u) || u > kMuMax) return;
  // The noise of u = |F| / Fz from the source's variances, to first order:
  // d|F| = (Fy / |F|) dFy, du = (d|F| - u dFz) / Fz.
  double var = 0.0;
  if (std::isfinite(s.var_fy_n2) && s.var_fy_n2 > 0) var += s.var_fy_n2 * (f > 0 ? (s.fy_n / f) * (s.fy_n / f) : 1.0);
  if (std::isfinite(s.var_fz_n2) && s.var_fz_n2 > 0) var += u * u * s.var_fz_n2;
  *use = u;
  *sigma = std::sqrt(var / (s.fz_n * s.fz_n) + diff_sigma * diff_sigma);
}

bool EvidenceBound::Take(const TireSample& s) {
  if (s.discontinuity) Reset();
  double use, sigma;
  UseOf(s, diff_sigma_, &use, &sigma);
  if (!std::isfinite(use) || (taken_ > 0 && s.t_s < last_t_)) return false;
  // The noise measured in the samples: for white noise of sigma the second
  // difference u_i - 2 u_(i-1) + u_(i-2) has the standard deviation
  // sqrt(6) sigma and a mean absolute value sqrt(12 / pi) sigma; a mean over
  // the last ~200 of them. (A smooth signal's own second difference is small
  // beside its first; what is left of it widens the allowance.)
  if (taken_ > 1) {
    diffs_ = std::min<std::size_t>(diffs_ + 1, 200);
    diff_abs_ += (std::abs(use - 2 * last_use_ + prev_use_) - diff_abs_) / static_cast<double>(diffs_);
    diff_sigma_ = diff_abs_ * std::sqrt(M_PI / 12.0);
  }
  prev_use_ = last_use_;
  last_t_ = s.t_s;
  last_use_ = use;
  const Item item{s.t_s, use, sigma, taken_};
  ring_[taken_ % kCapacity] = item;
  ++taken_;
  if (taken_ > kCapacity && first_ < taken_ - kCapacity) first_ = taken_ - kCapacity;  // older samples are gone
  while (!max_use_.empty() && max_use_.back().use <= use) max_use_.pop_back();
  max_use_.push_back(item);
  while (!max_sigma_.empty() && max_sigma_.back().sigma <= sigma) max_sigma_.pop_back();
  max_sigma_.push_back(item);
  while (!max_use_.empty() && max_use_.front().index < first_) max_use_.pop_front();
  while (!max_sigma_.empty() && max_sigma_.front().index < first_) max_sigma_.pop_front();
  return true;
}

void EvidenceBound::Rebuild(double from_s) {
  max_use_.clear();
  max_sigma_.clear();
  const std::size_t oldest = taken_ > kCapacity ? taken_ - kCapacity : 0;
  // The first sample at or after from_s: times do not decrease, so bisect.
  std::size_t lo = oldest, hi = taken_;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (ring_[mid % kCapacity].t < from_s) lo = mid + 1;
    else hi = mid;
  }
  first_ = lo;
  for (std::size_t i = lo; i < taken_; ++i) {
    const Item& item = ring_[i % kCapacity];
    while (!max_use_.empty() && max_use_.back().use <= item.use) max_use_.pop_back();
    max_use_.push_back(item);
    while (!max_sigma_.empty() && max_sigma_.back().sigma <= item.sigma) max_sigma_.pop_back();
    max_sigma_.push_back(item);
  }
  from_ = from_s;
  has_from_ = true;
}

EvidenceBound::Span EvidenceBound::SpanSince(double from_s) {
  if (!has_from_ || from_s < from_) {
    Rebuild(from_s);
  } else if (from_s > from_) {
    // The span's start moved on: drop what lies before it.
    while (first_ < taken_ && ring_[first_ % kCapacity].t < from_s) ++first_;
    while (!max_use_.empty() && max_use_.front().index < first_) max_use_.pop_front();
    while (!max_sigma_.empty() && max_sigma_.front().index < first_) max_sigma_.pop_front();
    from_ = from_s;
  }
  Span out;
  if (max_use_.empty()) return out;
  out.max_use = max_use_.front().use;
  out.max_sigma = max_sigma_.front().sigma;
  out.n = taken_ - first_;
  return out;
}

double EvidenceBound::Since(double from_s) {
  const Span s = SpanSince(from_s);
  if (s.n == 0) return 0.0;
  return std::max(0.0, s.max_use - NoiseMaxQuantile(s.n) * s.max_sigma);
}

namespace {

// Road-state probabilities no sharper than an interval [lower, upper]: the
// estimator's mass over the classes the interval reaches, renormalised; equal
// over them where it put none there.
void RestrictRoadP(MuEstimate& e, double lower, double upper) {
  if (!e.road_p) return;
  auto& p = *e.road_p;
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool reach = kRoadClassUpper[k] > lower && kRoadClassLower[k] <= upper;
    if (!reach) p[k] = 0.0;
    sum += p[k];
    n += reach;
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool reach = kRoadClassUpper[k] > lower && kRoadClassLower[k] <= upper;
    p[k] = sum > 0 ? p[k] / sum : (reach && n > 0 ? 1.0 / n : 0.0);
  }
}

}  // namespace

MuEstimate ClaimGuard::Apply(const TireSample& s, MuEstimate e) {
  bound_.Take(s);
  const double from = e.evidence_from_s && std::isfinite(*e.evidence_from_s) ? *e.evidence_from_s : s.t_s;
  if (e.status == MuStatus::kConverged && e.mu && std::isfinite(*e.mu)) {
    const double mu = *e.mu;
    const double lower = e.mu_lower && std::isfinite(*e.mu_lower) ? std::min(*e.mu_lower, mu) : mu;
    const double upper = e.mu_upper && std::isfinite(*e.mu_upper) ? std::max(*e.mu_upper, mu) : mu;
    e.mu_lower = lower;
    e.mu_upper = upper;
    const double b = bound_.Since(from);
    // The guard never moves a claim towards more grip than the estimator
    // said: a bound over a span may come from a road the car has since left
    // (the tail of the old road in a window), so a contradiction withdraws the
    // point and keeps the estimator's own lower end.
    if (upper < b) {
      // The span's data shows more grip than the whole interval allows.
      e.status = MuStatus::kLowerBound;
      e.mu.reset();
      e.mu_upper.reset();
      e.claim_check = ClaimCheck::kBelowBound;
      RestrictRoadP(e, lower, kMuMax);
      return e;
    }
    if (mu < b) {
      // The point lies below the bound, the interval reaches above it: the
      // point moves up to the bound, inside the estimator's own interval,
      // which stays as it was (the score reads the interval).
      e.mu = b;
      e.claim_check = ClaimCheck::kPointBelowBound;
    }
    if (upper - lower > kMaxConvergedWidth + 1e-12) {  // (0.8 - 0.6 is 0.2 + 6e-17)
      e.status = MuStatus::kLowerBound;
      e.mu.reset();
      e.claim_check = ClaimCheck::kTooWide;
      RestrictRoadP(e, lower, upper);
    }
  } else if (e.status == MuStatus::kLowerBound && e.mu_upper) {
    const double lower = e.mu_lower && std::isfinite(*e.mu_lower) ? *e.mu_lower : 0.0;
    if (!std::isfinite(*e.mu_upper) || *e.mu_upper < lower || *e.mu_upper < bound_.Since(from)) {
      e.mu_upper.reset();
      e.claim_check = ClaimCheck::kUpperDropped;
      RestrictRoadP(e, lower, kMuMax);
    }
  }
  return e;
}

}  // namespace mubench
