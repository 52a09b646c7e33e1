// The excitation test (estimators/excitation.h, docs/estimators.md): decided
// on the force plateau, which every tire shares, with its interval; checked on
// windows whose answer is known.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/magic_formula.h"
#include "estimators/excitation.h"

namespace mubench {
namespace {

constexpr double kC = 60000, kFz = 4000;

// A window sweeping the slip angle up to alpha_max (rad) and back, twice, on
// tire model `tire` at friction mu; `fx_n` is a longitudinal force held throughout.
DugoffWindow Sweep(const TireModel& tire, double mu, double alpha_max, double fx_n = 0.0, int n = 2000) {
  DugoffWindow w;
  for (int i = 0; i < n; ++i) {
    const double phase = std::fmod(2.0 * i / n, 1.0);
    const double a = alpha_max * (phase < 0.5 ? 2 * phase : 2 - 2 * phase) + 1e-3;
    TireSample s{0, tire.Forces(kFz, 0, a, mu).fy_n, kFz, a, kC, false, fx_n};
    w.Add(s);
  }
  return w;
}

TireParams Params() {
  TireParams p;
  p.cornering_stiffness_n_per_rad = kC;
  p.nominal_load_n = kFz;
  p.load_sensitivity_p = 0;
  return p;
}

TEST(Excitation, TireAtItsLimitIsDeterminedAndItsIntervalHoldsTheTruth) {
  ExcitationOptions o;
  for (double mu : {0.2, 0.6, 0.9}) {
    const BrushTire brush(Params());
    const MagicFormulaTire mf(Params());
    for (const TireModel* t : {static_cast<const TireModel*>(&brush), static_cast<const TireModel*>(&mf)}) {
      // Up to about twice the slip of the peak: the plateau is in the window.
      const double alpha = std::atan(2.5 * mu * kFz / kC);
      const ExcitationVerdict v = AssessWindow(Sweep(*t, mu, alpha), 1.0, 0.0, o);
      EXPECT_TRUE(v.determined) << t->name() << " mu " << mu << " slope " << v.plateau_slope_upper;
      EXPECT_LE(v.mu_lower, mu + 1e-9) << t->name();
      EXPECT_GE(v.mu_upper, mu - 1e-9) << t->name();
      EXPECT_LT(v.mu_upper - v.mu_lower, 0.35 * mu) << t->name();
    }
  }
}

TEST(Excitation, TireAtHalfItsGripIsNotDetermined) {
  // The case the seed's test missed: a fit always finds a number, the data does not.
  ExcitationOptions o;
  const MagicFormulaTire mf(Params());
  const double mu = 0.9;
  // Slip for half the grip: the linear force C tan(alpha) = 0.5 mu Fz.
  const ExcitationVerdict v = AssessWindow(Sweep(mf, mu, std::atan(0.5 * mu * kFz / kC)), 1.0, 0.0, o);
  EXPECT_FALSE(v.determined) << "slope ratio " << v.plateau_slope_upper;
  EXPECT_GT(v.plateau_slope_upper, 0.5);
  EXPECT_LE(v.mu_lower, 0.5 * mu);
}

TEST(Excitation, BrakingDoesNotFakeAPlateau) {
  // Straight braking at 0.5 g on a dry road: tiny slip angles, a large
  // longitudinal force; the combined force does not grow with the lateral
  // slip, yet the tire is far from its limit (0.9).
  ExcitationOptions o;
  const MagicFormulaTire mf(Params());
  const ExcitationVerdict v = AssessWindow(Sweep(mf, 0.9, 0.01, 0.5 * kFz), 1.0, 0.0, o);
  EXPECT_LT(v.lateral_share, o.min_lateral_share);
  EXPECT_FALSE(v.determined);
}

TEST(Excitation, ARelaxationLoopIsNotAPlateau) {
  // The force keeps rising while the slip reverses within a narrow band (the
  // tire's relaxation lag): a steep negative slope, no tire's curve.
  ExcitationOptions o;
  DugoffWindow w;
  for (int i = 0; i < 2000; ++i) {
    const double x = 0.33 + 0.005 * std::sin(i * 0.01);  // slip demand C tan(a) / Fz
    const double y = 0.25 - 0.06 * std::sin(i * 0.01) + 0.01 * std::cos(i * 0.01);
    const double a = std::atan(x * kFz / kC);
    w.Add(TireSample{0, -y * kFz, kFz, a, kC});
  }
  const ExcitationVerdict v = AssessWindow(w, 1.0, 0.0, o);
  EXPECT_LT(v.plateau_slope_lower, o.min_plateau_slope);
  EXPECT_FALSE(v.determined);
}

TEST(Excitation, LowerBoundIsTheCombinedForce) {
  ExcitationOptions o;
  DugoffWindow w;
  for (int i = 0; i < 100; ++i) w.Add(TireSample{0, -0.3 * kFz, kFz, 0.05, kC, false, 0.4 * kFz});
  EXPECT_NEAR(WindowLowerBound(w, o.bound_quantile), 0.5, 1e-12);  // hypot(0.3, 0.4)
}

}  // namespace
}  // namespace mubench
