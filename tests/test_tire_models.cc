// Tire truth models: the friction bound for every input, the peak and the
// cornering stiffness of the Magic Formula, Dugoff as the seed's equations.
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "core/brush.h"
#include "core/dugoff.h"
#include "core/error.h"
#include "core/magic_formula.h"
#include "core/tire_model.h"
#include "core/tire_presets.h"
#include "core/tmeasy.h"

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

INSTANTIATE_TEST_SUITE_P(Models, AllTireModels, ::testing::Values("magic_formula", "tmeasy", "dugoff", "brush"));

// Every preset and family name as the simulator builds it: the preset's values,
// stiffness load dependent for the Magic Formula and TMeasy only.
struct Built {
  std::string model;
  TireParams params;
  std::unique_ptr<TireModel> tire;
};

Built Build(const std::string& name) {
  Built b;
  (void)ApplyTireChoice(name, &b.model, &b.params, "test");
  if (b.model != "magic_formula" && b.model != "tmeasy") b.params.load_sensitivity_p = 0.0;
  b.tire = CreateTireModel(b.model, b.params);
  return b;
}

std::vector<std::string> ChoiceNames() {
  std::vector<std::string> out;
  for (const auto& p : TirePresets()) out.push_back(p.name);
  for (const auto& [n, d] : TireModelNames()) out.push_back(n);
  return out;
}

class AllTireChoices : public ::testing::TestWithParam<std::string> {};

TEST_P(AllTireChoices, NeverExceedsItsPeakFriction) {
  const Built b = Build(GetParam());
  int checked = 0;
  for (double mu : {0.05, 0.3, 0.9, 1.2})
    for (double fz : {300.0, 2000.0, 4000.0, 8000.0, 12000.0}) {
      const double peak = b.tire->PeakFriction(fz, mu);
      ASSERT_GT(peak, 0.0);
      ASSERT_LE(peak, mu * TireParams::kMaxLoadFactor);
      for (double kappa = -0.95; kappa <= 1.0; kappa += 0.05)
        for (double alpha = -1.2; alpha <= 1.2; alpha += 0.015) {
          const TireForces f = b.tire->Forces(fz, kappa, alpha, mu);
          ASSERT_TRUE(std::isfinite(f.fx_n) && std::isfinite(f.fy_n));
          ASSERT_LE(std::hypot(f.fx_n, f.fy_n), peak * fz * (1.0 + 1e-12))
              << GetParam() << " mu " << mu << " fz " << fz << " kappa " << kappa << " alpha " << alpha;
          ++checked;
        }
    }
  EXPECT_GT(checked, 100000);
}

TEST_P(AllTireChoices, InitialSlopesAreTheStiffnesses) {
  // Central differences at 1e-5 rad (and 1e-5 slip): every family's curvature
  // term there is below 2e-4 of the linear one (the largest, TMeasy's
  // (dF0 s_M / F_M - 2) s / s_M, is about 1e-4), so 1e-3 is a safe bound that
  // still catches a wrong stiffness by far (load sensitivity moves it by 25 %).
  // The slip stiffness is C_kappa mu^q: each choice as given, and with q = 0.5
  // where it has none (every family scales it, the cornering stiffness not).
  Built given = Build(GetParam());
  std::vector<Built> variants;
  const double q0 = given.params.longitudinal_stiffness_mu_exponent;
  variants.push_back(std::move(given));
  if (q0 == 0.0) {
    Built b = Build(GetParam());
    b.params.longitudinal_stiffness_mu_exponent = 0.5;
    b.tire = CreateTireModel(b.model, b.params);
    variants.push_back(std::move(b));
  }
  const double h = 1e-5;
  for (const Built& b : variants)
    for (double fz : {b.params.nominal_load_n, 2.0 * b.params.nominal_load_n})
      for (double mu : {0.2, 0.9}) {
        const double q = b.params.longitudinal_stiffness_mu_exponent;
        const double cy = -(b.tire->Forces(fz, 0.0, h, mu).fy_n - b.tire->Forces(fz, 0.0, -h, mu).fy_n) / (2 * h);
        const double c_alpha = b.params.CorneringStiffness(fz);
        EXPECT_NEAR(cy, c_alpha, 1e-3 * c_alpha) << GetParam() << " q " << q << " fz " << fz << " mu " << mu;
        const double cx = (b.tire->Forces(fz, h, 0.0, mu).fx_n - b.tire->Forces(fz, -h, 0.0, mu).fx_n) / (2 * h);
        const double c_kappa = b.params.longitudinal_stiffness_per_n * std::pow(mu, q) * fz;
        EXPECT_NEAR(cx, c_kappa, 1e-3 * c_kappa) << GetParam() << " q " << q << " fz " << fz << " mu " << mu;
      }
}

