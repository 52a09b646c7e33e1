#pragma once
// The statistics behind a leaderboard's evidence (docs/metrics.md, "Rank
// groups"): the paired Wilcoxon signed-rank test, Holm's correction, the
// compact letter display of rows no test could separate, a hierarchical
// bootstrap interval of a mean over nested blocks, and Kendall's tau-b.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mubench {

/// Two-sided p-value of the Wilcoxon signed-rank test of paired differences
/// `d` (zeros, |d| <= zero_tol, are dropped, as Wilcoxon did; ties share
/// their mid-rank). Exact (the null distribution of W+ by counting, ranks
/// doubled so mid-ranks stay whole) up to `exact_up_to` non-zero differences, the normal
/// approximation with the tie correction beyond. 1 when nothing is left.
double WilcoxonSignedRankP(const std::vector<double>& d, double zero_tol = 1e-9, std::size_t exact_up_to = 50);

/// Holm's step-down adjustment of p-values (the family's), in their order.
std::vector<double> HolmAdjust(const std::vector<double>& p);

/// Compact letter display (Piepho 2004, insert and absorb) of `n` items in
/// rank order, given the pairs (i, j) that differ significantly: items that
/// share a letter were not separated. Letters are given in order of each
/// group's best item ("a" holds item 0); an item may carry several ("ab").
std::vector<std::string> CompactLetters(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& different);
/// The same as group numbers: item k's groups (0 is "a"), ascending.
std::vector<std::vector<std::size_t>> CompactLetterGroups(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& different);
/// Group c's name: a-z, then A-Z, then {53}, {54}... (a table of many rows
/// that tests separate finely has more than 26 groups), so that a string of
/// names reads back unambiguously.
std::string GroupName(std::size_t c);

/// Kendall's tau-b between two rankings given as scores (higher is better):
/// (concordant - discordant) / sqrt((n0 - ties in x)(n0 - ties in y)) over
/// the n0 pairs; a pair tied in x or in y counts as a tie. NaN for fewer than
/// two items or when either side is all ties.
double KendallTauB(const std::vector<double>& x, const std::vector<double>& y);

/// One observation of a nested design: its value and its place (the
/// outer block, e.g. a dataset; the middle, an instance; the inner, a wheel).
struct NestedValue {
  std::string outer, middle, inner;
  double value = 0;
};
/// 95 % percentile interval of the mean from a hierarchical bootstrap:
/// resample the outer blocks, then the middle blocks within each drawn outer
/// one, then the inner within each drawn middle one, `resamples` times, with
/// a generator seeded by `seed` (the same inputs give the same interval).
/// Empty input: {NaN, NaN}.
std::pair<double, double> HierarchicalBootstrapCi(const std::vector<NestedValue>& values, int resamples = 2000, std::uint64_t seed = 1);

}  // namespace mubench
