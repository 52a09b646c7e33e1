#pragma once
// Synthetic tire data for estimator tests: a slip-angle sweep at a varying
// load, forces from the Dugoff model itself (so an estimator can be exact),
// or from the brush truth (core/brush.h) for estimators that assume it.
#include <cmath>
#include <vector>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/mu_estimator.h"
#include "core/rng.h"

namespace mubench::testing {

struct SweepSpec {
  double mu = 0.6;
  int samples = 2000;
  double alpha_amp_rad = 0.12;  ///< slip-angle amplitude
  double stiffness_scale = 1.0; ///< truth C_alpha / nominal
  double fy_noise_n = 0.0;
  double t0_s = 0.0;
  unsigned seed = 1;
};

inline constexpr double kNominalC = 60000.0;

/// The sweep's samples: slip angle and load on their sines, `make(alpha, fz,
/// rng)` the tire sample's force (and moment) at them, noise drawn from rng.
template <class Make>
std::vector<TireSample> Sweep(const SweepSpec& s, Make&& make) {
  std::vector<TireSample> out;
  Rng rng(s.seed);
  for (int i = 0; i < s.samples; ++i) {
    const double ph = 2.0 * M_PI * i / 400.0;
    const double alpha = s.alpha_amp_rad * std::sin(ph);
    const double fz = 4000.0 + 800.0 * std::sin(ph + 0.5);
    TireSample t{s.t0_s + i / 426.0, 0.0, fz, alpha, kNominalC};
    make(alpha, fz, rng, &t);
    out.push_back(t);
  }
  return out;
}

inline std::vector<TireSample> DugoffSweep(const SweepSpec& s) {
  return Sweep(s, [&](double alpha, double fz, Rng& rng, TireSample* t) {
    t->fy_n = DugoffLateralForce(s.stiffness_scale * kNominalC, std::tan(alpha), fz, s.mu);
    if (s.fy_noise_n > 0) t->fy_n += s.fy_noise_n * rng.Gaussian();
  });
}

/// The same sweep with forces from the brush truth (core/brush.h: one
/// friction coefficient, no load factor, stiffness independent of the load)
/// and its analytic aligning moment.
inline std::vector<TireSample> BrushSweep(const SweepSpec& s) {
  TireParams p;
  p.cornering_stiffness_n_per_rad = kNominalC;
  p.stiffness_scale = s.stiffness_scale;
  p.load_sensitivity_p = 0.0;
  const BrushTire tire(p);
  return Sweep(s, [&](double alpha, double fz, Rng& rng, TireSample* t) {
    const TireForces f = tire.ForcesMoment(fz, 0.0, alpha, s.mu);
    t->fy_n = f.fy_n;
    t->mz_nm = f.mz_nm;
    if (s.fy_noise_n > 0) {
      t->fy_n += s.fy_noise_n * rng.Gaussian();
      t->mz_nm += s.fy_noise_n / 25.0 * rng.Gaussian();  // the hub's moment noise (2 N m) beside its force noise (50 N)
    }
  });
}

/// Slip amplitude keeping every sample below half the grip (lambda >= 1;
/// brush utilisation at most 1 - (1 - 0.15)^3 = 0.39).
inline double LinearAmplitude(double mu) { return std::atan(0.45 * mu * 3200.0 / kNominalC); }

}  // namespace mubench::testing
