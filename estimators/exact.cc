#include "estimators/exact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/quartic.h"

namespace mubench {

void ExactOptions::Bind(OptionBinder& b) {
  window.Bind(b);
  excitation.Bind(b);
  b.Add("mu_min", &mu_min, "lower end of the search");
  b.Add("mu_max", &mu_max, "upper end of the search");
}

bool ExactOptions::IsValid(std::string* error) const {
  if (!window.IsValid(error) || !excitation.IsValid(error)) return false;
  if (!(mu_min > 0 && mu_min < mu_max)) {
    if (error) *error = fmt::format("expected 0 < mu_min < mu_max, found {}, {}", mu_min, mu_max);
    return false;
  }
  return true;
}

WindowFit ExactSolver::Fit(const DugoffWindow& w) {
  const auto& t = w.terms();
  const std::size_t n = t.size();
  // Sort (breakpoint, index) pairs: contiguous keys sort faster than indices.
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = {t[i].breakpoint, static_cast<std::uint32_t>(i)};
  std::sort(order_.begin(), order_.end(), [](const auto& x, const auto& y) { return x.first < y.first; });

  // Start above every breakpoint: all samples insensitive, cost constant.
  double flat = 0.0;  // 2 x cost of the insensitive samples
  for (const auto& x : t) flat += x.w * (x.lin - x.y) * (x.lin - x.y);
  const double flat_all = flat;
  Quartic p;  // 2 x cost of the sensitive samples: sum (b mu^2 - a mu + y)^2
  WindowFit best;
  best.ok = true;
  // The flat region above the largest breakpoint is the first candidate, when in range.
  const double top = n ? order_.back().first : 0.0;
  double best_cost2 = top <= o_.mu_max ? flat_all : std::numeric_limits<double>::infinity();
  best.mu = std::max(top, o_.mu_min);
  auto consider = [&](double mu) {
    const double c2 = p(mu) + flat;
    if (c2 < best_cost2) {
      best_cost2 = c2;
      best.mu = mu;
    }
  };
  // Pieces from the top: [bp_(k-1), bp_(k)) has samples k..n-1 sensitive.
  for (std::size_t k = n; k-- > 0;) {
    const DugoffTerm& x = t[order_[k].second];
    flat -= x.w * (x.lin - x.y) * (x.lin - x.y);
    // w (b mu^2 - a mu + y)^2: the fit's weight (1 unless weighted).
    p.c4 += x.w * (x.b * x.b);
    p.c3 += x.w * (-2 * x.a * x.b);
    p.c2 += x.w * (x.a * x.a + 2 * x.b * x.y);
    p.c1 += x.w * (-2 * x.a * x.y);
    p.c0 += x.w * (x.y * x.y);
    const double hi = std::min(x.breakpoint, o_.mu_max);
    const double lo = std::max(k > 0 ? order_[k - 1].first : 0.0, o_.mu_min);
    if (lo > hi) continue;
    consider(lo);
    consider(hi);
    StationaryPoints(p, lo, hi, consider);
    ++best.iterations;
  }
  best.mu = std::min(best.mu, o_.mu_max);
  best.cost = w.Cost(best.mu);
  best.message = "global minimum over the piecewise quartic";
  return best;
}

std::unique_ptr<MuEstimator> CreateExact(const OptionMap& options) {
  const auto o = ParseOptions<ExactOptions>(options, "exact");
  return std::make_unique<SlidingWindowEstimator>(std::make_unique<ExactSolver>(o), o.window, o.excitation);
}

}  // namespace mubench
