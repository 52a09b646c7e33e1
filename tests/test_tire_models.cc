// Tire truth models: the friction bound for every input, the peak and the
// cornering stiffness of the Magic Formula, Dugoff as the seed's equations.
#include <cmath>

#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/error.h"
#include "core/magic_formula.h"
#include "core/tire_model.h"

namespace mubench {
namespace {

class AllTireModels : public ::testing::TestWithParam<std::string> {};

TEST_P(AllTireModels, NeverExceedsTheFrictionLimit) {
  TireParams p;
  const auto tire = CreateTireModel(GetParam(), p);
  int checked = 0;
  for (double mu : {0.05, 0.2, 0.6, 0.9, 1.2})
    for (double fz : {500.0, 2000.0, 4000.0, 8000.0})
      for (double kappa = -0.9; kappa <= 1.0; kappa += 0.05)
        for (double alpha = -1.2; alpha <= 1.2; alpha += 0.01) {
          const TireForces f = tire->Forces(fz, kappa, alpha, mu);
          ASSERT_TRUE(std::isfinite(f.fx_n) && std::isfinite(f.fy_n));
          ASSERT_LE(std::hypot(f.fx_n, f.fy_n), mu * fz * (1.0 + 1e-12)) << GetParam() << " mu " << mu << " fz " << fz
                                                                          << " kappa " << kappa << " alpha " << alpha;
          ++checked;
        }
  EXPECT_GT(checked, 100000);
}

TEST_P(AllTireModels, SignsFollowIso8855) {
  const auto tire = CreateTireModel(GetParam(), TireParams{});
  EXPECT_LT(tire->Forces(4000, 0.0, 0.02, 0.9).fy_n, 0.0);  // positive slip angle, negative force
  EXPECT_GT(tire->Forces(4000, 0.0, -0.02, 0.9).fy_n, 0.0);
  EXPECT_GT(tire->Forces(4000, 0.02, 0.0, 0.9).fx_n, 0.0);  // drive slip, forward force
  EXPECT_LT(tire->Forces(4000, -0.02, 0.0, 0.9).fx_n, 0.0);
  const TireForces zero = tire->Forces(4000, 0.0, 0.0, 0.9);
  EXPECT_EQ(zero.fx_n, 0.0);
  EXPECT_EQ(zero.fy_n, 0.0);
  const TireForces lifted = tire->Forces(0.0, 0.1, 0.1, 0.9);
  EXPECT_EQ(lifted.fy_n, 0.0);
}

TEST_P(AllTireModels, CorneringStiffnessAtSmallSlipIsTheParameterAndIndependentOfMu) {
  TireParams p;
  p.load_sensitivity_p = 0.0;
  const auto tire = CreateTireModel(GetParam(), p);
  const double a = 1e-5;
  for (double mu : {0.2, 0.9}) {
    const double c = -tire->Forces(p.nominal_load_n, 0.0, a, mu).fy_n / std::tan(a);
    EXPECT_NEAR(c, p.cornering_stiffness_n_per_rad, 1e-3 * p.cornering_stiffness_n_per_rad) << GetParam() << " mu " << mu;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, AllTireModels, ::testing::Values("magic_formula", "dugoff", "brush"));

TEST(MagicFormula, PeakIsMuTimesLoad) {
  TireParams p;
  const MagicFormulaTire tire(p);
  for (double mu : {0.05, 0.6, 0.9})
    for (double fz : {2000.0, 4000.0, 6000.0}) {
      double peak = 0.0;
      for (double a = 0.0; a < 0.6; a += 1e-5) peak = std::max(peak, -tire.Forces(fz, 0.0, a, mu).fy_n);
      EXPECT_NEAR(peak, mu * fz, 1e-6 * mu * fz);
    }
}

TEST(MagicFormula, PeakArgumentSolvesTheShape) {
  // For E = 0 the peak is at B x = tan(pi / (2 C)).
  EXPECT_NEAR(MagicFormulaTire::PeakArgument(1.3, 0.0), std::tan(M_PI / 2.6), 1e-12);
  const double u = MagicFormulaTire::PeakArgument(1.3, -0.5);
  const double w = u + 0.5 * (u - std::atan(u));
  EXPECT_NEAR(1.3 * std::atan(w), M_PI / 2, 1e-12);
}

TEST(MagicFormula, StiffnessDependsOnLoadAsMf52) {
  TireParams p;  // load_sensitivity_p = 2
  EXPECT_NEAR(p.CorneringStiffness(p.nominal_load_n), p.cornering_stiffness_n_per_rad, 1e-9);
  // Degressive: doubling the load gives less than double the stiffness.
  EXPECT_LT(p.CorneringStiffness(2 * p.nominal_load_n), 2 * p.cornering_stiffness_n_per_rad);
  EXPECT_GT(p.CorneringStiffness(2 * p.nominal_load_n), p.cornering_stiffness_n_per_rad);
  p.stiffness_scale = 0.9;
  EXPECT_NEAR(p.CorneringStiffness(p.nominal_load_n), 0.9 * p.cornering_stiffness_n_per_rad, 1e-9);
}

TEST(MagicFormula, CombinedSlipReducesLateralForce) {
  const MagicFormulaTire tire(TireParams{});
  const double pure = tire.Forces(4000, 0.0, 0.05, 0.9).fy_n;
  const double combined = tire.Forces(4000, 0.05, 0.05, 0.9).fy_n;
  EXPECT_LT(std::abs(combined), std::abs(pure));
}

TEST(Dugoff, MatchesTheSeedEquations) {
  const double c = 60000, fz = 4000, mu = 0.6;
  for (double a : {0.001, 0.01, 0.02, 0.05, 0.2}) {
    const double t = std::tan(a);
    const double lambda = mu * fz / (2 * c * std::abs(t));
    const double f = lambda < 1 ? (2 - lambda) * lambda : 1.0;
    EXPECT_NEAR(DugoffLateralForce(c, t, fz, mu), -c * t * f, 1e-9);
    TireParams p;
    p.cornering_stiffness_n_per_rad = c;
    p.load_sensitivity_p = 0.0;
    EXPECT_NEAR(DugoffTire(p).Forces(fz, 0.0, a, mu).fy_n, -c * t * f, 1e-9);
  }
  // Below half the limit the force does not depend on mu.
  EXPECT_EQ(DugoffLateralForce(c, 0.005, fz, 0.6), DugoffLateralForce(c, 0.005, fz, 1.2));
}

TEST(Brush, SlidesAtThreeMuFzOverStiffness) {
  TireParams p;
  p.load_sensitivity_p = 0.0;
  const BrushTire tire(p);
  const double fz = 4000, mu = 0.9;
  const double slide = std::atan(3 * mu * fz / p.cornering_stiffness_n_per_rad);
  EXPECT_NEAR(-tire.Forces(fz, 0.0, slide * 1.0001, mu).fy_n, mu * fz, 1e-9);
  EXPECT_LT(-tire.Forces(fz, 0.0, slide * 0.9, mu).fy_n, mu * fz);
}

TEST(TireModel, UnknownNameAndBadParamsAreErrors) {
  EXPECT_THROW(CreateTireModel("pacejka96", TireParams{}), InputError);
  TireParams p;
  p.mf_shape_lateral = 2.5;
  EXPECT_THROW(CreateTireModel("magic_formula", p), InputError);
}

}  // namespace
}  // namespace mubench
