#include "estimators/rls.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mubench {

void RlsOptions::Bind(OptionBinder& b) {
  online.Bind(b);
  b.Add("forgetting", &forgetting, "forgetting factor per used sample (memory about 1/(1 - f) samples)");
  b.Add("initial_variance", &initial_variance, "initial covariance of [mu, mu^2]");
}

bool RlsOptions::IsValid(std::string* error) const {
  if (!online.IsValid(error)) return false;
  if (!(forgetting > 0 && forgetting <= 1) || !(initial_variance > 0)) {
    if (error) *error = "expected forgetting in (0, 1] and initial_variance > 0";
    return false;
  }
  return true;
}

RlsEstimator::RlsEstimator(const RlsOptions& o) : OnlineMuEstimator(o.online), o_(o) { ResetState(); }

void RlsEstimator::ResetState() {
  const double m = o_.online.mu_init;
  theta_ << m, m * m;
  p_ = Eigen::Matrix2d::Identity() * o_.initial_variance;
}

double RlsEstimator::mu() const { return std::clamp(theta_(0), o_.online.mu_min, o_.online.mu_max); }

bool RlsEstimator::Step(const DugoffTerm& t, double* error_n) {
  *error_n = DugoffWindow::Model(t, mu()) - t.y;
  if (!(t.y < o_.online.regime_ratio * t.lin)) return false;
  // Scaled regressor (divide by Fz) keeps P well conditioned whatever the load.
  const Eigen::Vector2d phi(1.0, -t.b / t.a);
  const double y = t.y / t.a;
  const Eigen::Vector2d pphi = p_ * phi;
  // Weighted RLS: a sample of weight w counts as w samples (w = 1 unweighted).
  const double denom = o_.forgetting / t.w + phi.dot(pphi);
  const Eigen::Vector2d gain = pphi / denom;
  theta_ += gain * (y - phi.dot(theta_));
  p_ = (p_ - gain * pphi.transpose()) / o_.forgetting;
  p_ = 0.5 * (p_ + p_.transpose());  // keep it symmetric
  // Bound the covariance so a long stretch without excitation cannot blow it up.
  if (p_.trace() > 1e6) p_ *= 1e6 / p_.trace();
  return true;
}

std::unique_ptr<MuEstimator> CreateRls(const OptionMap& options) {
  return std::make_unique<RlsEstimator>(ParseOptions<RlsOptions>(options, "rls"));
}

}  // namespace mubench
