#include "estimators/exact_incremental.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/stopwatch.h"
#include "estimators/sliding_window.h"

namespace mubench {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A lower bound of p over [lo, hi]: around the midpoint c, p(c + t) =
// p0 + p1 t + p2 t^2 + p3 t^3 + p4 t^4 with |t| <= h, and p3 t^3 >= -|p3| h t^2,
// p4 t^4 >= min(p4, 0) h^4 (p4 is a sum of squares b^2, so >= 0): the quadratic
// p0 + p1 t + (p2 - |p3| h) t^2 minimised over [-h, h] bounds p from below.
double PolyLowerBound(const Quartic& p, double lo, double hi) {
  const double c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const double p0 = p(c), p1 = p.D(c), p2 = 0.5 * p.DD(c), p3 = 4 * p.c4 * c + p.c3;
  const double alpha = p2 - std::abs(p3) * h;
  const double quartic = std::min(p.c4, 0.0) * h * h * h * h;
  if (alpha > 0 && std::abs(p1) <= 2 * alpha * h) return p0 - p1 * p1 / (4 * alpha) + quartic;
  return p0 - std::abs(p1) * h + alpha * h * h + quartic;
}

double Elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---- options ----

void ExactIncrementalOptions::Bind(OptionBinder& b) {
  b.Add("window", &window, "samples per window (the seed: 2000 = 4.7 s at 426 Hz)");
  b.Add("alpha_min_rad", &alpha_min_rad, "samples with |alpha| below this are skipped (rad)");
  b.Add("min_samples", &min_samples, "usable samples a window needs for an estimate");
  b.Add("mu_min", &mu_min, "lower end of the search");
  b.Add("mu_max", &mu_max, "upper end of the search");
  b.Add("assess_every", &assess_every, "updates between two runs of the excitation test (its verdict holds in between)");
  excitation.Bind(b);
  claim.Bind(b);
}

bool ExactIncrementalOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (window < 1 || window > 1000000) return fail(fmt::format("window must be 1 to 1000000 samples, found {}", window));
  if (!(alpha_min_rad >= 0 && alpha_min_rad < 0.5)) return fail(fmt::format("alpha_min_rad must be in [0, 0.5), found {}", alpha_min_rad));
  if (min_samples < 1) return fail("min_samples must be at least 1");
  if (!(mu_min > 0 && mu_min < mu_max && std::isfinite(mu_max)))
    return fail(fmt::format("expected 0 < mu_min < mu_max, found {}, {}", mu_min, mu_max));
  if (assess_every < 1) return fail(fmt::format("assess_every must be at least 1, found {}", assess_every));
  return excitation.IsValid(error);
}

// ---- the treap ----

void IncrementalDugoffCost::Sums::Set(const Sums& a, const Sums& own, const Sums& c) {
  q.c4 = a.q.c4 + own.q.c4 + c.q.c4;
  q.c3 = a.q.c3 + own.q.c3 + c.q.c3;
  q.c2 = a.q.c2 + own.q.c2 + c.q.c2;
  q.c1 = a.q.c1 + own.q.c1 + c.q.c1;
  q.c0 = a.q.c0 + own.q.c0 + c.q.c0;
  f = a.f + own.f + c.f;
  ep2 = a.ep2 + own.ep2 + c.ep2;
  eb = a.eb + own.eb + c.eb;
}

IncrementalDugoffCost::IncrementalDugoffCost(std::size_t capacity, std::uint64_t seed)
    : nodes_(capacity), rng_(seed * 0x9E3779B97F4A7C15ULL + 1) {}

void IncrementalDugoffCost::Clear() {
  for (auto& n : nodes_) n.present = false;
  root_ = -1;
  size_ = 0;
}

void IncrementalDugoffCost::Pull(int t) {
  static const Sums kZero;
  Node& n = nodes_[static_cast<std::size_t>(t)];
  const Node* l = n.left >= 0 ? &nodes_[static_cast<std::size_t>(n.left)] : nullptr;
  const Node* r = n.right >= 0 ? &nodes_[static_cast<std::size_t>(n.right)] : nullptr;
  n.sub.Set(l ? l->sub : kZero, n.own, r ? r->sub : kZero);
  n.kmin = l ? l->kmin : n.key;
  n.kmax = r ? r->kmax : n.key;
}

