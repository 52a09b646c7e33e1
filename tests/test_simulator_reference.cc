// The simulator against its own past: six runs (MF, TMeasy, brush and Dugoff
// tires, the suv, 426 Hz and 1 kHz, dry to ice) compared with reference outputs
// written by the simulator before the tire evaluations were made faster
// (tests/data/simulator_reference/, make_reference.sh there). The speed-up is
// meant to change nothing but rounding, so the tolerance is far below physics:
// per value, a millionth of the column's range in the reference, plus two units
// of the ninth significant digit (both sides are written to 9 digits, so a value
// sitting on a rounding boundary may flip its last digit). docs/simulator.md
// states the tolerance and the deviation measured.
// Also: the Magic Formula's shape table against its formula (relative error), and Forces(alpha)
// against ForcesTan(tan alpha).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/magic_formula.h"
#include "core/tire_presets.h"
#include "core/wheels.h"
#include "datasets/road.h"
#include "datasets/simulator.h"

namespace mubench {
namespace {

constexpr double kRangeTolerance = 1e-6;       // of the column's range
constexpr double kUtilisationTolerance = 1e-6; // |F| / (mu_max Fz), per wheel and sample

struct Reference {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};

Reference ReadReference(const std::string& name) {
  const std::string path = std::string(MUBENCH_TEST_DATA) + "/simulator_reference/" + name + ".csv";
  std::ifstream in(path);
  Reference ref;
  std::string line;
  if (!std::getline(in, line)) return ref;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) ref.names.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
    ref.rows.push_back(values);
  }
  return ref;
}

// Two units of the ninth significant digit of v.
double Quantum(double v) {
  if (v == 0.0) return 0.0;
  return 2.0 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 8.0);
}

struct Case {
  const char* name;
  const char* scenario;
  const char* road;
  const char* tire;     // preset or family; empty: the default
  const char* vehicle;  // empty: the default
  double rate_hz;
};

// Test names and messages show the case by its name.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SimulatorReference : public ::testing::TestWithParam<Case> {};

TEST_P(SimulatorReference, MatchesTheOutputsBeforeTheSpeedUp) {
  const Case& c = GetParam();
  const Reference ref = ReadReference(c.name);
  ASSERT_FALSE(ref.rows.empty()) << c.name;
  SimulationConfig cfg;  // as `mubench simulate` with the default noise and seed
  cfg.scenario = c.scenario;
  cfg.roads = {ParseRoadState(c.road, "test")};
  if (*c.tire) SelectTire(cfg, c.tire, "test");
  if (*c.vehicle) SelectVehicle(cfg, c.vehicle, "test");
  cfg.rate_hz = c.rate_hz;
  const Dataset ds = Simulate(cfg);

  double worst = 0.0;  // largest |difference| beyond the digit quantum, over the range
  std::string worst_at;
  for (std::size_t col = 0; col < ref.names.size(); ++col) {
    const std::string& name = ref.names[col];
    const auto& sim = ds.Get(name);
    double lo = ref.rows[0][col], hi = lo;
    for (const auto& r : ref.rows) lo = std::min(lo, r[col]), hi = std::max(hi, r[col]);
    const double range = std::max(hi - lo, 1e-300);
    for (const auto& r : ref.rows) {
      const auto i = static_cast<std::size_t>(std::llround(r[0] * c.rate_hz));
      ASSERT_LT(i, sim.size()) << c.name;
      const double diff = std::abs(sim[i] - r[col]);
      ASSERT_LE(diff, kRangeTolerance * range + Quantum(r[col]))
          << c.name << " " << name << " at t = " << r[0] << ": " << sim[i] << " against " << r[col];
      const double beyond = std::max(0.0, diff - Quantum(r[col])) / range;
      if (beyond > worst) worst = beyond, worst_at = name;
    }
  }
  // The friction utilisation the harness uses, per wheel.
  auto at = [&](const std::string& name) { return std::find(ref.names.begin(), ref.names.end(), name) - ref.names.begin(); };
  double worst_u = 0.0;
  for (auto w : kWheelNames) {
    const std::string suffix(w);
    const auto cfx = at("true_fx_" + suffix), cfy = at("true_fy_" + suffix), cfz = at("true_fz_" + suffix),
               cmu = at("true_mu_" + suffix);
    const auto& fx = ds.Get("true_fx_" + suffix);
    const auto& fy = ds.Get("true_fy_" + suffix);
    const auto& fz = ds.Get("true_fz_" + suffix);
    const auto& mu = ds.Get("true_mu_" + suffix);
    for (const auto& r : ref.rows) {
      const auto i = static_cast<std::size_t>(std::llround(r[0] * c.rate_hz));
      const double u_ref = std::hypot(r[cfx], r[cfy]) / (r[cmu] * r[cfz]);
      const double u_sim = std::hypot(fx[i], fy[i]) / (mu[i] * fz[i]);
      worst_u = std::max(worst_u, std::abs(u_sim - u_ref));
    }
  }
  EXPECT_LE(worst_u, kUtilisationTolerance) << c.name;
  RecordProperty("worst_beyond_digit_over_range", std::to_string(worst));
  RecordProperty("worst_column", worst_at);
  RecordProperty("worst_utilisation_difference", std::to_string(worst_u));
  std::printf("%s: largest difference beyond the 9th digit %.3g of the range (%s); utilisation %.3g\n", c.name, worst,
              worst_at.c_str(), worst_u);
}

