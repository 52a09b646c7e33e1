#include "benchmarks/harness/rank_tests.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/quantile.h"
#include "core/rng.h"

namespace mubench {

double WilcoxonSignedRankP(const std::vector<double>& d_in, double zero_tol, std::size_t exact_up_to) {
  std::vector<double> d;
  for (double x : d_in)
    if (std::isfinite(x) && std::abs(x) > zero_tol) d.push_back(x);
  const std::size_t n = d.size();
  if (n == 0) return 1.0;
  // Mid-ranks of |d|, doubled so that they are whole numbers.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(d[a]) < std::abs(d[b]); });
  std::vector<long> rank2(n);
  double tie_term = 0;  // sum of t^3 - t over tie groups
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(std::abs(d[order[j + 1]]) - std::abs(d[order[i]])) <= zero_tol) ++j;
    const long r2 = static_cast<long>(i + 1 + j + 1);  // 2 x the mid-rank (i+1 + j+1) / 2
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = r2;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  long w2 = 0, total2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total2 += rank2[i];
    if (d[i] > 0) w2 += rank2[i];
  }
  if (n <= std::min<std::size_t>(exact_up_to, 50)) {
    // Counts of each doubled rank sum under the null (each sign equally likely).
    std::vector<double> count(static_cast<std::size_t>(total2) + 1, 0.0);
    count[0] = 1.0;
    long reach = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (long s = reach; s >= 0; --s)
        if (count[static_cast<std::size_t>(s)] > 0) count[static_cast<std::size_t>(s + rank2[i])] += count[static_cast<std::size_t>(s)];
      reach += rank2[i];
    }
    const double all = std::ldexp(1.0, static_cast<int>(n));
    double lower = 0, upper = 0;
    for (long s = 0; s <= total2; ++s) {
      if (s <= w2) lower += count[static_cast<std::size_t>(s)];
      if (s >= w2) upper += count[static_cast<std::size_t>(s)];
    }
    return std::min(1.0, 2.0 * std::min(lower, upper) / all);
  }
  const double nn = static_cast<double>(n);
  const double mean = nn * (nn + 1) / 4, var = nn * (nn + 1) * (2 * nn + 1) / 24 - tie_term / 48;
  if (!(var > 0)) return 1.0;
  const double z = (std::abs(static_cast<double>(w2) / 2 - mean) - 0.5) / std::sqrt(var);  // with continuity correction
  return std::min(1.0, std::erfc(std::max(0.0, z) / std::sqrt(2.0)));
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0;
  for (std::size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p[order[k]]));
    out[order[k]] = running;
  }
  return out;
}

std::vector<std::vector<std::size_t>> CompactLetterGroups(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& different) {
  if (n == 0) return {};
  // Each column: the set of items that share its letter.
  std::vector<std::vector<bool>> cols = {std::vector<bool>(n, true)};
  for (const auto& [i, j] : different) {
    if (i >= n || j >= n || i == j) continue;
    std::vector<std::vector<bool>> next;
    for (const auto& c : cols) {
      if (c[i] && c[j]) {
        // Insert: split the column into one without i and one without j.
        auto a = c, b = c;
        a[i] = false;
        b[j] = false;
        next.push_back(a);
        next.push_back(b);
      } else {
        next.push_back(c);
      }
    }
    // Absorb: drop a column that another column contains (and duplicates).
    std::vector<std::vector<bool>> kept;
    for (std::size_t x = 0; x < next.size(); ++x) {
      bool absorbed = false;
      for (std::size_t y = 0; y < next.size() && !absorbed; ++y) {
        if (x == y) continue;
        bool subset = true;
        for (std::size_t k = 0; k < n && subset; ++k) subset = !next[x][k] || next[y][k];
        // A strict subset is absorbed; of two equal columns the later one.
        if (subset && (next[x] != next[y] || y < x)) absorbed = true;
      }
      if (!absorbed) kept.push_back(next[x]);
    }
    cols = std::move(kept);
  }
  // Letters in order of each column's best (first) item, then its extent.
  auto first = [&](const std::vector<bool>& c) {
    for (std::size_t k = 0; k < n; ++k)
      if (c[k]) return k;
    return n;
  };
  std::stable_sort(cols.begin(), cols.end(), [&](const auto& a, const auto& b) { return first(a) < first(b); });
  std::vector<std::vector<std::size_t>> out(n);
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (std::size_t k = 0; k < n; ++k)
      if (cols[c][k]) out[k].push_back(c);
  return out;
}

std::string GroupName(std::size_t c) {
  if (c < 26) return std::string(1, static_cast<char>('a' + c));
  if (c < 52) return std::string(1, static_cast<char>('A' + (c - 26)));
  return "{" + std::to_string(c + 1) + "}";
}

std::vector<std::string> CompactLetters(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& different) {
  std::vector<std::string> out;
  for (const auto& groups : CompactLetterGroups(n, different)) {
    std::string s;
    for (std::size_t c : groups) s += GroupName(c);
    out.push_back(s);
  }
  return out;
}

std::pair<double, double> HierarchicalBootstrapCi(const std::vector<NestedValue>& values, int resamples, std::uint64_t seed) {
  if (values.empty()) return {NAN, NAN};
  // outer -> middle -> values
  std::map<std::string, std::map<std::string, std::vector<double>>> tree;
  for (const auto& v : values) tree[v.outer][v.middle].push_back(v.value);
  std::vector<std::vector<std::vector<double>>> t;
  for (auto& [o, mids] : tree) {
    t.emplace_back();
    for (auto& [m, vals] : mids) t.back().push_back(vals);
  }
  Rng rng(seed);
  auto pick = [&](std::size_t n) { return std::min(n - 1, static_cast<std::size_t>(rng.Uniform() * static_cast<double>(n))); };
  std::vector<double> means;
  means.reserve(static_cast<std::size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t a = 0; a < t.size(); ++a) {
      const auto& mids = t[pick(t.size())];
      for (std::size_t b = 0; b < mids.size(); ++b) {
        const auto& vals = mids[pick(mids.size())];
        for (std::size_t c = 0; c < vals.size(); ++c) sum += vals[pick(vals.size())], ++count;
      }
    }
    means.push_back(sum / static_cast<double>(count));
  }
  return {Quantile(means, 0.025), Quantile(means, 0.975)};
}

double KendallTauB(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  double concordant = 0, discordant = 0, tied_x = 0, tied_y = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const int a = (x[i] > x[j]) - (x[i] < x[j]), b = (y[i] > y[j]) - (y[i] < y[j]);
      if (a == 0 && b == 0) continue;  // tied in both: in neither count's denominator term
      if (a == 0) tied_x += 1;
      else if (b == 0) tied_y += 1;
      else if (a == b) concordant += 1;
      else discordant += 1;
    }
  const double den = std::sqrt((concordant + discordant + tied_x) * (concordant + discordant + tied_y));
  return n < 2 || den == 0 ? NAN : (concordant - discordant) / den;
}

}  // namespace mubench
