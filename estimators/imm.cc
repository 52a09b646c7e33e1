#include "estimators/imm.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stopwatch.h"

namespace mubench {

void ImmOptions::Bind(OptionBinder& b) {
  b.Add("alpha_min_rad", &alpha_min_rad, "samples with |alpha| below this are skipped (rad)");
  b.Add("mu_dry", &mu_dry, "nominal (initial) friction of the dry mode");
  b.Add("mu_wet", &mu_wet, "nominal friction of the wet mode");
  b.Add("mu_snow", &mu_snow, "nominal friction of the snow mode");
  b.Add("mu_ice", &mu_ice, "nominal friction of the ice mode");
  b.Add("dry_max", &dry_max, "upper end of the dry mode's friction interval");
  b.Add("ice_min", &ice_min, "lower end of the ice mode's friction interval");
  b.Add("initial_std", &initial_std, "initial standard deviation of each mode's mu (capped by the class width)");
  b.Add("mu_walk", &mu_walk, "random walk of each mode's mu (1/sqrt(s))");
  b.Add("k_min", &k_min, "lowest cornering-stiffness scale a mode may take (true / nominal)");
  b.Add("k_max", &k_max, "highest cornering-stiffness scale a mode may take");
  b.Add("k_std", &k_std, "initial standard deviation of the stiffness scale");
  b.Add("k_walk", &k_walk, "random walk of the stiffness scale (1/sqrt(s))");
  b.Add("sojourn_s", &sojourn_s, "mean time on one road state: the Markov chain's switching rate (s)");
  b.Add("sample_dt_s", &sample_dt_s, "sample spacing where the time stamps give none (s)");
  b.Add("residual_noise", &residual_noise, "share of the best mode's RMS residual counted as noise on top of noise_n");
  b.Add("noise_n", &noise_n, "force measurement noise, one standard deviation (N)");
  b.Add("source_variance", &source_variance, "add the force source's own variance of each sample (an observer's var_fy and var_alpha) to the noise of the likelihoods and the modes' updates");
  b.Add("model_error", &model_error, "relative force error of the Dugoff tire against a real tire at the peak of the transition bump");
  b.Add("transition_center", &transition_center, "slip demand over the mode's grip at the peak of the transition bump");
  b.Add("transition_width", &transition_width, "width of the transition bump in ln(slip demand over grip)");
  b.Add("plateau_floor", &plateau_floor, "lowest force a real tire gives on the plateau, as a share of mu Fz (sliding)");
  b.Add("plateau_onset", &plateau_onset, "slip demand over grip where the plateau term reaches half its value");
  b.Add("model_error_linear", &model_error_linear, "relative model error in the linear range (fading out towards the plateau)");
  b.Add("friction_margin", &friction_margin, "relative margin above a mode's friction mu_eff Fz before a force rules the mode out");
  b.Add("evidence_z", &evidence_z, "two modes' predictions must differ by more than this many sigma to be evidence");
  b.Add("dead_band", &dead_band, "residuals within this many sigma cost no likelihood");
  b.Add("correlation_samples", &correlation_samples, "consecutive samples per independent residual (tempers the likelihood)");
  b.Add("misfit_samples", &misfit_samples, "decay (samples) of the peak misfit: distance of the force outside a mode's band, in noise");
  b.Add("misfit_z", &misfit_z, "peak misfit of the most probable mode above which it claims nothing");
  b.Add("p_converged", &p_converged, "probability of the most likely mode needed for converged");
  b.Add("min_evidence", &min_evidence, "samples separating the top mode from each neighbour needed for converged");
  b.Add("hold_samples", &hold_samples, "samples that evidence counts for (one seed window)");
  b.Add("bound_memory", &bound_memory, "usable samples the lower bound looks back over");
  b.Add("assess_every", &assess_every, "usable samples between two computations of the bound");
  b.Add("bound_quantile", &bound_quantile, "quantile of (|F| - 2 noise) / Fz taken as the lower bound");
  claim.Bind(b);
}

bool ImmOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const std::array<std::pair<const char*, double>, 4> nominal = {
      {{"mu_dry", mu_dry}, {"mu_wet", mu_wet}, {"mu_snow", mu_snow}, {"mu_ice", mu_ice}}};
  if (!(dry_max > kRoadClassLower[0] && dry_max <= 5)) return fail(fmt::format("dry_max must be in (0.75, 5], found {}", dry_max));
  if (!(ice_min > 0 && ice_min < kRoadClassUpper[3])) return fail(fmt::format("ice_min must be in (0, 0.12), found {}", ice_min));
  for (int j = 0; j < kRoadClasses; ++j) {
    const double lo = j == 3 ? ice_min : kRoadClassLower[static_cast<std::size_t>(j)];
    const double hi = j == 0 ? dry_max : kRoadClassUpper[static_cast<std::size_t>(j)];
    const auto& [key, v] = nominal[static_cast<std::size_t>(j)];
    if (!(v >= lo && v <= hi)) return fail(fmt::format("{} must lie in the {} interval [{}, {}], found {}", key, kRoadClassNames[static_cast<std::size_t>(j)], lo, hi, v));
  }
  if (!(alpha_min_rad >= 0 && alpha_min_rad < 0.5)) return fail(fmt::format("alpha_min_rad must be in [0, 0.5), found {}", alpha_min_rad));
  if (!(initial_std > 0)) return fail(fmt::format("initial_std must be positive, found {}", initial_std));
  if (!(mu_walk >= 0 && std::isfinite(mu_walk))) return fail(fmt::format("mu_walk must be >= 0, found {}", mu_walk));
  if (!(k_min > 0 && k_min <= 1 && k_max >= 1 && k_max <= 10))
    return fail(fmt::format("k_min must be in (0, 1] and k_max in [1, 10], found {}, {}", k_min, k_max));
  if (!(k_std >= 0 && std::isfinite(k_std))) return fail(fmt::format("k_std must be >= 0, found {}", k_std));
  if (!(k_walk >= 0 && std::isfinite(k_walk))) return fail(fmt::format("k_walk must be >= 0, found {}", k_walk));
  if (!(sojourn_s > 0 && std::isfinite(sojourn_s))) return fail(fmt::format("sojourn_s must be positive, found {}", sojourn_s));
  if (!(sample_dt_s > 0 && sample_dt_s < 1)) return fail(fmt::format("sample_dt_s must be in (0, 1), found {}", sample_dt_s));
  if (!(noise_n > 0 && std::isfinite(noise_n))) return fail(fmt::format("noise_n must be positive, found {}", noise_n));
  if (!(residual_noise >= 0 && residual_noise <= 10)) return fail(fmt::format("residual_noise must be in [0, 10], found {}", residual_noise));
  if (!(model_error >= 0 && model_error < 1)) return fail(fmt::format("model_error must be in [0, 1), found {}", model_error));
  if (!(plateau_floor > 0 && plateau_floor <= 1)) return fail(fmt::format("plateau_floor must be in (0, 1], found {}", plateau_floor));
  if (!(model_error_linear >= 0 && model_error_linear < 1))
    return fail(fmt::format("model_error_linear must be in [0, 1), found {}", model_error_linear));
  if (!(friction_margin >= 0 && friction_margin < 1)) return fail(fmt::format("friction_margin must be in [0, 1), found {}", friction_margin));
  if (!(transition_center > 0 && transition_center < 100))
    return fail(fmt::format("transition_center must be in (0, 100), found {}", transition_center));
  if (!(transition_width > 0 && transition_width < 10)) return fail(fmt::format("transition_width must be in (0, 10), found {}", transition_width));
  if (!(plateau_onset > 0 && plateau_onset < 100)) return fail(fmt::format("plateau_onset must be in (0, 100), found {}", plateau_onset));
  if (!(evidence_z > 0 && std::isfinite(evidence_z))) return fail(fmt::format("evidence_z must be positive, found {}", evidence_z));
  if (!(dead_band >= 0 && std::isfinite(dead_band))) return fail(fmt::format("dead_band must be >= 0, found {}", dead_band));
  if (!(correlation_samples >= 1 && std::isfinite(correlation_samples)))
    return fail(fmt::format("correlation_samples must be >= 1, found {}", correlation_samples));
  if (!(misfit_z > 0 && std::isfinite(misfit_z))) return fail(fmt::format("misfit_z must be positive, found {}", misfit_z));
  if (!(misfit_samples >= 1 && misfit_samples <= 1e6)) return fail(fmt::format("misfit_samples must be in [1, 1e6], found {}", misfit_samples));
  if (!(p_converged > 0.5 && p_converged < 1)) return fail(fmt::format("p_converged must be in (0.5, 1), found {}", p_converged));
  if (min_evidence < 1 || min_evidence > 100000) return fail(fmt::format("min_evidence must be in [1, 100000], found {}", min_evidence));
  if (hold_samples < min_evidence) return fail(fmt::format("hold_samples must be >= min_evidence, found {}", hold_samples));
  if (bound_memory < 1 || bound_memory > 10000000) return fail(fmt::format("bound_memory must be in [1, 1e7], found {}", bound_memory));
  if (assess_every < 1) return fail(fmt::format("assess_every must be >= 1, found {}", assess_every));
  if (!(bound_quantile > 0 && bound_quantile <= 1)) return fail(fmt::format("bound_quantile must be in (0, 1], found {}", bound_quantile));
  return true;
}