INSTANTIATE_TEST_SUITE_P(
    Runs, SimulatorReference,
    ::testing::Values(Case{"chicane_dry", "chicane", "dry", "", "", 426.0},
                      Case{"circle_wet", "circle", "wet", "", "", 426.0},
                      Case{"chicane_wet_tmeasy", "chicane", "wet", "tmeasy_car", "", 426.0},
                      Case{"dlc_dry_brush", "double_lane_change", "dry", "brush", "", 426.0},
                      Case{"slalom_snow_suv", "slalom", "snow", "", "suv", 426.0},
                      Case{"sine_ice_dugoff_1khz", "sine_steer", "ice", "dugoff", "", 1000.0}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(MagicFormulaShape, TableMatchesTheFormulaForEveryPreset) {
  std::vector<std::pair<double, double>> shapes = {{1.3, -0.5}, {1.65, -0.5}};
  for (const auto& p : TirePresets()) {
    if (p.model != "magic_formula") continue;
    TireParams t;
    for (const auto& [k, v] : p.params) t.Set(k, v, "test");
    shapes.emplace_back(t.mf_shape_lateral, t.mf_curvature_lateral);
    shapes.emplace_back(t.mf_shape_longitudinal, t.mf_curvature_longitudinal);
  }
  for (const auto& [c, e] : shapes) {
    const MagicFormulaTire::Shape shape(c, e);
    EXPECT_TRUE(shape.tabulated()) << c << " " << e;
    EXPECT_LE(shape.max_table_error(), MagicFormulaTire::Shape::kMaxError);
    double worst = 0.0;
    for (int i = 0; i <= 200000; ++i) {
      const double u = 20.0 * (i + 1e-6) / 200000.0;  // from tiny slips to past the table's end
      worst = std::max(worst, std::abs(shape(u) / MagicFormulaTire::Shape::Exact(u, c, e) - 1.0));
    }
    EXPECT_LE(worst, 1e-13) << "C " << c << " E " << e;
  }
}

TEST(MagicFormulaShape, AnywhereInTheValidRangeTableOrFormulaIsWithinTolerance) {
  // A table that misses its check is not used; either way the shape is the
  // formula's (the check samples four points per piece: twice its bound here).
  for (double c : {1.01, 1.3, 1.6, 1.99})
    for (double e : {-9.9, -3.0, 0.0, 0.5, 0.99}) {
      const MagicFormulaTire::Shape shape(c, e);
      double worst = 0.0;
      for (int i = 0; i <= 20000; ++i) {
        const double u = 20.0 * (i + 0.5) / 20000.0;
        worst = std::max(worst, std::abs(shape(u) / MagicFormulaTire::Shape::Exact(u, c, e) - 1.0));
      }
      EXPECT_LE(worst, 2.0 * MagicFormulaTire::Shape::kMaxError) << "C " << c << " E " << e << (shape.tabulated() ? " (table)" : " (formula)");
    }
}

TEST(TireModels, ForcesOfAnAngleAreForcesOfItsTangent) {
  for (const auto& [family, d] : TireModelNames()) {
    const auto tire = CreateTireModel(family, TireParams{});
    for (double alpha : {-0.3, -0.02, 0.0, 0.01, 0.2, 1.2})
      for (double kappa : {-0.5, 0.0, 0.03, 0.4}) {
        const TireForces a = tire->Forces(4000.0, kappa, alpha, 0.8);
        const TireForces b = tire->ForcesTan(4000.0, kappa, std::tan(alpha), 0.8);
        EXPECT_EQ(a.fx_n, b.fx_n) << family;
        EXPECT_EQ(a.fy_n, b.fy_n) << family;
      }
  }
}

}  // namespace
}  // namespace mubench
