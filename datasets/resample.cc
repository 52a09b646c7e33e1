#include "datasets/resample.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace mubench {

namespace {

// Modified Bessel function of the first kind, order 0 (power series; converges
// fast for the Kaiser window's arguments, beta <= 20).
double BesselI0(double x) {
  double sum = 1.0, term = 1.0;
  const double q = x * x / 4.0;
  for (int k = 1; k < 500; ++k) {
    term *= q / (static_cast<double>(k) * static_cast<double>(k));
    sum += term;
    if (term < sum * 1e-17) break;
  }
  return sum;
}

// Kaiser's beta for a stopband attenuation `a_db` (Kaiser 1974, Oppenheim & Schafer eq. 7.62).
double KaiserBeta(double a_db) {
  if (a_db > 50.0) return 0.1102 * (a_db - 8.7);
  if (a_db >= 21.0) return 0.5842 * std::pow(a_db - 21.0, 0.4) + 0.07886 * (a_db - 21.0);
  return 0.0;
}

// Counts of grid points t0 + k / rate within [t0, t0 + span]: floor(span x rate) + 1,
// with a little slack so that a span that is a whole number of steps keeps its end.
std::size_t GridCount(double span_s, double rate_hz) {
  return static_cast<std::size_t>(std::floor(span_s * rate_hz + 1e-7)) + 1;
}

}  // namespace

bool Resampler::Options::IsValid(std::string* error) const {
  auto fail = [&](std::string msg) {
    if (error) *error = std::move(msg);
    return false;
  };
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return fail(fmt::format("rate_hz: expected a positive rate (Hz), found {}", rate_hz));
  if (!(passband_fraction > 0.0) || !(passband_fraction < stopband_fraction))
    return fail(fmt::format("passband_fraction: expected a fraction in (0, stopband_fraction = {}), found {}", stopband_fraction,
                            passband_fraction));
  if (!(stopband_fraction <= 2.0)) return fail(fmt::format("stopband_fraction: expected at most 2, found {}", stopband_fraction));
  if (!(attenuation_db >= 20.0 && attenuation_db <= 200.0))
    return fail(fmt::format("attenuation_db: expected a number in [20, 200], found {}", attenuation_db));
  return true;
}

double Resampler::TapsFor(double input_rate_hz, const Options& options) {
  const double rate = options.rate_hz;
  if (!(rate < input_rate_hz * (1.0 - 1e-9))) return 0.0;  // no decimation, no filter
  const double fine = rate * std::ceil(input_rate_hz / rate - 1e-9);
  const double dw = 2.0 * std::numbers::pi * (options.stopband_fraction - options.passband_fraction) * (rate / 2.0) / fine;
  return std::ceil((options.attenuation_db - 7.95) / (2.285 * dw)) + 2;
}

