#pragma once
// `imm`: an interacting-multiple-model road-state estimator (Blom and
// Bar-Shalom, IEEE TAC 1988) over a bank of road-state modes: dry, wet, snow,
// ice. Mode j is the Dugoff tire (seed eq. 2-4) at its own friction mu_j and
// a cornering-stiffness scale k_j (C -> k_j C: a softer tire is not taken for a
// slippery road, DESIGN.md's stiffness trap), the state of a two-state EKF;
// mu_j is kept inside that class's interval (kRoadClassLower/Upper, with
// `dry_max` and `ice_min` closing the open ends) and k_j inside [k_min, k_max],
// so that no mode can explain every road. Per usable sample:
//   1. every mode predicts the force, y_j = Dugoff(k_j C|tan a|, Fz, mu_eff_j)
//      with mu_eff_j = sqrt(mu_j^2 - (Fx/Fz)^2) (the lateral grip the friction
//      circle leaves beside the longitudinal force), with a band for the error
//      of a Dugoff tire against a real one that depends on where on its curve
//      the mode sees the sample (s = k C|tan a| / (mu_eff Fz)): small in the
//      linear range, a bump in the transition, between plateau_floor mu Fz and
//      mu Fz on the plateau, and never above the mode's friction; the noise is
//      noise_n plus the best mode's RMS residual;
//   2. adjacent modes are separated when their bands do not overlap (by
//      evidence_z noise), or one of them is ruled out (the force above its
//      band by dead_band noise) and the other not;
//   3. only on such evidence: Markov mixing (mean sojourn time sojourn_s) and
//      the likelihood update (the distance outside a mode's band beyond
//      dead_band noise costs, tempered by correlation_samples); otherwise the
//      probabilities hold;
//   4. each mode's EKF update of (mu_j, k_j) (random walks mu_walk, k_walk per sqrt(s));
//   5. combination: the mixture variance; mu is the most probable mode's.
// docs/estimators.md gives the formulas.
// Status: `converged` when the most probable mode holds at least p_converged,
// was separated from each of its neighbours by at least min_evidence samples
// within the last hold_samples samples (so a claim holds up to one
// 2000-sample window after its last evidence) and its peak misfit is at most
// misfit_z; else `lower_bound` with the
// model-free bound (quantile bound_quantile of (|F| - 2 noise) / Fz over the
// last bound_memory usable samples, computed every assess_every of them: the
// `solved` step); `no_data` before a usable sample; `diverged` for a
// non-finite state (which is reset to the prior). `road_p` is always set once a
// usable sample arrived; `road_change` marks the sample where the most
// probable mode first differs from the last mode that was confident
// (p >= p_converged).
#include <array>
#include <memory>
#include <vector>

#include "core/mu_estimator.h"
#include "core/options.h"
#include "estimators/dugoff_window.h"
#include "estimators/excitation.h"
#include "estimators/claim_memory.h"

namespace mubench {

struct ImmOptions {
  double alpha_min_rad = 1e-3;        ///< samples with |alpha| below this are skipped (rad)
  double mu_dry = 0.9;                ///< nominal (initial) friction of the dry mode (1)
  double mu_wet = 0.6;                ///< nominal friction of the wet mode (1)
  double mu_snow = 0.2;               ///< nominal friction of the snow mode (1)
  double mu_ice = 0.05;               ///< nominal friction of the ice mode (1)
  double dry_max = 1.5;               ///< upper end of the dry mode's interval (1)
  double ice_min = 0.02;              ///< lower end of the ice mode's interval (1)
  double initial_std = 0.1;           ///< initial standard deviation of each mode's mu (1), capped by the class width
  double mu_walk = 0.02;              ///< random walk of each mode's mu (1 / sqrt(s))
  double k_min = 0.7;                 ///< lowest cornering-stiffness scale (true C / nominal) a mode may take (1)
  double k_max = 1.3;                 ///< highest one (1)
  double k_std = 0.1;                 ///< initial standard deviation of the stiffness scale (1)
  double k_walk = 0.01;               ///< random walk of the stiffness scale (1 / sqrt(s))
  double sojourn_s = 10.0;            ///< mean time on one road state (s): the Markov chain's switching rate
  double sample_dt_s = 1.0 / 426.0;   ///< sample spacing used where the time stamps do not give one (s)
  double residual_noise = 1.0;        ///< share of the best mode's RMS residual counted as noise on top of noise_n (1)
  double noise_n = 100.0;             ///< force measurement noise (N, one standard deviation)
  bool source_variance = false;       ///< add the source's variance of each sample (DugoffTerm::var_f) to the likelihoods' noise
  // Relative force error of the Dugoff tire against a real tire, by where on
  // the curve mode j sees the sample (s = k C|tan a| / (mu_eff Fz), the slip
  // demand over the mode's grip): small in the linear range (the stiffness
  // scale absorbs a family's stiffness), largest in the transition (families
  // bend at different places), again small on the plateau (every family gives
  // mu Fz at its peak down to about 0.85 mu Fz sliding).
  double model_error = 0.3;              ///< peak of the transition bump (1)
  double transition_center = 1.0;       ///< s at the bump's peak (1)
  double transition_width = 0.45;       ///< the bump's width in ln s (one standard deviation)
  double plateau_floor = 0.85;          ///< on the plateau a real tire gives between this share of mu Fz (sliding) and mu Fz (1)
  double plateau_onset = 2.0;           ///< s where the plateau term reaches half its value (1)
  double model_error_linear = 0.12;      ///< the error in the linear range, fading out as the plateau term rises (1)
  double friction_margin = 0.03;         ///< margin above a mode's mu_eff Fz before a force rules the mode out (1)
  double evidence_z = 0.25;           ///< bands of two adjacent modes must be this many noise apart to separate them
  double dead_band = 1.0;             ///< distance outside a mode's band (noise units) that costs nothing; beyond it above the band, the mode is ruled out
  double correlation_samples = 10.0;  ///< consecutive samples per independent residual
  double misfit_samples = 200.0;      ///< decay of the peak misfit (samples): the force's distance outside a mode's band, in noise
  double misfit_z = 2.0;              ///< the most probable mode claims nothing while its peak misfit is above this
  double p_converged = 0.9;           ///< probability of the most likely mode needed for `converged` (1)
  int min_evidence = 20;              ///< samples separating the top mode from each neighbour needed for `converged`
  int hold_samples = 2000;            ///< those samples count this long (samples; one seed window)
  int bound_memory = 2000;            ///< usable samples the lower bound looks back over
  int assess_every = 426;             ///< usable samples between two computations of the bound (1 s at 426 Hz)
  double bound_quantile = 0.98;       ///< quantile of (|F| - 2 noise) / Fz taken as the lower bound