ImmEstimator::ImmEstimator(const ImmOptions& o) : o_(o), misfit_decay_(std::exp(-1.0 / o.misfit_samples)) {
  nominal_ = {o.mu_dry, o.mu_wet, o.mu_snow, o.mu_ice};
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    lo_[u] = j == kModes - 1 ? o.ice_min : kRoadClassLower[u];
    hi_[u] = j == 0 ? o.dry_max : kRoadClassUpper[u];
  }
  ring_.resize(2 * static_cast<std::size_t>(o.bound_memory));
  Reset();
}

void ImmEstimator::ResetModes() {
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double sd = std::min(o_.initial_std, hi_[u] - lo_[u]);
    m_[u] = {nominal_[u], 1.0, sd * sd, 0.0, o_.k_std * o_.k_std};
    prob_[u] = 1.0 / kModes;
    misfit_[u] = 0.0;
    for (std::size_t r = 2 * u; r <= 2 * u + 1; ++r) {
      // The dry mode has no neighbour above, the ice mode none below: always separated there.
      const bool none = (j == 0 && r == 0) || (j == kModes - 1 && r == 2 * u + 1);
      decisive_[r].assign(static_cast<std::size_t>(o_.min_evidence), none ? (1LL << 60) : -(1LL << 60));
      decisive_next_[r] = 0;
    }
  }
  confident_mode_ = -1;
}

