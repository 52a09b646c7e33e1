// The grip-margin indicator (core/grip_margin.h).
#include <gtest/gtest.h>

#include <cmath>

#include "core/grip_margin.h"
#include "core/wheels.h"

namespace mubench {
namespace {

Dataset WithColumns(bool fx_column) {
  Dataset ds;
  ds.meta.vehicle.mass_kg = 1000.0;
  ds.AddColumn("t", {0.0, 0.1, 0.2});
  ds.AddColumn("ax", {2.0, -4.0, kNaN});
  if (fx_column) ds.AddColumn("fx_fl", {100.0, kNaN, 300.0});
  return ds;
}

TEST(GripMargin, FxComesFromTheSourceThenTheDatasetThenAx) {
  GripOptions o;  // front-wheel drive, 65 % of the braking on the front axle
  const Dataset ds = WithColumns(true);
  const auto fx = GripFx(ds, kFL, {50.0, kNaN, kNaN}, o);
  EXPECT_DOUBLE_EQ(fx[0], 50.0);                       // the source's own
  EXPECT_DOUBLE_EQ(fx[1], 0.5 * 1000.0 * -4.0 * 0.65);  // no source, no column: ax split
  EXPECT_DOUBLE_EQ(fx[2], 300.0);                      // the column
  const Dataset bare = WithColumns(false);
  const auto rear = GripFx(bare, kRL, {}, o);
  EXPECT_DOUBLE_EQ(rear[0], 0.0);                           // front-wheel drive: the rear rolls
  EXPECT_DOUBLE_EQ(rear[1], 0.5 * 1000.0 * -4.0 * 0.35);   // and brakes with 35 %
  EXPECT_TRUE(std::isnan(rear[2]));                        // nothing known
  o.drive_share_front = 0.4;
  EXPECT_DOUBLE_EQ(GripFx(bare, kFR, {}, o)[0], 0.5 * 1000.0 * 2.0 * 0.4);
}

TEST(GripMargin, UsedMarginAndWarning) {
  EXPECT_DOUBLE_EQ(*MuUsed(-3000.0, 4000.0, 10000.0), 0.5);
  EXPECT_FALSE(MuUsed(100.0, 0.0, 0.0));
  EXPECT_FALSE(MuUsed(kNaN, 0.0, 1000.0));
  MuEstimate e;
  e.status = MuStatus::kLowerBound;
  e.mu_lower = 0.5;
  GripMargin g = GripMarginOf(e, 0.39, 0.8);
  EXPECT_NEAR(*g.margin, 0.11, 1e-12);
  EXPECT_FALSE(g.warning);
  g = GripMarginOf(e, 0.4, 0.8);  // exactly 0.8 of the known grip
  EXPECT_TRUE(g.warning);
  e.mu_lower.reset();
  g = GripMarginOf(e, 0.4, 0.8);  // nothing known: no margin, no warning
  EXPECT_FALSE(g.margin);
  EXPECT_FALSE(g.warning);
}

TEST(GripMargin, OptionsAreValidated) {
  std::string err;
  GripOptions o;
  EXPECT_TRUE(o.IsValid(&err));
  o.warn_share = 0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("warn_share"), std::string::npos);
  o = GripOptions{};
  o.brake_share_front = 1.5;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("brake_share_front"), std::string::npos);
}

}  // namespace
}  // namespace mubench