int IncrementalDugoffCost::InsertAt(int t, int x) {
  if (t < 0) {
    Pull(x);
    return x;
  }
  Node& n = nodes_[static_cast<std::size_t>(t)];
  if (Less(x, t)) {
    const int l = InsertAt(n.left, x);
    n.left = l;
    Node& c = nodes_[static_cast<std::size_t>(l)];
    if (c.prio > n.prio) {  // rotate right
      n.left = c.right;
      c.right = t;
      Pull(t);
      Pull(l);
      return l;
    }
  } else {
    const int r = InsertAt(n.right, x);
    n.right = r;
    Node& c = nodes_[static_cast<std::size_t>(r)];
    if (c.prio > n.prio) {  // rotate left
      n.right = c.left;
      c.left = t;
      Pull(t);
      Pull(r);
      return r;
    }
  }
  Pull(t);
  return t;
}

int IncrementalDugoffCost::Merge(int a, int b) {
  if (a < 0) return b;
  if (b < 0) return a;
  Node& na = nodes_[static_cast<std::size_t>(a)];
  Node& nb = nodes_[static_cast<std::size_t>(b)];
  if (na.prio > nb.prio) {
    na.right = Merge(na.right, b);
    Pull(a);
    return a;
  }
  nb.left = Merge(a, nb.left);
  Pull(b);
  return b;
}

int IncrementalDugoffCost::EraseAt(int t, int x) {
  Node& n = nodes_[static_cast<std::size_t>(t)];
  if (t == x) return Merge(n.left, n.right);
  if (Less(x, t))
    n.left = EraseAt(n.left, x);
  else
    n.right = EraseAt(n.right, x);
  Pull(t);
  return t;
}

void IncrementalDugoffCost::Insert(std::uint32_t id, const DugoffTerm& t) {
  Node& n = nodes_[id];
  n.key = t.breakpoint;
  n.seq = seq_++;
  rng_ ^= rng_ << 13;  // xorshift64: priorities only shape the tree
  rng_ ^= rng_ >> 7;
  rng_ ^= rng_ << 17;
  n.prio = static_cast<std::uint32_t>(rng_ >> 32);
  n.left = n.right = -1;
  n.present = true;
  // The quartic's coefficients as ExactSolver sums them.
  n.own.q = {t.b * t.b, -2 * t.a * t.b, t.a * t.a + 2 * t.b * t.y, -2 * t.a * t.y, t.y * t.y};
  const double e = t.lin - t.y, ep = std::max(e, 0.0);
  n.own.f = e * e;
  n.own.ep2 = ep * ep;
  n.own.eb = t.b * ep;
  root_ = InsertAt(root_, static_cast<int>(id));
  ++size_;
}

void IncrementalDugoffCost::Erase(std::uint32_t id) {
  root_ = EraseAt(root_, static_cast<int>(id));
  nodes_[id].present = false;
  --size_;
}

double IncrementalDugoffCost::MaxBreakpoint() const { return root_ < 0 ? 0.0 : nodes_[static_cast<std::size_t>(root_)].kmax; }

double IncrementalDugoffCost::LinearCost() const { return root_ < 0 ? 0.0 : 0.5 * nodes_[static_cast<std::size_t>(root_)].sub.f; }

double IncrementalDugoffCost::Cost(double mu) const {
  // Samples with breakpoint above mu are sensitive (quartic), the others constant.
  Quartic q;
  double f = 0;
  for (int t = root_; t >= 0;) {
    const Node& n = nodes_[static_cast<std::size_t>(t)];
    if (mu < n.key) {
      q += n.own.q;
      if (n.right >= 0) q += nodes_[static_cast<std::size_t>(n.right)].sub.q;
      t = n.left;
    } else {
      f += n.own.f;
      if (n.left >= 0) f += nodes_[static_cast<std::size_t>(n.left)].sub.f;
      t = n.right;
    }
  }
  return 0.5 * (q(mu) + f);
}

void IncrementalDugoffCost::Consider(double f, const Quartic& q, double mu) {
  const double c2 = q(mu) + f;
  // Ties go to the larger mu, as ExactSolver's sweep from the top keeps the first it finds.
  if (c2 < best2_ || (c2 == best2_ && mu > best_mu_)) {
    best2_ = c2;
    best_mu_ = mu;
  }
}

void IncrementalDugoffCost::Piece(double f, const Quartic& q, double lo, double hi, double bound) {
  if (lo > hi) return;
  if (bound > best2_ + slack_) {
    ++stats_.pruned;
    return;
  }
  ++stats_.pieces;
  Consider(f, q, lo);
  Consider(f, q, hi);
  StationaryPoints(q, lo, hi, [&](double mu) { Consider(f, q, mu); });
}

