#pragma once
// Resampling of a log's signals onto a uniform time grid (docs/import.md).
//
// Output times are t0 + k / rate_hz for k = 0, 1, ... while they stay within
// the input's span [t0, t_end]. When the output rate is at least the input's
// median rate, every output sample is the linear interpolation between the two
// input samples around it (exact for a linear signal). When it is lower, the
// signal is first interpolated linearly onto a uniform fine grid at M x rate_hz
// (M the smallest integer with M x rate_hz >= the input's median rate), then a
// zero-phase low-pass FIR (a Kaiser-windowed sinc, symmetric, DC gain exactly 1)
// is evaluated at every M-th fine sample. The FIR passes up to
// passband_fraction of the new Nyquist frequency (ripple 10^(-A/20)) and
// attenuates by at least attenuation_db from stopband_fraction of it up, so a
// tone above the new Nyquist does not fold back into the band. At both ends the
// signal is continued by odd reflection about the end sample (2 x0 - x[k]), so
// a linear signal stays exactly linear up to the edges.
//
// NaN (not available) input samples make NaN every output the interpolation or
// the filter reaches them from; nothing else produces NaN.
#include <cstddef>
#include <string>
#include <vector>

namespace mubench {

class Resampler {
 public:
  struct Options {
    double rate_hz = 0.0;               ///< output sample rate (Hz), > 0
    double passband_fraction = 0.8;     ///< passband edge, fraction of the output Nyquist (rate_hz / 2), in (0, stopband)
    double stopband_fraction = 1.0;     ///< stopband edge, fraction of the output Nyquist, in (passband, 2]
    double attenuation_db = 80.0;       ///< stopband attenuation (dB), in [20, 200]
    bool IsValid(std::string* error) const;
  };

  /// `t_in`: strictly increasing input times (s), at least 2.
  /// Throws std::invalid_argument on invalid options or times.
  Resampler(const std::vector<double>& t_in, const Options& options);
  /// The low-pass filter's length for a log at `input_rate_hz` (0 where the
  /// rate is not lowered), before building it; at most kMaxTaps are built.
  static double TapsFor(double input_rate_hz, const Options& options);
  static constexpr double kMaxTaps = 100001;

  /// The output times (s).
  const std::vector<double>& times() const { return t_out_; }
  /// `x` (one value per input time) at the output times.
  std::vector<double> Apply(const std::vector<double>& x) const;

  /// Median input rate (Hz): 1 / the median of the input's time steps.
  double input_rate_hz() const { return input_rate_hz_; }
  /// Whether the low-pass is in use (output rate below the input's).
  bool filtering() const { return factor_ > 0; }
  /// Fine-grid rate over output rate (M); 0 when not filtering.
  int factor() const { return factor_; }
  /// The FIR's taps (odd count, symmetric, summing to 1); empty when not filtering.
  const std::vector<double>& taps() const { return taps_; }

 private:
  /// Linear interpolation of (t_in_, x) at t0 + j / rate for j in [0, n).
  std::vector<double> Interpolate(const std::vector<double>& x, double rate, std::size_t n) const;

  Options options_;
  std::vector<double> t_in_, t_out_, taps_;
  double input_rate_hz_ = 0.0;
  int factor_ = 0;
  std::size_t fine_count_ = 0;
};

}  // namespace mubench
