// Resampling onto a uniform grid: interpolation, the low-pass before decimation.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "datasets/resample.h"

namespace mubench {
namespace {

std::vector<double> Times(double rate_hz, std::size_t n, double t0 = 0.0) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + static_cast<double>(i) / rate_hz;
  return t;
}

std::vector<double> Tone(const std::vector<double>& t, double f_hz) {
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = std::sin(2.0 * std::numbers::pi * f_hz * t[i]);
  return x;
}

// Peak |x| over the middle half (away from the edges).
double MiddlePeak(const std::vector<double>& x) {
  double peak = 0.0;
  for (std::size_t i = x.size() / 4; i < 3 * x.size() / 4; ++i) peak = std::max(peak, std::abs(x[i]));
  return peak;
}

TEST(Resample, OutputGridCoversTheInputSpan) {
  const auto t = Times(1000.0, 2001, 5.0);  // 5 .. 7 s
  const Resampler r(t, {.rate_hz = 100.0});
  ASSERT_EQ(r.times().size(), 201u);
  EXPECT_DOUBLE_EQ(r.times().front(), 5.0);
  EXPECT_NEAR(r.times().back(), 7.0, 1e-12);
  EXPECT_NEAR(r.input_rate_hz(), 1000.0, 1e-6);
  EXPECT_TRUE(r.filtering());
  EXPECT_EQ(r.factor(), 10);
}

TEST(Resample, InterpolationIsExactOnALinearSignal) {
  // Non-uniform input times, upsampled (no filter) and decimated (with the filter).
  std::vector<double> t;
  for (int i = 0; i <= 3000; ++i) t.push_back(0.001 * i + 0.0003 * std::sin(0.7 * i));
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) x[i] = 3.0 - 2.5 * t[i];
  for (double rate : {2000.0, 123.0, 50.0}) {
    const Resampler r(t, {.rate_hz = rate});
    const auto y = r.Apply(x);
    ASSERT_EQ(y.size(), r.times().size());
    double worst = 0.0;
    for (std::size_t k = 0; k < y.size(); ++k) worst = std::max(worst, std::abs(y[k] - (3.0 - 2.5 * r.times()[k])));
    EXPECT_LT(worst, 1e-9) << "rate " << rate << (r.filtering() ? " (filtered)" : "");
  }
}

TEST(Resample, DcGainIsOne) {
  const auto t = Times(1000.0, 5000);
  const Resampler r(t, {.rate_hz = 100.0});
  double sum = 0.0;
  for (double h : r.taps()) sum += h;
  EXPECT_NEAR(sum, 1.0, 1e-14);
  const auto y = r.Apply(std::vector<double>(t.size(), 4.25));
  for (double v : y) ASSERT_NEAR(v, 4.25, 1e-12);
  // Symmetric taps: zero phase.
  const auto& h = r.taps();
  ASSERT_EQ(h.size() % 2, 1u);
  for (std::size_t i = 0; i < h.size() / 2; ++i) ASSERT_DOUBLE_EQ(h[i], h[h.size() - 1 - i]);
}

TEST(Resample, ToneAboveTheNewNyquistIsAttenuated) {
  const auto t = Times(1000.0, 20000);  // 20 s at 1 kHz -> 100 Hz (Nyquist 50 Hz)
  for (double f : {55.0, 80.0, 130.0, 333.0}) {
    const Resampler r(t, {.rate_hz = 100.0});
    const double peak = MiddlePeak(r.Apply(Tone(t, f)));
    EXPECT_LT(20.0 * std::log10(peak), -75.0) << f << " Hz";
  }
  // Without the filter the same 80 Hz tone aliases to 20 Hz at full amplitude.
  std::vector<double> every10;
  const auto x = Tone(t, 80.0);
  for (std::size_t i = 0; i < x.size(); i += 10) every10.push_back(x[i]);
  EXPECT_GT(MiddlePeak(every10), 0.9);
}

TEST(Resample, ToneInThePassbandPasses) {
  const auto t = Times(1000.0, 20000);
  const Resampler r(t, {.rate_hz = 100.0});
  for (double f : {1.0, 10.0, 30.0, 39.0}) {
    const auto y = r.Apply(Tone(t, f));
    const auto expected = Tone(r.times(), f);
    double worst = 0.0;
    for (std::size_t k = y.size() / 10; k < 9 * y.size() / 10; ++k) worst = std::max(worst, std::abs(y[k] - expected[k]));
    EXPECT_LT(worst, 1e-3) << f << " Hz";  // passband ripple 10^(-80/20) = 1e-4
  }
}

TEST(Resample, NanStaysLocal) {
  const auto t = Times(100.0, 1000);
  std::vector<double> x(t.size(), 1.0);
  x[500] = std::nan("");
  const Resampler up(t, {.rate_hz = 200.0});
  const auto y = up.Apply(x);
  std::size_t nans = 0;
  for (double v : y) nans += std::isnan(v);
  EXPECT_GE(nans, 1u);
  EXPECT_LE(nans, 3u);  // only the samples next to the gap
}

TEST(Resample, RejectsBadInput) {
  EXPECT_THROW(Resampler({0.0, 1.0}, {.rate_hz = 0.0}), std::invalid_argument);
  EXPECT_THROW(Resampler({0.0, 1.0}, {.rate_hz = 10.0, .passband_fraction = 1.2}), std::invalid_argument);
  EXPECT_THROW(Resampler({0.0}, {.rate_hz = 10.0}), std::invalid_argument);
  EXPECT_THROW(Resampler({0.0, 1.0, 1.0}, {.rate_hz = 10.0}), std::invalid_argument);
  const Resampler r({0.0, 1.0, 2.0}, {.rate_hz = 10.0});
  EXPECT_THROW(r.Apply({1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace mubench