TEST_P(AllTireChoices, PeakFrictionMatchesABruteForceSearch) {
  // The grid search's own error: for peaks it is below 1e-4 (quadratic slip
  // spacing near the small slips where the peaks are); Dugoff's force only
  // tends to its limit as the slip grows, and the grid ends at tan(alpha) = 14
  // or kappa = 4, where it is within 0.6 % of it.
  const Built b = Build(GetParam());
  const double tol = b.model == "dugoff" ? 6e-3 : 1e-3;
  for (double mu : {0.05, 0.6, 1.0})
    for (double fz : {1500.0, 4000.0, 8000.0}) {
      const double closed = b.tire->PeakFriction(fz, mu);
      const double searched = SearchPeakFriction(*b.tire, fz, mu);
      EXPECT_NEAR(searched, closed, tol * closed) << GetParam() << " mu " << mu << " fz " << fz;
      EXPECT_LE(searched, closed * (1 + 1e-12));
    }
}

TEST(TireModel, TodaysTiresKeepTheRoadsMuExactly) {
  // Where the peak depends neither on load nor on sliding, true_mu is the road's
  // mu bit for bit (so the default datasets are unchanged); elsewhere it is not.
  for (const auto& name : ChoiceNames()) {
    const Built b = Build(name);
    const bool todays = b.params.mu_load_sensitivity == 0.0 && !(b.model == "brush" && b.params.sliding_friction_ratio != 1.0);
    if (!todays) {
      EXPECT_NE(b.tire->PeakFriction(2 * b.params.nominal_load_n, 0.9), 0.9) << name;
      continue;
    }
    for (double mu : {0.05, 0.2, 0.6, 0.9})
      for (double fz : {0.0, 1.0, 4000.0, 9000.0}) EXPECT_EQ(b.tire->PeakFriction(fz, mu), mu) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Choices, AllTireChoices, ::testing::ValuesIn(ChoiceNames()));

TEST(TirePresets, AreWellFormed) {
  std::set<std::string> names;
  for (const auto& [n, d] : TireModelNames()) names.insert(n);
  for (const auto& p : TirePresets()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " is taken";
    EXPECT_FALSE(p.description.empty());
    EXPECT_NE(p.description.find('\n'), 0u);
    std::string model;
    TireParams params;
    EXPECT_TRUE(ApplyTireChoice(p.name, &model, &params, "test"));
    EXPECT_EQ(model, p.model);
    std::string err;
    EXPECT_TRUE(params.IsValid(&err)) << p.name << ": " << err;
  }
  // mf_default is the default truth, value for value.
  std::string model;
  TireParams params;
  ApplyTireChoice("mf_default", &model, &params, "test");
  const TireParams defaults;
  EXPECT_EQ(model, "magic_formula");
  for (const auto& k : TireParams::Keys()) EXPECT_EQ(params.*(k.member), defaults.*(k.member)) << k.name;
  // A family name changes the family only.
  params.mf_shape_lateral = 1.5;
  EXPECT_FALSE(ApplyTireChoice("dugoff", &model, &params, "test"));
  EXPECT_EQ(model, "dugoff");
  EXPECT_EQ(params.mf_shape_lateral, 1.5);
  try {
    ApplyTireChoice("pacejka", &model, &params, "--tire");
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--tire: unknown tire model 'pacejka'"), std::string::npos) << m;
    EXPECT_NE(m.find("tmeasy_car"), std::string::npos) << m;
  }
}

TEST(MagicFormula, ShapeFactorsAcrossTheirRangeKeepThePeakAtD) {
  // C in 1.1..1.7 and E in -2..0.9: w(u) = u - E (u - atan u) increases, so
  // PeakArgument's bisection finds the one u where C atan(w) = pi/2, and the
  // curve's maximum is D there.
  for (double c : {1.1, 1.2, 1.3, 1.5, 1.7})
    for (double e : {-2.0, -1.0, -0.5, 0.0, 0.3, 0.6, 0.9}) {
      const double u = MagicFormulaTire::PeakArgument(c, e);
      const double w = u - e * (u - std::atan(u));
      EXPECT_NEAR(c * std::atan(w), M_PI / 2, 1e-9) << "C " << c << " E " << e;
      TireParams p;
      p.mf_shape_lateral = c;
      p.mf_curvature_lateral = e;
      p.load_sensitivity_p = 0.0;
      std::string err;
      ASSERT_TRUE(p.IsValid(&err)) << err;
      const MagicFormulaTire tire(p);
      const double fz = 4000, mu = 0.9;
      const double b = p.cornering_stiffness_n_per_rad / (c * mu * fz);
      const double alpha_peak = std::atan(u / b);
      EXPECT_NEAR(-tire.Forces(fz, 0.0, alpha_peak, mu).fy_n, mu * fz, 1e-9 * mu * fz) << "C " << c << " E " << e;
      double best = 0;
      for (double a = 0; a < 1.55; a += 2e-5) best = std::max(best, -tire.Forces(fz, 0.0, a, mu).fy_n);
      EXPECT_NEAR(best, mu * fz, 1e-6 * mu * fz) << "C " << c << " E " << e;
      // Beyond the peak the force falls towards sin(C pi / 2) D.
      EXPECT_NEAR(-tire.Forces(fz, 0.0, 1.5706, mu).fy_n / (mu * fz), std::sin(c * M_PI / 2), 0.05) << "C " << c << " E " << e;
    }
}

TEST(Tmeasy, ReachesFmAtSmAndFsBeyondSs) {
  TireParams p;
  p.load_sensitivity_p = 0.0;
  const TmeasyTire tire(p);
  for (double mu : {0.2, 0.9})
    for (double fz : {2000.0, 4000.0, 8000.0}) {
      const TmeasyTire::Curve c = tire.Lateral(fz, mu);
      EXPECT_DOUBLE_EQ(c.f_m, mu * fz);
      EXPECT_DOUBLE_EQ(c.f_s, p.tm_sliding_ratio_lateral * mu * fz);
      EXPECT_GE(c.df0 * c.s_m / c.f_m, 2.0 - 1e-12);  // never a convex start
      EXPECT_NEAR(-tire.Forces(fz, 0.0, std::atan(c.s_m), mu).fy_n, c.f_m, 1e-9 * c.f_m);
      for (double k : {1.0001, 1.5, 3.0, 10.0})
        EXPECT_NEAR(-tire.Forces(fz, 0.0, std::atan(k * c.s_s), mu).fy_n, c.f_s, 1e-9 * c.f_m) << k;
      // Rising to s_M, falling from s_M to s_S, never above F_M.
      double prev = 0, prev_s = 0;
      for (int i = 1; i <= 2000; ++i) {
        const double s = c.s_s * 1.2 * i / 2000.0;
        const double f = -tire.Forces(fz, 0.0, std::atan(s), mu).fy_n;
        if (s <= c.s_m) {
          EXPECT_GE(f, prev - 1e-9);
        }
        if (prev_s > c.s_m && s <= c.s_s) {
          EXPECT_LE(f, prev + 1e-9);
        }
        EXPECT_LE(f, c.f_m * (1 + 1e-12));
        prev = f;
        prev_s = s;
      }
      // The same curve longitudinally with its own parameters.
      const TmeasyTire::Curve cx = tire.Longitudinal(fz, mu);
      const double kappa_m = cx.s_m / (1 - cx.s_m);  // s = kappa / (1 + kappa)
      EXPECT_NEAR(tire.Forces(fz, kappa_m, 0.0, mu).fx_n, cx.f_m, 1e-9 * cx.f_m);
    }
  // Combined slip: the resultant beyond both sliding slips is the sliding level.
  const TmeasyTire::Curve c = tire.Lateral(4000, 0.9);
  const TireForces f = tire.Forces(4000, 0.8, 1.2, 0.9);
  EXPECT_NEAR(std::hypot(f.fx_n, f.fy_n), c.f_s, 1e-6 * c.f_m);
}

TEST(Brush, StaticAndSlidingFrictionPeakAboveTheSlidingLevel) {
  TireParams p;
  p.load_sensitivity_p = 0.0;
  p.sliding_friction_ratio = 0.8;
  const BrushTire tire(p);
  const double fz = 4000, mu = 0.9, c = p.cornering_stiffness_n_per_rad;
  // Theory (core/brush.h): peak at z* = 1 / (3 - 2r), 0.8164 mu_s Fz for r = 0.8.
  const double z_star = 1.0 / (3.0 - 2.0 * 0.8);
  const double expected = 3 * z_star * (1 - z_star) * (1 - z_star) + 0.8 * z_star * z_star * (3 - 2 * z_star);
  EXPECT_NEAR(BrushTire::PeakOverStatic(0.8), expected, 1e-15);
  EXPECT_NEAR(expected, 0.8163, 1e-4);
  double best = 0, best_tan = 0;
  for (double a = 0; a < 0.6; a += 1e-5) {
    const double f = -tire.Forces(fz, 0.0, a, mu).fy_n;
    if (f > best) best = f, best_tan = std::tan(a);
  }
  EXPECT_NEAR(best, expected * mu * fz, 1e-6 * mu * fz);
  EXPECT_NEAR(best_tan, z_star * 3 * mu * fz / c, 1e-3 * best_tan);
  EXPECT_LT(best, mu * fz);  // below the static friction: part of the contact already slides
  // Full sliding (z >= 1): the sliding friction exactly.
  const double slide = std::atan(3 * mu * fz / c);
  EXPECT_NEAR(-tire.Forces(fz, 0.0, slide * 1.0001, mu).fy_n, 0.8 * mu * fz, 1e-9 * fz);
  EXPECT_NEAR(-tire.Forces(fz, 0.0, 1.2, mu).fy_n, 0.8 * mu * fz, 1e-9 * fz);
  EXPECT_GT(best, 0.8 * mu * fz * 1.01);
  EXPECT_DOUBLE_EQ(tire.PeakFriction(fz, mu), expected * mu);
  // Ratio 1 is the single-friction brush, value for value.
  p.sliding_friction_ratio = 1.0;
  const BrushTire one(p);
  for (double a : {0.01, 0.05, 0.1, 0.2})
    for (double r : {0.999999, 1.0}) {
      TireParams q = p;
      q.sliding_friction_ratio = r;
      // Continuous in r: the forces differ by at most (1 - r) mu Fz.
      EXPECT_NEAR(BrushTire(q).Forces(fz, 0.0, a, mu).fy_n, one.Forces(fz, 0.0, a, mu).fy_n, (1 - r) * mu * fz + 1e-9) << a;
    }
}

TEST(TireModel, PeakFrictionFallsTenPercentPerDoublingOfLoad) {
  for (const char* name : {"mf_load_sensitive", "tmeasy_car", "magic_formula", "dugoff", "brush"}) {
    Built b = Build(name);
    b.params.mu_load_sensitivity = -0.1;
    b.tire = CreateTireModel(b.model, b.params);
    const double fz0 = b.params.nominal_load_n, mu = 0.9;
    EXPECT_DOUBLE_EQ(b.tire->PeakFriction(fz0, mu), mu) << name;
    EXPECT_NEAR(b.tire->PeakFriction(2 * fz0, mu), 0.9 * mu, 1e-12) << name;
    EXPECT_NEAR(b.tire->PeakFriction(4 * fz0, mu), 0.8 * mu, 1e-12) << name;
    EXPECT_NEAR(b.tire->PeakFriction(0.5 * fz0, mu), 1.1 * mu, 1e-12) << name;
    // The forces themselves: a brute-force peak per load.
    const double tol = b.model == "dugoff" ? 6e-3 : 1e-3;
    const double p1 = SearchPeakFriction(*b.tire, fz0, mu), p2 = SearchPeakFriction(*b.tire, 2 * fz0, mu);
    EXPECT_NEAR(p2 / p1, 0.9, tol) << name;
  }
  TireParams p;
  p.mu_load_sensitivity = -0.1;
  EXPECT_EQ(p.PeakFrictionFactor(1e9), TireParams::kMinLoadFactor);  // clamped, positive
  EXPECT_EQ(p.PeakFrictionFactor(1.0), TireParams::kMaxLoadFactor);
  EXPECT_EQ(p.PeakFrictionFactor(0.0), TireParams::kMaxLoadFactor);
  p.mu_load_sensitivity = 0.0;
  EXPECT_EQ(p.PeakFrictionFactor(1e9), 1.0);
}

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
  for (auto [key, value] : std::vector<std::pair<std::string, double>>{{"sliding_friction_ratio", 0.0},
                                                                       {"sliding_friction_ratio", 1.2},
                                                                       {"mu_load_sensitivity", 0.8},
                                                                       {"tm_sliding_slip_lateral", 0.1},
                                                                       {"tm_sliding_ratio_longitudinal", 1.5},
                                                                       {"tm_peak_slip_lateral", -1.0}}) {
    TireParams q;
    q.Set(key, value, "test");
    std::string err;
    EXPECT_FALSE(q.IsValid(&err)) << key;
    EXPECT_NE(err.find(key), std::string::npos) << err;
  }
  TireParams q;
  EXPECT_THROW(q.Set("grip", 1.0, "test"), InputError);
}

}  // namespace
}  // namespace mubench