Resampler::Resampler(const std::vector<double>& t_in, const Options& options) : options_(options), t_in_(t_in) {
  std::string err;
  if (!options.IsValid(&err)) throw std::invalid_argument("Resampler: " + err);
  if (t_in.size() < 2) throw std::invalid_argument("Resampler: at least 2 input samples are needed");
  std::vector<double> dt(t_in.size() - 1);
  for (std::size_t i = 0; i + 1 < t_in.size(); ++i) {
    dt[i] = t_in[i + 1] - t_in[i];
    if (!(dt[i] > 0.0)) throw std::invalid_argument(fmt::format("Resampler: times not strictly increasing at sample {}", i + 1));
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  input_rate_hz_ = 1.0 / dt[dt.size() / 2];

  const double rate = options.rate_hz;
  const double t0 = t_in.front(), span = t_in.back() - t_in.front();
  const std::size_t k_count = GridCount(span, rate);
  t_out_.resize(k_count);
  for (std::size_t k = 0; k < k_count; ++k) t_out_[k] = t0 + static_cast<double>(k) / rate;

  if (rate >= input_rate_hz_ * (1.0 - 1e-9)) return;  // no decimation: linear interpolation alone
  factor_ = static_cast<int>(std::ceil(input_rate_hz_ / rate - 1e-9));
  const double fine = rate * factor_;
  fine_count_ = GridCount(span, fine);
  // Kaiser-windowed sinc at the fine rate (normalised frequencies: cycles per fine sample).
  const double nyquist_out = rate / 2.0;
  const double fp = options.passband_fraction * nyquist_out / fine;
  const double fs = options.stopband_fraction * nyquist_out / fine;
  const double fc = 0.5 * (fp + fs);
  const double dw = 2.0 * std::numbers::pi * (fs - fp);
  const double a = options.attenuation_db;
  if (TapsFor(input_rate_hz_, options) > kMaxTaps) throw std::invalid_argument("Resampler: the low-pass needs more than kMaxTaps taps");
  std::size_t n = static_cast<std::size_t>(std::ceil((a - 7.95) / (2.285 * dw))) + 1;
  if (n % 2 == 0) ++n;
  const double beta = KaiserBeta(a);
  const double half = static_cast<double>(n - 1) / 2.0;
  taps_.resize(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = static_cast<double>(i) - half;
    const double x = 2.0 * fc * m;
    const double sinc = m == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
    const double r = m / half;
    const double w = BesselI0(beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / BesselI0(beta);
    taps_[i] = 2.0 * fc * sinc * w;
    sum += taps_[i];
  }
  for (double& h : taps_) h /= sum;  // DC gain exactly 1 (to rounding)
}

std::vector<double> Resampler::Interpolate(const std::vector<double>& x, double rate, std::size_t n) const {
  std::vector<double> out(n);
  const double t0 = t_in_.front();
  const std::size_t last = t_in_.size() - 1;
  std::size_t i = 0;  // t_in_[i] <= t < t_in_[i + 1]
  for (std::size_t j = 0; j < n; ++j) {
    const double t = t0 + static_cast<double>(j) / rate;
    while (i + 1 < last && t_in_[i + 1] <= t) ++i;
    if (t >= t_in_[last]) {
      out[j] = x[last];
      continue;
    }
    const double u = (t - t_in_[i]) / (t_in_[i + 1] - t_in_[i]);
    // Exactly the sample where the grid meets it (u == 0), NaN neighbours included.
    out[j] = u <= 0.0 ? x[i] : x[i] + u * (x[i + 1] - x[i]);
  }
  return out;
}

std::vector<double> Resampler::Apply(const std::vector<double>& x) const {
  if (x.size() != t_in_.size())
    throw std::invalid_argument(fmt::format("Resampler::Apply: {} values for {} times", x.size(), t_in_.size()));
  if (!filtering()) return Interpolate(x, options_.rate_hz, t_out_.size());
  const std::vector<double> f = Interpolate(x, options_.rate_hz * factor_, fine_count_);
  const auto count = static_cast<std::ptrdiff_t>(f.size());
  const auto h = static_cast<std::ptrdiff_t>(taps_.size() / 2);
  // Odd reflection about the end samples; beyond one reflection the end value's mirror is held.
  auto at = [&](std::ptrdiff_t j) {
    if (j < 0) return 2.0 * f[0] - f[static_cast<std::size_t>(std::min(-j, count - 1))];
    if (j >= count) return 2.0 * f[count - 1] - f[static_cast<std::size_t>(std::max(2 * (count - 1) - j, std::ptrdiff_t{0}))];
    return f[static_cast<std::size_t>(j)];
  };
  std::vector<double> out(t_out_.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto c = static_cast<std::ptrdiff_t>(k) * factor_;
    double y = 0.0;
    if (c - h >= 0 && c + h < count) {
      const double* p = f.data() + (c - h);
      for (std::size_t i = 0; i < taps_.size(); ++i) y += taps_[i] * p[i];
    } else {
      for (std::ptrdiff_t i = -h; i <= h; ++i) y += taps_[static_cast<std::size_t>(i + h)] * at(c + i);
    }
    out[k] = y;
  }
  return out;
}

}  // namespace mubench