void ImmEstimator::Reset() {
  memory_.Reset();
  ResetModes();
  index_ = usable_ = 0;
  skipped_ = 0;
  any_usable_ = false;
  has_last_t_ = false;
  ring_next_ = ring_size_ = 0;
  since_bound_ = 0;
  bound_ = 0.0;
  last_f_ = step_ms_ = 0.0;
  abs_error_ = 0.0;
  resid_ms_ = 0.0;
}

double ImmEstimator::RelativeModelError(double s) const {
  if (!(s > 0)) return o_.model_error_linear;
  const double l = std::log(s / o_.transition_center) / o_.transition_width;
  const double q = s / o_.plateau_onset, q4 = q * q * q * q;
  return o_.model_error_linear / (1.0 + q4) + o_.model_error * std::exp(-0.5 * l * l);
}

double ImmEstimator::Predict(const DugoffTerm& t, double mu, double k, double* dy_dmu, double* dy_dk, double* mu_eff_out) {
  // Friction circle: the lateral grip left beside |Fx| is sqrt(mu^2 - (Fx/Fz)^2).
  const double r = t.fx / t.a;
  const double floor = 1e-3 * mu;
  double mu_eff = mu, dmu_eff = 1.0;
  if (r > 0) {
    const double m2 = mu * mu - r * r;
    if (m2 > floor * floor) {
      mu_eff = std::sqrt(m2);
      dmu_eff = mu / mu_eff;
    } else {
      mu_eff = floor;  // the mode cannot carry the longitudinal force: it predicts (almost) no lateral force
      dmu_eff = 0.0;
    }
  }
  if (mu_eff_out) *mu_eff_out = mu_eff;
  *dy_dmu = DugoffWindow::ModelDmu(t, mu_eff, k) * dmu_eff;
  *dy_dk = DugoffWindow::ModelDk(t, mu_eff, k);
  return DugoffWindow::Model(t, mu_eff, k);
}