// Subtree t holds consecutive breakpoints; its pieces span [kmin, next], where
// next is the breakpoint after the subtree (infinite for the last). fl is the
// constant cost of the samples before the subtree (insensitive there), qr the
// quartic of those after it (sensitive there). Returns a lower bound of 2 L
// over those pieces (infinite when none is in [lo_, hi_]).
double IncrementalDugoffCost::Bound(int t, double fl, const Quartic& qr, double next) {
  const Node& n = nodes_[static_cast<std::size_t>(t)];
  const double lo = std::max(n.kmin, lo_), hi = std::min(next, hi_);
  if (lo > hi) return kInf;
  ++stats_.nodes;
  // The subtree's own samples: g_k >= f_k - min(e+^2, 2 e+ b D^2) with
  // D >= m_k - mu for every mu in [lo, hi] (docs/estimators.md).
  const double d = std::max(0.0, n.kmax - lo);
  return fl + PolyLowerBound(qr, lo, hi) + n.sub.f - std::min(n.sub.ep2, 2 * d * d * n.sub.eb);
}

void IncrementalDugoffCost::Visit(int t, double fl, const Quartic& qr, double next, double bound) {
  if (bound > best2_ + slack_) {
    ++stats_.pruned;
    return;
  }
  const Node& n = nodes_[static_cast<std::size_t>(t)];
  const Node* l = n.left >= 0 ? &nodes_[static_cast<std::size_t>(n.left)] : nullptr;
  const Node* r = n.right >= 0 ? &nodes_[static_cast<std::size_t>(n.right)] : nullptr;
  // Three parts: the left subtree, the piece [key, successor) (this node and
  // those before it insensitive), the right subtree.
  Quartic q_left = qr;
  if (r) q_left += r->sub.q;
  const Quartic q_piece = q_left;
  q_left += n.own.q;
  const double f_piece = fl + (l ? l->sub.f : 0.0) + n.own.f;
  const double piece_hi = std::min(r ? r->kmin : next, hi_), piece_lo = std::max(n.key, lo_);
  double b[3];
  b[0] = l ? Bound(n.left, fl, q_left, n.key) : kInf;
  // The piece above the largest breakpoint is the flat region, already a candidate.
  b[1] = (r || next < kInf) && piece_lo <= piece_hi ? f_piece + PolyLowerBound(q_piece, piece_lo, piece_hi) : kInf;
  b[2] = r ? Bound(n.right, f_piece, qr, next) : kInf;
  // Lowest bound first: a good best early prunes the rest.
  int order[3] = {0, 1, 2};
  for (int i = 1; i < 3; ++i)
    for (int j = i; j > 0 && b[order[j]] < b[order[j - 1]]; --j) std::swap(order[j], order[j - 1]);
  for (int k : order) {
    if (!(b[k] < kInf)) break;
    if (k == 0) Visit(n.left, fl, q_left, n.key, b[0]);
    if (k == 1) Piece(f_piece, q_piece, piece_lo, piece_hi, b[1]);
    if (k == 2) Visit(n.right, f_piece, qr, next, b[2]);
  }
}

IncrementalDugoffCost::Minimum IncrementalDugoffCost::Minimise(double mu_min, double mu_max) {
  stats_ = Minimum{};
  if (root_ < 0) return stats_;
  const Node& root = nodes_[static_cast<std::size_t>(root_)];
  lo_ = mu_min;
  hi_ = mu_max;
  // The flat region above the largest breakpoint first, when in range (as ExactSolver).
  const double top = root.kmax;
  best2_ = top <= mu_max ? root.sub.f : kInf;
  best_mu_ = std::max(top, mu_min);
  // Rounding of the bounds: each sums at most a few thousand terms whose
  // monomials are bounded by a multiple of y^2 + (lin - y)^2 (only sensitive
  // samples, mu < m_k, enter a quartic), so its error is far below 1e-11 of
  // sum (y^2 + (lin - y)^2). Pruning only beyond that slack keeps the search exact.
  slack_ = 1e-11 * (root.sub.f + root.sub.q.c0);
  // Below the smallest breakpoint every sample is sensitive.
  const double lo0 = std::max(0.0, mu_min), hi0 = std::min(root.kmin, mu_max);
  const double b0 = lo0 <= hi0 ? PolyLowerBound(root.sub.q, lo0, hi0) : kInf;
  const double b1 = Bound(root_, 0.0, Quartic{}, kInf);
  if (b0 < b1) Piece(0.0, root.sub.q, lo0, hi0, b0);
  if (b1 < kInf) Visit(root_, 0.0, Quartic{}, kInf, b1);
  if (b0 >= b1) Piece(0.0, root.sub.q, lo0, hi0, b0);
  stats_.mu = std::min(best_mu_, mu_max);
  stats_.cost = std::isfinite(best2_) && stats_.mu == best_mu_ ? 0.5 * best2_ : Cost(stats_.mu);
  return stats_;
}

