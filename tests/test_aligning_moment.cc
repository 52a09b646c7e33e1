// The tires' aligning moments against analytic facts: the sign convention of
// dataset-format.md (positive slip angle: Fy < 0, Mz > 0), the small-slip slope
// (trail at zero slip a/3 times the cornering stiffness), the brush's closed
// form against a numerical integration of its stress distribution, the trail
// falling before the force saturates, combined slip shrinking the trail, and
// Dugoff having no moment.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/magic_formula.h"
#include "core/tire_model.h"
#include "core/tmeasy.h"

namespace mubench {
namespace {

class MomentFamilies : public ::testing::TestWithParam<std::string> {};

TEST_P(MomentFamilies, PositiveSlipAngleGivesNegativeForceAndPositiveMoment) {
  const auto tire = CreateTireModel(GetParam(), TireParams{});
  ASSERT_TRUE(tire->HasAligningMoment());
  for (double mu : {0.05, 0.3, 0.9})
    for (double alpha : {0.001, 0.01}) {
      const TireForces f = tire->ForcesMoment(4000, 0.0, alpha * mu, mu);
      EXPECT_LT(f.fy_n, 0.0);
      EXPECT_GT(f.mz_nm, 0.0) << GetParam() << " mu " << mu << " alpha " << alpha * mu;
      const TireForces g = tire->ForcesMoment(4000, 0.0, -alpha * mu, mu);
      EXPECT_DOUBLE_EQ(g.mz_nm, -f.mz_nm);  // odd in the slip angle
    }
  // No lateral slip, no moment, whatever the longitudinal slip.
  EXPECT_EQ(tire->ForcesMoment(4000, 0.05, 0.0, 0.9).mz_nm, 0.0);
  EXPECT_EQ(tire->ForcesMoment(4000, -0.2, 0.0, 0.9).mz_nm, 0.0);
  EXPECT_EQ(tire->ForcesMoment(0.0, 0.0, 0.05, 0.9).mz_nm, 0.0);  // lifted
}

TEST_P(MomentFamilies, ForcesAreBitForBitThoseWithoutTheMoment) {
  TireParams p;
  const auto tire = CreateTireModel(GetParam(), p);
  for (double mu : {0.05, 0.9})
    for (double kappa = -0.5; kappa <= 0.5; kappa += 0.1)
      for (double ta = -1.0; ta <= 1.0; ta += 0.013) {
        const TireForces a = tire->ForcesTan(3500, kappa, ta, mu), b = tire->ForcesMomentTan(3500, kappa, ta, mu);
        ASSERT_EQ(a.fx_n, b.fx_n);
        ASSERT_EQ(a.fy_n, b.fy_n);
        ASSERT_EQ(a.mz_nm, 0.0);
        ASSERT_TRUE(std::isfinite(b.mz_nm));
      }
}

TEST_P(MomentFamilies, SmallSlipSlopeIsTrailAtZeroTimesCorneringStiffness) {
  TireParams p;  // load dependent stiffness: the slope follows C_alpha(Fz) and a(Fz)
  const auto tire = CreateTireModel(GetParam(), p);
  const double ta = 1e-6;
  for (double fz : {2000.0, 4000.0, 7000.0})
    for (double mu : {0.2, 0.9}) {
      const double slope = tire->ForcesMomentTan(fz, 0.0, ta, mu).mz_nm / ta;
      const double expected = p.ContactHalfLength(fz) / 3.0 * p.CorneringStiffness(fz);
      EXPECT_NEAR(slope, expected, 1e-4 * expected) << GetParam() << " fz " << fz << " mu " << mu;
    }
}

TEST_P(MomentFamilies, TrailFallsBeforeTheForceSaturatesAndTheMomentPeaksFirst) {
  const auto tire = CreateTireModel(GetParam(), TireParams{});
  for (double mu : {0.1, 0.9}) {
    double best_fy = 0, best_mz = 0, at_fy = 0, at_mz = 0, last_trail = std::numeric_limits<double>::infinity();
    bool trail_falls = true;
    for (int i = 1; i <= 4000; ++i) {
      const double ta = 0.5 * mu * i / 4000.0;
      const TireForces f = tire->ForcesMomentTan(4000, 0.0, ta, mu);
      const double trail = f.mz_nm / -f.fy_n;
      if (trail > last_trail + 1e-15) trail_falls = false;
      last_trail = trail;
      if (-f.fy_n > best_fy + 1e-9) best_fy = -f.fy_n, at_fy = ta;
      if (f.mz_nm > best_mz) best_mz = f.mz_nm, at_mz = ta;
    }
    if (GetParam() != "tmeasy") {  // TMeasy's trail rises again from its negative part
      EXPECT_TRUE(trail_falls) << GetParam();
    }
    // The moment's peak comes well before the force's (the brush's force
    // saturates at z = 1, its moment peaks at z = 1/4).
    EXPECT_LT(at_mz, 0.7 * at_fy) << GetParam() << " mu " << mu;
    // Beyond the force's peak the trail is at most a small fraction of a/3.
    const TireForces far = tire->ForcesMomentTan(4000, 0.0, at_fy * 1.2, mu);
    EXPECT_LT(far.mz_nm / -far.fy_n, 0.1 * TireParams{}.ContactHalfLength(4000) / 3.0) << GetParam();
  }
}

TEST_P(MomentFamilies, CombinedSlipShrinksTheMoment) {
  const auto tire = CreateTireModel(GetParam(), TireParams{});
  const double ta = 0.02;
  double last = tire->ForcesMomentTan(4000, 0.0, ta, 0.9).mz_nm;
  for (double kappa : {-0.02, -0.05, -0.1}) {
    const double mz = tire->ForcesMomentTan(4000, kappa, ta, 0.9).mz_nm;
    EXPECT_LT(mz, last) << GetParam() << " kappa " << kappa;
    last = mz;
  }
}

TEST_P(MomentFamilies, TrailScalesWithFrictionLikeThePeakSlip) {
  // The moment's peak moves to smaller slip on a slippery road: the moment
  // shows the friction before the force saturates.
  const auto tire = CreateTireModel(GetParam(), TireParams{});
  auto peak_at = [&](double mu) {
    double best = 0, at = 0;
    for (int i = 1; i <= 20000; ++i) {
      const double ta = 0.5 * i / 20000.0;
      const double mz = tire->ForcesMomentTan(4000, 0.0, ta, mu).mz_nm;
      if (mz > best) best = mz, at = ta;
    }
    return at;
  };
  EXPECT_NEAR(peak_at(0.1) / peak_at(0.9), 0.1 / 0.9, 0.02) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Families, MomentFamilies, ::testing::Values("magic_formula", "tmeasy", "brush"));

// Fy and Mz of the brush by integrating its stress over the contact: pressure
// p(x) = 3 Fz / (4a) (1 - (x/a)^2), bristle stress c_p (a - x) sigma in the
// adhesion zone (the leading part where it stays below mu_s p) and r mu_s p
// where it slides, with 2 c_p a^2 = C_alpha.
void IntegrateBrush(double c_alpha, double fz, double mu, double r, double a, double sigma, double* fy, double* mz) {
  const double cp = c_alpha / (2 * a * a);
  const int n = 200000;
  double f = 0, m = 0;
  bool sliding = false;
  for (int i = 0; i < n; ++i) {
    const double x = a - 2 * a * (i + 0.5) / n;  // from the leading edge backwards
    const double p = 3 * fz / (4 * a) * (1 - (x / a) * (x / a));
    const double stick = cp * (a - x) * sigma;
    if (stick > mu * p) sliding = true;  // once sliding, to the trailing edge
    const double q = sliding ? r * mu * p : stick;
    f += q, m += x * q;
  }
  const double dx = 2 * a / n;
  *fy = -f * dx;  // the stress opposes the slip
  *mz = -m * dx;  // moment about the contact centre, z up
}

TEST(Brush, MomentIsTheIntegralOfTheStressAndPeaksAtAQuarterOfFullSliding) {
  for (double r : {1.0, 0.8}) {
    TireParams p;
    p.load_sensitivity_p = 0.0;
    p.sliding_friction_ratio = r;
    const BrushTire tire(p);
    const double fz = p.nominal_load_n, mu = 0.7, a = p.ContactHalfLength(fz);
    const double full = 3 * mu * fz / p.cornering_stiffness_n_per_rad;  // tan(alpha) of full sliding
    for (double z : {0.05, 0.25, 0.5, 0.8, 0.99}) {
      double fy, mz;
      IntegrateBrush(p.cornering_stiffness_n_per_rad, fz, mu, r, a, z * full, &fy, &mz);
      const TireForces f = tire.ForcesMomentTan(fz, 0.0, z * full, mu);
      EXPECT_NEAR(f.fy_n, fy, 2e-4 * mu * fz) << "r " << r << " z " << z;
      EXPECT_NEAR(f.mz_nm, mz, 2e-4 * mu * fz * a) << "r " << r << " z " << z;
    }
    EXPECT_EQ(tire.ForcesMomentTan(fz, 0.0, 1.01 * full, mu).mz_nm, 0.0);  // full sliding
    if (r == 1.0) {
      // dMz/dz = mu Fz a (1 - z)^2 (1 - 4z): the peak at z = 1/4, 27/256 mu Fz a.
      double best = 0, at = 0;
      for (int i = 1; i < 10000; ++i) {
        const double mz = tire.ForcesMomentTan(fz, 0.0, full * i / 10000.0, mu).mz_nm;
        if (mz > best) best = mz, at = i / 10000.0;
      }
      EXPECT_NEAR(at, 0.25, 2e-4);
      EXPECT_NEAR(best, 27.0 / 256.0 * mu * fz * a, 1e-9 * mu * fz * a);
    } else {
      // With a lower sliding friction the moment turns negative before full
      // sliding, at z = 1 / (4 - 3r).
      const double z0 = 1.0 / (4.0 - 3.0 * r);
      EXPECT_GT(tire.ForcesMomentTan(fz, 0.0, 0.99 * z0 * full, mu).mz_nm, 0.0);
      EXPECT_LT(tire.ForcesMomentTan(fz, 0.0, 1.01 * z0 * full, mu).mz_nm, 0.0);
    }
  }
}

TEST(MagicFormula, TrailCrossesZeroAtItsNormalisedSlipAndGoesNegativeBeyond) {
  for (double zero : {0.7, 1.0, 1.5}) {
    TireParams p;
    p.load_sensitivity_p = 0.0;
    p.mf_trail_zero_slip = zero;
    const MagicFormulaTire tire(p);
    const double mu = 0.9, fz = p.nominal_load_n;
    // Normalised lateral slip s = tan(alpha) C_alpha / (Fz mu C_y u_peak_y).
    const double u_peak = MagicFormulaTire::PeakArgument(p.mf_shape_lateral, p.mf_curvature_lateral);
    const double ta0 = zero * mu * fz * p.mf_shape_lateral * u_peak / p.cornering_stiffness_n_per_rad;
    EXPECT_GT(tire.ForcesMomentTan(fz, 0.0, 0.99 * ta0, mu).mz_nm, 0.0) << zero;
    EXPECT_LT(tire.ForcesMomentTan(fz, 0.0, 1.01 * ta0, mu).mz_nm, 0.0) << zero;
    EXPECT_NEAR(tire.Trail(fz, zero), 0.0, 1e-12);
    EXPECT_NEAR(tire.Trail(fz, 0.0), p.ContactHalfLength(fz) / 3.0, 1e-15);
  }
}

TEST(Tmeasy, TrailOverLengthFollowsRill) {
  const double sy0 = 0.2, sye = 0.5;
  EXPECT_DOUBLE_EQ(TmeasyTire::TrailOverLength(0.0, sy0, sye), 1.0 / 6.0);
  EXPECT_NEAR(TmeasyTire::TrailOverLength(sy0, sy0, sye), 0.0, 1e-15);  // both branches meet at zero
  EXPECT_NEAR(TmeasyTire::TrailOverLength(sy0 * (1 + 1e-9), sy0, sye), 0.0, 1e-9);
  EXPECT_LT(TmeasyTire::TrailOverLength(0.3, sy0, sye), 0.0);  // the negative part
  EXPECT_NEAR(TmeasyTire::TrailOverLength(sye * (1 - 1e-9), sy0, sye), 0.0, 1e-12);
  EXPECT_EQ(TmeasyTire::TrailOverLength(0.7, sy0, sye), 0.0);
  double last = 1.0;
  for (double s = 0.0; s <= sy0; s += 0.01) {  // falling to the zero
    const double v = TmeasyTire::TrailOverLength(s, sy0, sye);
    EXPECT_LE(v, last);
    last = v;
  }
}

TEST(Dugoff, HasNoAligningMoment) {
  const auto tire = CreateTireModel("dugoff", TireParams{});
  EXPECT_FALSE(tire->HasAligningMoment());
  const TireForces f = tire->ForcesMoment(4000, 0.0, 0.05, 0.9);
  EXPECT_TRUE(std::isnan(f.mz_nm));
  EXPECT_EQ(f.fy_n, tire->Forces(4000, 0.0, 0.05, 0.9).fy_n);
}

TEST(TireModel, MomentKeysAreValidated) {
  std::string err;
  TireParams p;
  p.mf_trail_shape = 2.5;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("mf_trail_shape"), std::string::npos) << err;
  p = TireParams{};
  p.tm_trail_end_slip = 0.1;  // below the zero slip
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("tm_trail_end_slip"), std::string::npos) << err;
  p = TireParams{};
  p.Set("contact_half_length_m", 0.06, "test");
  EXPECT_EQ(p.contact_half_length_m, 0.06);
  EXPECT_TRUE(p.IsValid(&err));
}

}  // namespace
}  // namespace mubench