MuEstimate ImmEstimator::Update(const TireSample& s) { return memory_.Apply(s, Claim(s)); }

MuEstimate ImmEstimator::Claim(const TireSample& s) {
  MuEstimate e;
  e.fresh = true;
  const long long i = index_++;
  if (s.discontinuity) {
    // The source re-initialised: what came before does not belong with this.
    const std::size_t skipped = skipped_;
    Reset();
    skipped_ = skipped;
    index_ = i + 1;
  }
  if (!IsUsable(s, o_.alpha_min_rad)) {
    ++skipped_;
    return Finish(e, i);
  }
  const DugoffTerm t = DugoffWindow::TermOf(s);
  double dt = o_.sample_dt_s;
  if (has_last_t_ && std::isfinite(s.t_s) && s.t_s > last_t_ && s.t_s - last_t_ < 1.0) dt = s.t_s - last_t_;
  if (std::isfinite(s.t_s)) {
    last_t_ = s.t_s;
    has_last_t_ = true;
  }
  // The bound's memory and its noise (RMS step-to-step change of |F| over sqrt 2).
  ring_[ring_next_] = t;
  ring_[ring_next_ + static_cast<std::size_t>(o_.bound_memory)] = t;
  if (++ring_next_ == static_cast<std::size_t>(o_.bound_memory)) ring_next_ = 0;
  if (ring_size_ < static_cast<std::size_t>(o_.bound_memory)) ++ring_size_;
  if (any_usable_) {
    const double d = t.f - last_f_;
    const double g = 1.0 / std::min<double>(static_cast<double>(usable_), o_.bound_memory);
    step_ms_ += g * (d * d - step_ms_);
  }
  last_f_ = t.f;
  any_usable_ = true;
  ++usable_;
  ++since_bound_;

  // 1./2. Every mode's prediction and its band [lo, hi]: the model error
  // where this mode sees the sample on its curve, except that no tire gives
  // more than its friction, so the band ends at mu_eff Fz (1 + friction_margin)
  // above. The noise comes on top. Adjacent modes are separated when the
  // higher one's band lies above the lower one's by more than evidence_z
  // noise; a mode is ruled out when the force lies above its band by more than
  // dead_band noise (beyond its friction: model-free physics). A force below a
  // mode's band rules nothing out alone (a softer or earlier-bending tire, or a
  // biased force measurement, gives that too: the stiffness trap); it costs
  // likelihood only on samples that are evidence.
  // The noise: the measurement noise and the best mode's recent RMS residual
  // (what no mode explains: force measurement error, a tire shape no mode has).
  const double noise2 = o_.noise_n * o_.noise_n + o_.residual_noise * o_.residual_noise * resid_ms_;
  const double noise = std::sqrt(noise2);
  std::array<double, kModes> y{}, lo{}, hi{}, err{};
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    double hm, hk, mu_eff;
    y[u] = Predict(t, m_[u].mu, m_[u].k, &hm, &hk, &mu_eff);
    const double ay = std::abs(y[u]);
    // On the plateau (weight q^4 / (1 + q^4), q = s / plateau_onset) a real
    // tire gives between plateau_floor mu_eff Fz (sliding) and mu_eff Fz.
    const double sj = m_[u].k * t.x / mu_eff, q = sj / o_.plateau_onset, q4 = q * q * q * q;
    err[u] = RelativeModelError(sj) * ay + q4 / (1.0 + q4) * std::max(0.0, ay - o_.plateau_floor * mu_eff * t.a);
    lo[u] = y[u] - err[u];
    hi[u] = std::max(y[u], std::min(y[u] + err[u], mu_eff * t.a * (1.0 + o_.friction_margin)));
  }
  std::array<bool, kModes - 1> separated{};
  std::array<bool, kModes> out{};
  bool evidence = false;
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    out[u] = t.y - hi[u] > o_.dead_band * noise;
    evidence = evidence || out[u];
  }
  for (int j = 0; j + 1 < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    separated[u] = lo[u] - hi[u + 1] > o_.evidence_z * noise || out[u] != out[u + 1];
    evidence = evidence || separated[u];
  }

  // 3. Mixing (only on evidence: elsewhere the probabilities hold).
  std::array<Mode, kModes> mixed = m_;
  std::array<double, kModes> c = prob_;
  if (evidence) {
    const double leave = -std::expm1(-dt / o_.sojourn_s);  // probability of leaving a mode within dt
    const double stay = 1.0 - leave, move = leave / (kModes - 1);
    for (int j = 0; j < kModes; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      double cj = 0;
      std::array<double, kModes> w{};
      for (int k = 0; k < kModes; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        w[uk] = (k == j ? stay : move) * prob_[uk];
        cj += w[uk];
      }
      c[uj] = cj;
      if (!(cj > 0)) continue;
      Mode x{0, 0, 0, 0, 0};
      for (int k = 0; k < kModes; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        w[uk] /= cj;
        x.mu += w[uk] * m_[uk].mu;
        x.k += w[uk] * m_[uk].k;
      }
      for (int k = 0; k < kModes; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const double dm = m_[uk].mu - x.mu, dk = m_[uk].k - x.k;
        x.pmm += w[uk] * (m_[uk].pmm + dm * dm);
        x.pmk += w[uk] * (m_[uk].pmk + dm * dk);
        x.pkk += w[uk] * (m_[uk].pkk + dk * dk);
      }
      // Back into the mode's box; the spread can be no wider than the box.
      x.mu = std::clamp(x.mu, lo_[uj], hi_[uj]);
      x.k = std::clamp(x.k, o_.k_min, o_.k_max);
      const double wm = hi_[uj] - lo_[uj], wk = o_.k_max - o_.k_min;
      x.pmm = std::min(x.pmm, wm * wm);
      x.pkk = std::min(x.pkk, wk * wk);
      const double lim = std::sqrt(x.pmm * x.pkk);
      x.pmk = std::clamp(x.pmk, -lim, lim);
      mixed[uj] = x;
    }
  }

  // 4. Mode-matched EKFs and the likelihoods.
  const double qm = o_.mu_walk * o_.mu_walk * dt, qk = o_.k_walk * o_.k_walk * dt;
  // With source_variance, the likelihoods and the modes' updates add the
  // source's own uncertainty of this sample where it gives one (an observer's
  // Fy and slip-angle variances, DugoffTerm::var_f; 0 for the truth). Off by
  // default: on paper's ekf forces it cost 7.6 points of score and added wrong
  // claims, and imm makes none on the biased drives without it
  // (docs/estimators.md, "The source's uncertainty").
  const double noise2_l = o_.source_variance ? noise2 + t.var_f : noise2;
  std::array<double, kModes> loglik{};
  double best_ll = -INFINITY;
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    Mode x = mixed[u];
    x.pmm += qm;
    x.pkk += qk;
    double hm, hk;
    const double yj = Predict(t, x.mu, x.k, &hm, &hk);
    const double r = t.y - yj;
    const double phm = x.pmm * hm + x.pmk * hk, phk = x.pmk * hm + x.pkk * hk;  // P H'
    const double hph = hm * phm + hk * phk;
    // Distance of the force outside this mode's band, in noise and state spread.
    const double outside = std::max({0.0, lo[u] - (y[u] - yj) - t.y, t.y - (hi[u] - (y[u] - yj))});
    const double z = outside / std::sqrt(noise2_l + hph);
    const double excess = std::max(0.0, z - o_.dead_band);
    misfit_[u] = std::max(z, misfit_[u] * misfit_decay_);
    loglik[u] = -0.5 * excess * excess / o_.correlation_samples;
    best_ll = std::max(best_ll, loglik[u]);
    const double sv = hph + (noise2_l + err[u] * err[u]) * o_.correlation_samples;  // correlated residuals: each counts 1/correlation_samples
    if (sv > 0 && hph > 0) {
      x.mu += phm / sv * r;
      x.k += phk / sv * r;
      x.pmm -= phm * phm / sv;
      x.pmk -= phm * phk / sv;
      x.pkk -= phk * phk / sv;
    }
    x.mu = std::clamp(x.mu, lo_[u], hi_[u]);
    x.k = std::clamp(x.k, o_.k_min, o_.k_max);
    x.pmm = std::max(x.pmm, 1e-12);
    x.pkk = std::max(x.pkk, 1e-12);
    m_[u] = x;
  }
  if (evidence) {
    double sum = 0;
    for (int j = 0; j < kModes; ++j) {
      const auto u = static_cast<std::size_t>(j);
      prob_[u] = c[u] * std::exp(loglik[u] - best_ll);
      sum += prob_[u];
    }
    for (auto& p : prob_) p /= sum;
    // Separation of mode j from its neighbour above and below.
    for (int j = 0; j + 1 < kModes; ++j) {
      if (!separated[static_cast<std::size_t>(j)]) continue;
      for (const std::size_t r : {static_cast<std::size_t>(2 * j + 1), static_cast<std::size_t>(2 * j + 2)}) {
        decisive_[r][static_cast<std::size_t>(decisive_next_[r])] = i;
        decisive_next_[r] = (decisive_next_[r] + 1) % o_.min_evidence;
      }
    }
  }
  // The best mode's squared residual (over about bound_memory samples).
  double best_r2 = INFINITY;
  for (int j = 0; j < kModes; ++j) best_r2 = std::min(best_r2, (t.y - y[static_cast<std::size_t>(j)]) * (t.y - y[static_cast<std::size_t>(j)]));
  // Mean |force error| of the mixture's prediction (over about bound_memory samples).
  double ymix = 0;
  for (int j = 0; j < kModes; ++j) ymix += prob_[static_cast<std::size_t>(j)] * y[static_cast<std::size_t>(j)];
  const double g = 1.0 / std::min<double>(static_cast<double>(usable_), o_.bound_memory);
  abs_error_ += g * (std::abs(ymix - t.y) - abs_error_);
  resid_ms_ += g * (best_r2 - resid_ms_);

  if (since_bound_ >= o_.assess_every || usable_ == 1) {
    SolveTimer timer;
    const DugoffTerm* first = ring_.data() + (ring_size_ < static_cast<std::size_t>(o_.bound_memory) ? 0 : ring_next_);
    bound_ = LowerBoundOf(first, ring_size_, o_.bound_quantile, std::sqrt(step_ms_ / 2.0), ws_);
    since_bound_ = 0;
    e.solved = true;
    timer.Stop(&e.solve_ns, &e.solve_cpu_ns);
  }
  return Finish(e, i);
}