  /// Claims do not outlive their evidence (estimators/claim_memory.h): this estimator reads the curve below the limit, so a fifth of mu counts as evidence.
  ClaimMemoryOptions claim{.estimate_share = 0.2};
  void Bind(OptionBinder& b);
  bool IsValid(std::string* error) const;
};

/// Usable samples after a road change before the bound is taken again.
inline constexpr int kBoundAfterChange = 43;

class ImmEstimator : public MuEstimator {
 public:
  static constexpr int kModes = kRoadClasses;  ///< dry, wet, snow, ice (the order of road_p)

  explicit ImmEstimator(const ImmOptions& o);
  void Reset() override;
  MuEstimate Update(const TireSample& sample) override;

  /// Mode j's current mu, stiffness scale and mu variance (for tests).
  double mode_mu(int j) const { return m_[static_cast<std::size_t>(j)].mu; }
  double mode_k(int j) const { return m_[static_cast<std::size_t>(j)].k; }
  double mode_mu_variance(int j) const { return m_[static_cast<std::size_t>(j)].pmm; }
  /// Mode j's friction interval.
  double lower(int j) const { return lo_[static_cast<std::size_t>(j)]; }
  double upper(int j) const { return hi_[static_cast<std::size_t>(j)]; }

  /// Mode force prediction y (N, the direction the tire pushes) and its
  /// derivatives for a term at friction mu and stiffness scale k (the
  /// friction circle takes |Fx| first).
  static double Predict(const DugoffTerm& t, double mu, double k, double* dy_dmu, double* dy_dk, double* mu_eff = nullptr);
  /// The relative model error at slip demand over grip s (see ImmOptions).
  double RelativeModelError(double s) const;

 private:
  /// The estimator's own answer, before the claim memory.
  MuEstimate Claim(const TireSample& sample);
  struct Mode {
    double mu = 0, k = 1;              ///< the state
    double pmm = 0, pmk = 0, pkk = 0;  ///< its covariance
  };
  void ResetModes();
  MuEstimate Finish(MuEstimate e, long long i);

  ImmOptions o_;
  std::array<double, kModes> lo_{}, hi_{}, nominal_{};
  std::array<Mode, kModes> m_{};
  std::array<double, kModes> prob_{};
  double misfit_decay_ = 1.0;
  std::array<double, kModes> misfit_{};  // mean distance of the force outside each mode's band (noise units)
  // Index of the last min_evidence samples separating mode j from its
  // neighbour above (ring 2 j) and below (ring 2 j + 1).
  std::array<std::vector<long long>, 2 * kModes> decisive_;
  std::array<int, 2 * kModes> decisive_next_{};
  long long index_ = 0, usable_ = 0;
  std::size_t skipped_ = 0;
  bool any_usable_ = false;
  int confident_mode_ = -1;
  double last_t_ = 0.0;
  bool has_last_t_ = false;
  // Model-free bound: mirrored ring of the last bound_memory terms.
  std::vector<DugoffTerm> ring_;
  std::size_t ring_next_ = 0, ring_size_ = 0;
  int since_bound_ = 0;
  double bound_ = 0.0;
  double last_f_ = 0.0, step_ms_ = 0.0;  // RMS step-to-step change of |F|: the noise the bound discounts
  ExcitationWorkspace ws_;
  double abs_error_ = 0.0;
  double resid_ms_ = 0.0;  // the best mode's mean squared residual: noise no mode explains
  ClaimMemory memory_{o_.claim};
};

std::unique_ptr<MuEstimator> CreateImm(const OptionMap& options);

}  // namespace mubench
