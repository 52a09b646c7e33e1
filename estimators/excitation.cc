#include "estimators/excitation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mubench {

void ExcitationOptions::Bind(OptionBinder& b) {
  b.Add("excitation", &enabled, "judge excitation from the data; false runs the seed's test only (zero Jacobian)");
  b.Add("max_linear_ratio", &max_linear_ratio, "saturation needed: observed / linear-tire force of the most demanding samples (1)");
  b.Add("top_fraction", &top_fraction, "share of samples, by |Fy|/Fz, that the saturation looks at");
  b.Add("min_top_samples", &min_top_samples, "at least this many samples in that share");
  b.Add("min_force_ratio", &min_force_ratio, "median |Fy|/Fz of those samples needed: a real lateral force, not noise (1)");
  b.Add("min_utilisation", &min_utilisation, "median |Fy|/(mu Fz) of those samples needed (1)");
  b.Add("min_improvement", &min_improvement, "share of the linear tire's squared force error the fit must remove");
  b.Add("bound_quantile", &bound_quantile, "quantile of |Fy|/Fz reported as the lower bound");
  b.Add("online_memory", &online_memory, "online estimators: usable samples the excitation test looks back over");
  b.Add("online_assess_every", &online_assess_every, "online estimators: samples between two runs of the excitation test");
}

bool ExcitationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(max_linear_ratio > 0 && max_linear_ratio <= 1)) return fail(fmt::format("max_linear_ratio must be in (0, 1], found {}", max_linear_ratio));
  if (!(top_fraction > 0 && top_fraction <= 1)) return fail(fmt::format("top_fraction must be in (0, 1], found {}", top_fraction));
  if (min_top_samples < 1) return fail("min_top_samples must be at least 1");
  if (!(min_utilisation >= 0 && min_utilisation <= 1)) return fail("min_utilisation must be in [0, 1]");
  if (!(min_force_ratio >= 0 && min_force_ratio < 1)) return fail("min_force_ratio must be in [0, 1)");
  if (!(min_improvement >= 0 && min_improvement < 1)) return fail("min_improvement must be in [0, 1)");
  if (!(bound_quantile > 0 && bound_quantile <= 1)) return fail("bound_quantile must be in (0, 1]");
  if (online_memory < 1) return fail("online_memory must be at least 1");
  if (online_assess_every < 1) return fail("online_assess_every must be at least 1");
  return true;
}

double WindowLowerBound(const DugoffWindow& w, double q, double noise_n) {
  if (w.empty()) return 0.0;
  std::vector<double> u;
  u.reserve(w.size());
  for (const auto& t : w.terms()) u.push_back((std::abs(t.y) - 2.0 * noise_n) / t.a);
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(u.size() - 1)));
  std::nth_element(u.begin(), u.begin() + static_cast<long>(k), u.end());
  return std::max(0.0, u[k]);
}

ExcitationVerdict AssessWindow(const DugoffWindow& w, double mu_hat, double k_hat, double linear_cost, double fit_cost,
                               const ExcitationOptions& o) {
  ExcitationVerdict v;
  const double rms = w.empty() ? 0.0 : std::sqrt(2.0 * fit_cost / static_cast<double>(w.size()));
  v.mu_lower = WindowLowerBound(w, o.bound_quantile, std::isfinite(rms) ? rms : 0.0);
  if (w.empty() || !(mu_hat > 0)) return v;
  // The most loaded samples: largest |Fy| / Fz. (Ranking by the slip demand
  // C|tan a|/Fz instead would pick the samples whose slip-angle noise is
  // largest and fake a saturation; ranking by force errs towards linear.)
  std::vector<std::pair<double, std::size_t>> demand;
  demand.reserve(w.size());
  const auto& terms = w.terms();
  for (std::size_t i = 0; i < terms.size(); ++i) demand.push_back({terms[i].y / terms[i].a, i});
  std::size_t n_top = std::max<std::size_t>(static_cast<std::size_t>(o.min_top_samples),
                                            static_cast<std::size_t>(std::ceil(o.top_fraction * static_cast<double>(terms.size()))));
  n_top = std::min(n_top, terms.size());
  std::nth_element(demand.begin(), demand.begin() + static_cast<long>(n_top - 1), demand.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  const double top_demand = demand[n_top - 1].first;  // the smallest demand among the top samples
  auto median = [](std::vector<double>& x) {
    std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
    return x[x.size() / 2];
  };
  // The tire's own stiffness, seen at small slip in this window (load, wear and
  // pressure move it away from nominal): the median force ratio of samples whose
  // |Fy|/Fz is 5-30 % of the top samples'. Without enough of them, k_hat.
  std::vector<double> low;
  for (const auto& [d, i] : demand)
    if (d >= 0.05 * top_demand && d <= 0.3 * top_demand) low.push_back(terms[i].y / terms[i].lin);
  // Clamped to [0.75, 1.05]: a tire may well be softer than nominal (the
  // stiffness trap), rarely stiffer, and small-slip ratios from an observer's
  // slip-angle errors run high; a high k would only fake saturation.
  const double k_seen = low.size() >= 20 ? std::clamp(median(low), 0.75, 1.05) : k_hat;
  v.stiffness_seen = k_seen;
  std::vector<double> sat(n_top), util(n_top), force(n_top);
  for (std::size_t j = 0; j < n_top; ++j) {
    const DugoffTerm& t = terms[demand[j].second];
    sat[j] = t.y / (k_seen * t.lin);
    util[j] = t.y / (mu_hat * t.a);
    force[j] = t.y / t.a;
  }
  v.saturation = median(sat);
  v.utilisation = median(util);
  v.force_ratio = median(force);
  v.improvement = linear_cost > 0 ? 1.0 - fit_cost / linear_cost : 0.0;
  v.determined = v.force_ratio >= o.min_force_ratio && v.saturation <= o.max_linear_ratio &&
                 v.utilisation >= o.min_utilisation &&
                 v.improvement >= o.min_improvement;
  return v;
}

OnlineExcitation::OnlineExcitation(const ExcitationOptions& o) : o_(o), ring_(static_cast<std::size_t>(o.online_memory)) {}

void OnlineExcitation::Reset() {
  next_ = size_ = 0;
  since_ = 0;
  has_verdict_ = false;
  verdict_ = ExcitationVerdict{};
}

void OnlineExcitation::Add(const DugoffTerm& t) {
  ring_[next_] = t;
  next_ = (next_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
  ++since_;
}

void OnlineExcitation::Assess(double mu_hat, double k_hat) {
  since_ = 0;
  window_.Clear();
  for (std::size_t i = 0; i < size_; ++i) window_.AddTerm(ring_[(next_ + ring_.size() - size_ + i) % ring_.size()]);
  has_verdict_ = true;
  if (!o_.enabled) {
    verdict_ = ExcitationVerdict{};
    const double cost = window_.Cost(mu_hat, k_hat);
    verdict_.mu_lower = WindowLowerBound(window_, o_.bound_quantile, std::sqrt(2.0 * cost / std::max<double>(1.0, window_.size())));
    return;
  }
  verdict_ = AssessWindow(window_, mu_hat, k_hat, window_.LinearCost(k_hat), window_.Cost(mu_hat, k_hat), o_);
}

}  // namespace mubench
