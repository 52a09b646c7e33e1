#pragma once
// Comparing k rows over N blocks at once (Demsar 2006, "Statistical
// comparisons of classifiers over multiple data sets", JMLR 7): the Friedman
// test with the Iman-Davenport correction, and the Nemenyi critical
// difference of the mean ranks. `mubench compare` (benchmarks/harness/compare.h)
// uses them; docs/metrics.md, "Comparing rows", says how to read them.
#include <cstddef>
#include <vector>

namespace mubench {

/// The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1]
/// (continued fraction, Lentz's method, to 1e-14 relative).
double RegularizedIncompleteBeta(double a, double b, double x);

/// P(F > f) for Fisher's F with (d1, d2) degrees of freedom.
double FUpperTail(double f, double d1, double d2);

/// P(R <= q) for R the range of k independent standard normals (the
/// studentized range with infinite degrees of freedom):
/// k int phi(z) (Phi(z + q) - Phi(z))^(k - 1) dz, by Simpson's rule.
double NormalRangeCdf(double q, std::size_t k);

/// Nemenyi's q_alpha for k rows: the 1 - alpha quantile of the range of k
/// standard normals over sqrt(2) (Demsar's Table 5a at alpha 0.05: 1.960 for
/// k = 2 ... 3.164 for k = 10). k >= 2.
double NemenyiQ(std::size_t k, double alpha = 0.05);

/// CD = q_alpha sqrt(k (k + 1) / (6 N)): two rows whose mean ranks differ by
/// at least this are different at level alpha (Demsar's eq. for the Nemenyi test).
double NemenyiCriticalDifference(std::size_t k, std::size_t n_blocks, double alpha = 0.05);

struct FriedmanResult {
  std::size_t k = 0, n = 0;
  std::vector<double> mean_rank;  ///< per row, 1 = best (highest value); ties share the mid-rank
  double chi2 = 0;                ///< Friedman's statistic (with the tie correction)
  double iman_davenport = 0;      ///< F_F = (N - 1) chi2 / (N (k - 1) - chi2)
  double df1 = 0, df2 = 0;        ///< of F_F: k - 1, (k - 1)(N - 1)
  double p = 1;                   ///< P(F > F_F); 1 when nothing differs
};

/// The Friedman test of `values[block][row]` (every block has every row;
/// higher is better), ranks within each block with ties (|a - b| <= tie) at
/// their mid-rank. At least 2 rows and 2 blocks; else k or n is 0 and p is 1.
FriedmanResult Friedman(const std::vector<std::vector<double>>& values, double tie = 1e-6);

}  // namespace mubench