MuEstimate ImmEstimator::Finish(MuEstimate e, long long i) {
  e.samples_used = static_cast<std::size_t>(usable_);
  e.samples_skipped = skipped_;
  if (!any_usable_) {
    e.status = MuStatus::kNoData;
    return e;
  }
  bool finite = std::isfinite(bound_) && std::isfinite(abs_error_) && std::isfinite(resid_ms_);
  double sum = 0;
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const Mode& x = m_[u];
    finite = finite && std::isfinite(misfit_[u]) && std::isfinite(prob_[u]) && prob_[u] >= 0 && std::isfinite(x.mu) && std::isfinite(x.k) && std::isfinite(x.pmm) &&
             std::isfinite(x.pmk) && std::isfinite(x.pkk);
    sum += prob_[u];
  }
  if (!finite || !(sum > 0.5 && sum < 1.5)) {
    // Numerical trouble: report it and start the bank again from the prior.
    ResetModes();
    if (!std::isfinite(bound_)) bound_ = 0.0;
    if (!std::isfinite(abs_error_)) abs_error_ = 0.0;
    if (!std::isfinite(resid_ms_)) resid_ms_ = 0.0;
    e.status = MuStatus::kDiverged;
    e.road_p = prob_;
    return e;
  }
  e.road_p = prob_;
  e.mean_force_error_n = abs_error_;
  int top = 0;
  for (int j = 1; j < kModes; ++j)
    if (prob_[static_cast<std::size_t>(j)] > prob_[static_cast<std::size_t>(top)]) top = j;
  const auto ut = static_cast<std::size_t>(top);
  // Road change: the most probable mode differs from the last confident one.
  if (confident_mode_ >= 0 && top != confident_mode_) {
    e.road_change = true;
    confident_mode_ = -1;
    // The old road's forces no longer bound this one's grip: the bound
    // forgets them and is taken again from the new road's first 0.1 s.
    ring_next_ = ring_size_ = 0;
    bound_ = 0.0;
    since_bound_ = std::max(0, o_.assess_every - kBoundAfterChange);
  }
  if (prob_[ut] >= o_.p_converged) confident_mode_ = top;
  // The oldest of the last min_evidence samples separating the top mode from
  // each neighbour is recent.
  const long long above = decisive_[2 * ut][static_cast<std::size_t>(decisive_next_[2 * ut])];
  const long long below = decisive_[2 * ut + 1][static_cast<std::size_t>(decisive_next_[2 * ut + 1])];
  // A claim also needs the top mode to fit the recent samples (any sample,
  // evidence or not; a peak of the distance outside its band, decaying over
  // misfit_samples, stays below misfit_z): after a road change without
  // evidence the old mode's misfit ends the claim at once rather than after
  // hold_samples.
  const bool evidenced = i - std::min(above, below) < o_.hold_samples && misfit_[ut] <= o_.misfit_z;
  e.mu_lower = bound_;
  if (!(evidenced && prob_[ut] >= o_.p_converged)) {
    e.status = MuStatus::kLowerBound;
    return e;
  }
  // The interval: the 5 % and 95 % quantiles of the mixture of the modes'
  // normals, each mode's variance inflated by correlation_samples (the EKF
  // took correlated residuals as independent ones, which shrinks it too
  // fast). A runner-up of a few per cent moves the quantiles a little, where
  // the mixture's mean and variance would widen the interval by its whole
  // distance.
  std::array<double, kModes> sd{};
  double x_lo = 1e300, x_hi = -1e300;
  for (int j = 0; j < kModes; ++j) {
    const auto u = static_cast<std::size_t>(j);
    sd[u] = std::sqrt(std::max(o_.correlation_samples * m_[u].pmm, 1e-12));
    x_lo = std::min(x_lo, m_[u].mu - 8 * sd[u]);
    x_hi = std::max(x_hi, m_[u].mu + 8 * sd[u]);
  }
  auto quantile = [&](double q) {
    double a = x_lo, b = x_hi;
    for (int it = 0; it < 40 && b - a > 1e-5; ++it) {
      const double x = 0.5 * (a + b);
      double cdf = 0;
      for (int j = 0; j < kModes; ++j) {
        const auto u = static_cast<std::size_t>(j);
        cdf += prob_[u] * 0.5 * std::erfc((m_[u].mu - x) / (sd[u] * std::sqrt(2.0)));
      }
      (cdf < q ? a : b) = x;
    }
    return 0.5 * (a + b);
  };
  // The reported mu is the most probable mode's (in its class, so that its
  // class and the most probable mode agree; the mixture mean would be pulled
  // across a class limit by a runner-up); the interval holds it and the bound.
  const double mu = std::clamp(m_[ut].mu, lo_[ut], std::nextafter(hi_[ut], 0.0));
  double lo = std::max(quantile(0.05), bound_);
  double hi = quantile(0.95);
  lo = std::min(lo, mu);
  hi = std::max(hi, mu);
  e.status = MuStatus::kConverged;
  e.mu = mu;
  e.mu_lower = std::max(0.0, lo);
  e.mu_upper = hi;
  return e;
}

std::unique_ptr<MuEstimator> CreateImm(const OptionMap& options) {
  return std::make_unique<ImmEstimator>(ParseOptions<ImmOptions>(options, "imm"));
}

}  // namespace mubench