double IncrementalDugoffCost::Recompute(int t, Sums* s, double* kmin, double* kmax, bool* ordered) const {
  const Node& n = nodes_[static_cast<std::size_t>(t)];
  Sums sl, sr;
  double dev = 0, lmin = n.key, lmax = n.key, rmin = n.key, rmax = n.key;
  if (n.left >= 0) {
    dev = std::max(dev, Recompute(n.left, &sl, &lmin, &lmax, ordered));
    const Node& c = nodes_[static_cast<std::size_t>(n.left)];
    if (c.prio > n.prio || !Less(n.left, t) || lmax > n.key) *ordered = false;
  }
  if (n.right >= 0) {
    dev = std::max(dev, Recompute(n.right, &sr, &rmin, &rmax, ordered));
    const Node& c = nodes_[static_cast<std::size_t>(n.right)];
    if (c.prio > n.prio || Less(n.right, t) || rmin < n.key) *ordered = false;
  }
  s->Set(sl, n.own, sr);
  *kmin = lmin;
  *kmax = rmax;
  const double d[] = {s->q.c4 - n.sub.q.c4, s->q.c3 - n.sub.q.c3, s->q.c2 - n.sub.q.c2, s->q.c1 - n.sub.q.c1,
                      s->q.c0 - n.sub.q.c0, s->f - n.sub.f,       s->ep2 - n.sub.ep2,   s->eb - n.sub.eb,
                      lmin - n.kmin,        rmax - n.kmax};
  for (double x : d) dev = std::max(dev, std::abs(x));
  return dev;
}

double IncrementalDugoffCost::AggregateDeviation(bool* ordered) const {
  *ordered = true;
  if (root_ < 0) return 0.0;
  Sums s;
  double kmin, kmax;
  return Recompute(root_, &s, &kmin, &kmax, ordered);
}

int IncrementalDugoffCost::HeightOf(int t) const {
  if (t < 0) return 0;
  const Node& n = nodes_[static_cast<std::size_t>(t)];
  return 1 + std::max(HeightOf(n.left), HeightOf(n.right));
}

int IncrementalDugoffCost::Height() const { return HeightOf(root_); }

// ---- the estimator ----

ExactIncrementalEstimator::ExactIncrementalEstimator(const ExactIncrementalOptions& o)
    : o_(o),
      ring_(static_cast<std::size_t>(o.window)),
      usable_(static_cast<std::size_t>(o.window), 0),
      cost_(static_cast<std::size_t>(o.window)) {
  Reset();
}

void ExactIncrementalEstimator::Reset() {
  memory_.Reset();
  count_ = 0;
  skipped_ = 0;
  std::fill(usable_.begin(), usable_.end(), 0);
  cost_.Clear();
  last_ = MuEstimate{};
  last_min_ = IncrementalDugoffCost::Minimum{};
  has_verdict_ = assessed_ = false;
  since_assessed_ = 0;
  verdict_ = ExcitationVerdict{};
  mean_error_.reset();
}

const DugoffWindow& ExactIncrementalEstimator::BuildWindow(long long first) {
  window_.Clear();
  for (long long i = first; i < count_; ++i) {
    const std::size_t slot = static_cast<std::size_t>(i % o_.window);
    if (usable_[slot]) window_.AddTerm(ring_[slot]);
  }
  return window_;
}

MuEstimate ExactIncrementalEstimator::Update(const TireSample& s) { return memory_.Apply(s, Claim(s)); }

