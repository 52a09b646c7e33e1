#include "estimators/exact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

// Quartic p(mu) = c4 mu^4 + c3 mu^3 + c2 mu^2 + c1 mu + c0 (the sensitive samples' sum).
struct Quartic {
  double c4 = 0, c3 = 0, c2 = 0, c1 = 0, c0 = 0;
  double operator()(double x) const { return (((c4 * x + c3) * x + c2) * x + c1) * x + c0; }
  double D(double x) const { return ((4 * c4 * x + 3 * c3) * x + 2 * c2) * x + c1; }
  double DD(double x) const { return (12 * c4 * x + 6 * c3) * x + 2 * c2; }
};

// Roots of p' in [lo, hi]: p'' splits the interval into monotone pieces of p';
// each sign change is refined by bisection (robust) then Newton steps.
template <class F>
void StationaryPoints(const Quartic& p, double lo, double hi, F&& visit) {
  double cuts[4] = {lo, hi, hi, hi};
  int n = 2;
  // p'' = 12 c4 x^2 + 6 c3 x + 2 c2 = 0.
  const double qa = 12 * p.c4, qb = 6 * p.c3, qc = 2 * p.c2;
  if (qa != 0) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double s = std::sqrt(disc);
      const double q = -0.5 * (qb + std::copysign(s, qb));
      double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > lo && r1 < hi) cuts[n++] = r1;
      if (r2 > lo && r2 < hi) cuts[n++] = r2;
    }
  } else if (qb != 0) {
    const double r = -qc / qb;
    if (r > lo && r < hi) cuts[n++] = r;
  }
  for (int i = 1; i < n; ++i)  // at most four values: insertion sort
    for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
  for (int i = 0; i + 1 < n; ++i) {
    double a = cuts[i], b = cuts[i + 1];
    double fa = p.D(a), fb = p.D(b);
    if (fa == 0) visit(a);
    if (!(fa < 0 && fb > 0) && !(fa > 0 && fb < 0)) continue;
    for (int k = 0; k < 200 && b - a > 1e-15 * (1 + std::abs(a)); ++k) {
      const double m = 0.5 * (a + b);
      const double fm = p.D(m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    visit(0.5 * (a + b));
  }
}

}  // namespace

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
  for (const auto& x : t) flat += (x.lin - x.y) * (x.lin - x.y);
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
    flat -= (x.lin - x.y) * (x.lin - x.y);
    p.c4 += x.b * x.b;
    p.c3 += -2 * x.a * x.b;
    p.c2 += x.a * x.a + 2 * x.b * x.y;
    p.c1 += -2 * x.a * x.y;
    p.c0 += x.y * x.y;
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
