// The shared window cost: equal to the seed's equations, continuous and
// differentiable at the breakpoints, analytic derivatives equal to finite
// differences (the LM Jacobian check).
#include <cmath>

#include <gtest/gtest.h>

#include "core/dugoff.h"
#include "estimators/dugoff_window.h"
#include "tests/estimator_data.h"

namespace mubench {
namespace {

TEST(DugoffWindow, ModelIsTheSeedsDugoffForce) {
  for (double alpha : {-0.2, -0.03, 0.002, 0.05, 0.3}) {
    DugoffWindow w;
    const TireSample s{0, 0.0, 3500.0, alpha, 55000.0};
    w.Add(s);
    const DugoffTerm& t = w.terms()[0];
    for (double mu : {0.05, 0.3, 0.9, 1.5}) {
      const double fy = DugoffLateralForce(55000.0, std::tan(alpha), 3500.0, mu);
      const double y_model = DugoffWindow::Model(t, mu);
      EXPECT_NEAR(y_model, alpha > 0 ? -fy : fy, 1e-9 * std::abs(fy) + 1e-9) << alpha << " " << mu;
    }
  }
}

TEST(DugoffWindow, BranchesMeetWithEqualValueAndSlope) {
  DugoffWindow w;
  w.Add({0, -1000, 4000, 0.02, 60000});
  const DugoffTerm& t = w.terms()[0];
  const double bp = t.breakpoint, h = 1e-7;
  EXPECT_NEAR(DugoffWindow::Model(t, bp - h), DugoffWindow::Model(t, bp + h), 1e-6);
  EXPECT_NEAR(DugoffWindow::ModelDmu(t, bp - h), 0.0, 1e-2);
  EXPECT_EQ(DugoffWindow::ModelDmu(t, bp + h), 0.0);
}

TEST(DugoffWindow, AnalyticDerivativesMatchFiniteDifferences) {
  const auto samples = testing::DugoffSweep({.mu = 0.5, .samples = 400, .fy_noise_n = 30});
  DugoffWindow w;
  for (const auto& s : samples)
    if (IsUsable(s, 1e-3)) w.Add(s);
  for (double mu : {0.02, 0.1, 0.3, 0.5, 0.8, 1.4}) {
    double g = 0, h = 0;
    w.GradientAndCurvature(mu, &g, &h);
    const double d = 1e-6;
    const double fd = (w.Cost(mu + d) - w.Cost(mu - d)) / (2 * d);
    EXPECT_NEAR(g, fd, 1e-5 * (std::abs(fd) + 1.0)) << "mu " << mu;
    // Per term: dy/dmu and dy/dk against central differences.
    for (std::size_t i = 0; i < w.size(); i += 37) {
      const DugoffTerm& t = w.terms()[i];
      for (double k : {0.8, 1.0, 1.2}) {
        const double fdm = (DugoffWindow::Model(t, mu + d, k) - DugoffWindow::Model(t, mu - d, k)) / (2 * d);
        const double fdk = (DugoffWindow::Model(t, mu, k + d) - DugoffWindow::Model(t, mu, k - d)) / (2 * d);
        EXPECT_NEAR(DugoffWindow::ModelDmu(t, mu, k), fdm, 1e-4 * (std::abs(fdm) + 1.0));
        EXPECT_NEAR(DugoffWindow::ModelDk(t, mu, k), fdk, 1e-4 * (std::abs(fdk) + 1.0));
      }
    }
  }
}

TEST(DugoffWindow, FlatAboveTheLargestBreakpoint) {
  const auto samples = testing::DugoffSweep({.mu = 0.5, .samples = 400});
  DugoffWindow w;
  for (const auto& s : samples)
    if (IsUsable(s, 1e-3)) w.Add(s);
  const double top = w.MaxBreakpoint();
  EXPECT_EQ(w.Cost(top), w.Cost(top * 1.5));
  EXPECT_EQ(w.Cost(top), w.LinearCost());
  double g = 1, h = 1;
  w.GradientAndCurvature(top * 1.01, &g, &h);
  EXPECT_EQ(h, 0.0);  // zero Jacobian
}

}  // namespace
}  // namespace mubench