MuEstimate ExactIncrementalEstimator::Claim(const TireSample& s) {
  assessed_ = false;
  if (s.discontinuity && count_ > 0) {
    // The source restarted: the window begins again with this sample (as the adapter).
    count_ = 0;
    std::fill(usable_.begin(), usable_.end(), 0);
    cost_.Clear();
    last_ = MuEstimate{};
    has_verdict_ = false;
    }
  // This update solves when the window fills (from then on at every
  // sample) or a warm-up bound is due.
  SolveTimer timer(count_ + 1 >= o_.window || (count_ + 1) % kWarmUpBoundEvery == 0);
  const std::size_t slot = static_cast<std::size_t>(count_ % o_.window);
  if (usable_[slot]) cost_.Erase(static_cast<std::uint32_t>(slot));  // the sample leaving the window
  const bool ok = IsUsable(s, o_.alpha_min_rad);
  usable_[slot] = ok;
  if (ok) {
    ring_[slot] = DugoffWindow::TermOf(s);
    cost_.Insert(static_cast<std::uint32_t>(slot), ring_[slot]);
  } else {
    ++skipped_;
  }
  ++count_;
  if (count_ >= o_.window) {
    MuEstimate e = Estimate();
    timer.Stop(&e.solve_ns, &e.solve_cpu_ns);
    last_ = e;
    last_.solved = false;
    last_.solve_ns = last_.fit_ns = 0;
    last_.solve_cpu_ns = NAN;
    return e;
  }
  if (count_ % kWarmUpBoundEvery == 0) {
    // Before the first window is full: what the samples so far show, a bound.
    const DugoffWindow& w = BuildWindow(0);
    if (w.size() >= static_cast<std::size_t>(o_.min_samples)) {
      last_ = MuEstimate{};
      last_.status = MuStatus::kLowerBound;
      last_.mu_lower = WindowLowerBound(w, o_.excitation.bound_quantile, WarmUpNoise(w));
      last_.fresh = true;
      last_.samples_used = w.size();
      last_.samples_skipped = skipped_;
      MuEstimate e = last_;
      timer.Stop(&e.solve_ns, &e.solve_cpu_ns);
      return e;
    }
  }
  MuEstimate e = last_;
  e.fresh = false;
  e.samples_skipped = skipped_;
  return e;
}

MuEstimate ExactIncrementalEstimator::Estimate() {
  MuEstimate e;
  e.fresh = true;
  e.samples_used = cost_.size();
  e.samples_skipped = skipped_;
  if (cost_.size() < static_cast<std::size_t>(o_.min_samples)) {
    // Few usable samples: the bound over them is cheap.
    if (!cost_.empty()) e.mu_lower = WindowLowerBound(BuildWindow(count_ - o_.window), o_.excitation.bound_quantile);
    e.status = MuStatus::kNoData;
    has_verdict_ = false;  // the next window with enough samples is assessed at once
    return e;
  }
  const auto t0 = std::chrono::steady_clock::now();
  last_min_ = cost_.Minimise(o_.mu_min, o_.mu_max);
  e.fit_ns = Elapsed(t0);
  e.solved = true;
  const double mu = last_min_.mu, cost = last_min_.cost;
  e.iterations = last_min_.pieces;
  e.final_cost = cost;
  if (!has_verdict_ || ++since_assessed_ >= o_.assess_every) {
    // As the adapter: the test with the fit's cost (its RMS error is the noise
    // the bound discounts), and the mean force error of the fit.
    const DugoffWindow& w = BuildWindow(count_ - o_.window);
    verdict_ = AssessWindow(w, 1.0, cost, o_.excitation);
    mean_error_ = w.MeanAbsError(mu);
    has_verdict_ = assessed_ = true;
    since_assessed_ = 0;
  }
  e.mu_lower = verdict_.mu_lower;
  e.mean_force_error_n = mean_error_;
  const double linear = cost_.LinearCost();
  if (mu >= cost_.MaxBreakpoint() || linear - cost <= 1e-9 * linear + 1e-12) {
    e.status = MuStatus::kLowerBound;  // no sample depends on mu there, or mu explains nothing
    return e;
  }
  if (mu <= o_.mu_min * (1 + 1e-9) || mu >= o_.mu_max * (1 - 1e-9)) {
    e.status = MuStatus::kDiverged;  // at an end of the range: the range's number, not the data's
    return e;
  }
  if (o_.excitation.enabled) {
    if (!verdict_.determined) {
      e.status = MuStatus::kLowerBound;
      return e;
    }
    if (verdict_.Disagrees(mu)) {
      e.status = MuStatus::kLowerBound;  // the fit above the data's interval: no point (ExcitationVerdict::Disagrees)
      e.mu_upper = mu;
      return e;
    }
    e.mu = verdict_.Clamp(mu);
    e.mu_upper = verdict_.mu_upper;
  } else {
    e.mu = mu;
    e.mu_lower = std::min(*e.mu_lower, mu);
    e.mu_upper = std::isfinite(verdict_.mu_upper) ? std::max(verdict_.mu_upper, mu) : mu;
  }
  e.status = MuStatus::kConverged;
  return e;
}

std::unique_ptr<MuEstimator> CreateExactIncremental(const OptionMap& options) {
  return std::make_unique<ExactIncrementalEstimator>(ParseOptions<ExactIncrementalOptions>(options, "exact_incremental"));
}

}  // namespace mubench
