#pragma once
// `exact_incremental`: the global minimum of the seed's window cost after
// every sample, over a sliding window, with O(log n) bookkeeping per sample.
//
// The window cost is 2 L(mu) = sum_k g_k(mu), with g_k the quartic
// q_k(mu) = (a mu - b mu^2 - y)^2 below the sample's breakpoint m_k and the
// constant f_k = (lin - y)^2 at and above it (estimators/dugoff_window.h).
// A treap keyed by (breakpoint, arrival) holds one node per usable sample;
// each node keeps its subtree's sums of the quartic coefficients, of f, and
// of the two per-sample constants of the pruning bound, recomputed from its
// children whenever the subtree changes (never by subtraction, so nothing
// drifts). The pieces between consecutive breakpoints are searched by
// branch and bound: a subtree is skipped when a lower bound of the cost over
// its pieces exceeds the best cost found (docs/estimators.md derives the
// bounds). Each piece that survives is solved as `exact` solves it (its
// ends and the real roots of the cubic p'), so the result is `exact`'s.
//
// The estimator around it gives the statuses and the interval of the
// sliding-window adapter with step 1 (sliding_window.h), except that the
// excitation test (tens of microseconds over 2000 samples) runs every
// `assess_every` updates and its verdict holds in between: the verdict's
// interval clamps every fresh estimate, and its lower bound and the mean
// force error are those of the last assessment.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "estimators/dugoff_window.h"
#include "estimators/excitation.h"
#include "estimators/quartic.h"
#include "estimators/claim_memory.h"

namespace mubench {

struct ExactIncrementalOptions {
  int window = 2000;            ///< samples per window (2000 = 4.7 s at 426 Hz, as the seed)
  double alpha_min_rad = 1e-3;  ///< |alpha| below this is skipped (rad, the seed's singularity test)
  int min_samples = 20;         ///< usable samples a window needs for an estimate
  double mu_min = 0.01;         ///< lower end of the search (1)
  double mu_max = 2.0;          ///< upper end of the search (1)
  int assess_every = 426;       ///< updates between two runs of the excitation test (1 s at 426 Hz)
  ExcitationOptions excitation;  ///< the shared test (its online_* options are not used here)

  /// Claims do not outlive their evidence (estimators/claim_memory.h).
  ClaimMemoryOptions claim;
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// The window cost as a treap over breakpoints. Ids name samples (0 to
/// capacity - 1, e.g. ring slots); each id is present at most once.
class IncrementalDugoffCost {
 public:
  explicit IncrementalDugoffCost(std::size_t capacity, std::uint64_t seed = 1);
  void Clear();
  /// Adds a term under `id` (absent). O(log n) expected.
  void Insert(std::uint32_t id, const DugoffTerm& t);
  /// Removes the term under `id` (present). O(log n) expected.
  void Erase(std::uint32_t id);
  bool Contains(std::uint32_t id) const { return id < nodes_.size() && nodes_[id].present; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// Largest breakpoint (0 when empty): above it no sample depends on mu.
  double MaxBreakpoint() const;
  /// Cost of the linear tire, 1/2 sum (lin - y)^2 (N^2).
  double LinearCost() const;
  /// The cost L(mu) in O(log n) (N^2).
  double Cost(double mu) const;

  struct Minimum {
    double mu = NAN;    ///< the global minimiser over [mu_min, mu_max] (exact's choice)
    double cost = NAN;  ///< L(mu) (N^2)
    int pieces = 0;     ///< pieces solved (their cubic's roots found)
    int nodes = 0;      ///< subtrees whose bound was computed
    int pruned = 0;     ///< subtrees and pieces the bound ruled out
  };
  /// The global minimum of L over [mu_min, mu_max], as ExactSolver::Fit finds it.
  Minimum Minimise(double mu_min, double mu_max);

  /// Largest difference between a stored subtree sum and the same sum
  /// recomputed from the nodes' own terms over the current tree (0 unless
  /// an aggregate went stale), and whether the treap's order and heap
  /// properties hold. For tests.
  double AggregateDeviation(bool* ordered) const;
  /// Height of the treap (for tests and benchmarks).
  int Height() const;

 private:
  struct Sums {
    Quartic q;         ///< sum of q_k (the samples as sensitive)
    double f = 0;      ///< sum of f_k = (lin - y)^2 (the samples as insensitive)
    double ep2 = 0;    ///< sum of max(lin - y, 0)^2
    double eb = 0;     ///< sum of b max(lin - y, 0)
    void Set(const Sums& a, const Sums& own, const Sums& c);
  };
  struct Node {
    double key = 0;         ///< breakpoint
    std::uint64_t seq = 0;  ///< arrival, orders equal breakpoints
    std::uint32_t prio = 0;
    int left = -1, right = -1;
    bool present = false;
    Sums own, sub;
    double kmin = 0, kmax = 0;  ///< smallest and largest breakpoint of the subtree
  };
  bool Less(int x, int y) const {
    const Node& a = nodes_[x];
    const Node& b = nodes_[y];
    return a.key < b.key || (a.key == b.key && a.seq < b.seq);
  }
  void Pull(int t);
  int InsertAt(int t, int x);
  int EraseAt(int t, int x);
  int Merge(int a, int b);
  double Bound(int t, double fl, const Quartic& qr, double next);
  void Visit(int t, double fl, const Quartic& qr, double next, double bound);
  void Piece(double f, const Quartic& q, double lo, double hi, double bound);
  void Consider(double f, const Quartic& q, double mu);
  double Recompute(int t, Sums* s, double* kmin, double* kmax, bool* ordered) const;
  int HeightOf(int t) const;

  std::vector<Node> nodes_;
  int root_ = -1;
  std::size_t size_ = 0;
  std::uint64_t seq_ = 0, rng_;
  // The search's state.
  double lo_ = 0, hi_ = 0, best2_ = 0, best_mu_ = 0, slack_ = 0;
  Minimum stats_;
};

class ExactIncrementalEstimator : public MuEstimator {
 public:
  explicit ExactIncrementalEstimator(const ExactIncrementalOptions& o);
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;

  /// The minimum behind the last estimate, and the verdict in force (for tests).
  const IncrementalDugoffCost::Minimum& last_minimum() const { return last_min_; }
  const ExcitationVerdict& verdict() const { return verdict_; }
  /// True when the last update ran the excitation test.
  bool assessed() const { return assessed_; }
  const IncrementalDugoffCost& cost() const { return cost_; }

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  MuEstimate Estimate();
  /// The window's usable terms, oldest first (as the adapter builds it).
  const DugoffWindow& BuildWindow(long long first);

  ExactIncrementalOptions o_;
  std::vector<DugoffTerm> ring_;
  std::vector<char> usable_;
  long long count_ = 0;
  std::size_t skipped_ = 0;
  IncrementalDugoffCost cost_;
  DugoffWindow window_;
  MuEstimate last_;
  IncrementalDugoffCost::Minimum last_min_;
  bool has_verdict_ = false, assessed_ = false;
  int since_assessed_ = 0;
  ExcitationVerdict verdict_;
  std::optional<double> mean_error_;
  ClaimMemory memory_{o_.claim};
};

std::unique_ptr<MuEstimator> CreateExactIncremental(const OptionMap& options);

}  // namespace mubench
