#pragma once
// The piece solver shared by the exact window solvers (exact, exact_incremental):
// on one piece of the seed's window cost the cost is a quartic in mu, and its
// minimum over [lo, hi] is at an end or at a root of the cubic p'.
#include <cmath>
#include <utility>

namespace mubench {

/// p(mu) = c4 mu^4 + c3 mu^3 + c2 mu^2 + c1 mu + c0 (a sum of the sensitive samples' squared residuals).
struct Quartic {
  double c4 = 0, c3 = 0, c2 = 0, c1 = 0, c0 = 0;
  double operator()(double x) const { return (((c4 * x + c3) * x + c2) * x + c1) * x + c0; }
  double D(double x) const { return ((4 * c4 * x + 3 * c3) * x + 2 * c2) * x + c1; }
  double DD(double x) const { return (12 * c4 * x + 6 * c3) * x + 2 * c2; }
  Quartic& operator+=(const Quartic& o) {
    c4 += o.c4;
    c3 += o.c3;
    c2 += o.c2;
    c1 += o.c1;
    c0 += o.c0;
    return *this;
  }
};

/// Roots of p' in [lo, hi]: p'' splits the interval into monotone pieces of p';
/// each sign change is refined by bisection (robust). `visit` sees each root.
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

}  // namespace mubench
