#pragma once
// The Mann-Whitney U test (Wilcoxon rank-sum), one-sided: does y tend to be
// larger than x? The gate asks it of timing repetitions, as Google
// Benchmark's compare.py does. U counts the pairs (x_i, y_j) with y_j > x_i
// (ties count one half). Without ties and with both samples of at most 30, the
// p-value is exact (the permutation distribution of U, counted); otherwise the
// normal approximation with the tie and continuity corrections.
#include <vector>

namespace mubench {

/// P(U >= U_observed) under the hypothesis that x and y come from one
/// distribution; 1 when either sample is empty.
double MannWhitneyGreaterP(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace mubench
