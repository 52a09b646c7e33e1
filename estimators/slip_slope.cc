#include "estimators/slip_slope.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/error.h"
namespace mubench {

namespace {

constexpr std::size_t kSmooth = 10;  // the peak rule averages 21 samples

// rho and d rho / d mu at one slip (s already offset).
void Curve(double s, double k, double mu, double* rho, double* dmu, double* util) {
  const double sg = s >= 0 ? 1.0 : -1.0;
  const double th = k * std::abs(s) / (3.0 * mu);
  if (th >= 1.0) {
    *rho = sg * mu;
    *dmu = sg;
    *util = 1.0;
    return;
  }
  const double q = 1.0 - th, g = 1.0 - q * q * q, gp = 3.0 * q * q;
  *rho = sg * mu * g;
  *dmu = sg * (g - th * gp);
  *util = g;
}

double Number(const std::string& text) {
  double v = NAN;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || text.empty())
    throw InputError(fmt::format("slip_slope: option slope_map: '{}' is not a number", text));
  return v;
}

double Cost(const std::vector<SlipSlopeTerm>& terms, double k, double delta, double mu) {
  double c = 0, rho, d, u;
  for (const auto& t : terms) {
    Curve(t.kappa - delta, k, mu, &rho, &d, &u);
    c += (rho - t.rho) * (rho - t.rho);
  }
  return 0.5 * c;
}

}  // namespace

double SlipCurve(double s, double k, double mu) {
  double rho, d, u;
  Curve(s, k, mu, &rho, &d, &u);
  return rho;
}

void SlipSlopeOptions::Bind(OptionBinder& b) {
  cadence.Bind(b);
  b.Add("rho_linear", &rho_linear, "|Fx / Fz| up to which a sample counts as linear for the slope");
  b.Add("flat_share", &flat_share, "past a peak the force's slope against the slip is below this share of the linear slope");
  b.Add("kappa_past", &kappa_past, "a peak is seen when the slip went at least this far beyond the peak's (and half as far again as it)");
  b.Add("k_init", &k_init, "slip slope to start from where the window's linear samples show none (1 per unit slip)");
  b.Add("kappa_linear", &kappa_linear, "|kappa| up to which a sample counts as linear for the starting slope");
  b.Add("change_ratio", &change_ratio, "the newest step's RMS error over the last fit's that means another road (the window restarts); 0: never");
  b.Add("min_kappa_spread", &min_kappa_spread, "least standard deviation of kappa among the linear samples for a slope (else coasting: unobservable)");
  b.Add("force_sigma_n", &force_sigma_n, "noise of Fx for the model-free bound (N)");
  b.Add("mu_min", &mu_min, "lower end of the range of mu (an answer there is diverged)");
  b.Add("mu_max", &mu_max, "upper end of the range of mu (an answer there is diverged)");
  b.Add("use_curvature", &use_curvature, "below a seen peak, answer from the brush curve's bend (off: on Magic Formula tires it is confidently wrong, docs/estimators.md)");
  b.Add("min_utilisation", &min_utilisation, "the fitted curve must use this share of its grip on some sample for an answer");
  b.Add("max_relative_error", &max_relative_error, "largest relative standard error of mu for an answer");
  b.Add("model_error", &model_error, "share of mu added to each side of the interval for the model's own error");
  b.Add("slope_map", &slope_map, "slope-to-mu map 'k1:mu1,k2:mu2,...' (slopes increasing; tire dependent); empty: none", {});
  b.Add("map_error", &map_error, "added to each side of a mapped answer's interval (the map's own error)");
  b.Add("smooth", &smooth, "the slip slope's regression averages each sample with this many neighbours on either side (the slip's noise would flatten it)");
  b.Add("confirm", &confirm, "a mapped answer only when the window before mapped to a mu inside this window's interval (a window across a road change fits neither road)");
  b.Add("max_slope_error", &max_slope_error, "largest relative standard error of the slip slope for a mapped answer, else a bound");
  claim.Bind(b);
}

std::vector<std::pair<double, double>> SlipSlopeOptions::Map() const {
  std::vector<std::pair<double, double>> out;
  if (slope_map.empty()) return out;
  std::size_t start = 0;
  while (start <= slope_map.size()) {
    const std::size_t comma = std::min(slope_map.find(',', start), slope_map.size());
    const std::string pair = slope_map.substr(start, comma - start);
    const std::size_t colon = pair.find(':');
    if (colon == std::string::npos)
      throw InputError(fmt::format("slip_slope: option slope_map: expected 'slope:mu' pairs separated by commas, found '{}'", pair));
    const double k = Number(pair.substr(0, colon)), mu = Number(pair.substr(colon + 1));
    if (!(k > 0 && k < 1e4 && mu > 0 && mu <= 10))
      throw InputError(fmt::format("slip_slope: option slope_map: '{}' needs a slope in (0, 1e4) and a mu in (0, 10]", pair));
    if (!out.empty() && !(k > out.back().first))
      throw InputError(fmt::format("slip_slope: option slope_map: slopes must increase ('{}')", pair));
    out.emplace_back(k, mu);
    start = comma + 1;
  }
  if (out.size() < 2) throw InputError("slip_slope: option slope_map: needs at least two 'slope:mu' pairs");
  return out;
}

bool SlipSlopeOptions::IsValid(std::string* error) const {
  if (!claim.IsValid(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!cadence.IsValid(error)) return false;
  if (!(rho_linear > 0 && rho_linear < 1)) return fail("rho_linear must be in (0, 1)");
  if (!(flat_share > 0 && flat_share < 1)) return fail("flat_share must be in (0, 1)");
  if (!(kappa_past >= 0 && kappa_past < 1)) return fail("kappa_past must be in [0, 1)");
  if (!(k_init > 0 && k_init < 1e4)) return fail("k_init must be in (0, 1e4)");
  if (!(kappa_linear > 0 && kappa_linear < 1)) return fail("kappa_linear must be in (0, 1)");
  if (!(change_ratio >= 0 && std::isfinite(change_ratio))) return fail("change_ratio must be >= 0");
  if (!(min_kappa_spread > 0 && min_kappa_spread < 0.5)) return fail("min_kappa_spread must be in (0, 0.5)");
  if (!(force_sigma_n >= 0 && std::isfinite(force_sigma_n))) return fail("force_sigma_n must be >= 0");
  if (!(mu_min > 0 && mu_min < mu_max && mu_max <= 10)) return fail("expected 0 < mu_min < mu_max <= 10");
  if (!(min_utilisation >= 0 && min_utilisation <= 1)) return fail("min_utilisation must be in [0, 1]");
  if (!(max_relative_error > 0)) return fail("max_relative_error must be positive");
  if (!(model_error >= 0 && model_error < 1)) return fail("model_error must be in [0, 1)");
  if (!(map_error > 0 && map_error < 10)) return fail("map_error must be in (0, 10)");
  if (!(smooth >= 0 && smooth <= 1000)) return fail("smooth must be in [0, 1000]");
  if (!(max_slope_error > 0 && max_slope_error < 1)) return fail("max_slope_error must be in (0, 1)");
  try {
    (void)Map();
  } catch (const InputError& e) {
    return fail(e.what());
  }
  return true;
}

LinearSlope FitLinearSlope(std::span<const SlipSlopeTerm> terms, const SlipSlopeOptions& o) {
  // Averages over 2 smooth + 1 neighbours: the slip's noise (0.002 from the
  // wheel speeds, against a spread of about 0.003 in the linear range) would
  // flatten a regression on the raw samples by a third (errors in variables:
  // the slope shrinks by var(kappa) / (var(kappa) + var(noise))).
  LinearSlope out;
  const std::size_t n = terms.size(), h = static_cast<std::size_t>(std::max(0, o.smooth));
  std::vector<double> r, k;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= h ? i - h : 0, b = std::min(n - 1, i + h);
    double sr = 0, sk = 0;
    for (std::size_t j = a; j <= b; ++j) sr += terms[j].rho, sk += terms[j].kappa;
    const double w = static_cast<double>(b - a + 1);
    if (std::abs(sr / w) <= o.rho_linear && std::abs(sk / w) <= o.kappa_linear) r.push_back(sr / w), k.push_back(sk / w);
  }
  const double m = static_cast<double>(r.size());
  out.samples = r.size();
  if (r.size() < 10) return out;
  double mk = 0, mr = 0;
  for (std::size_t i = 0; i < r.size(); ++i) mk += k[i], mr += r[i];
  mk /= m, mr /= m;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < r.size(); ++i) sxx += (k[i] - mk) * (k[i] - mk), sxy += (k[i] - mk) * (r[i] - mr);
  // No floor on the spread: the standard error below says whether the
  // slip moved enough against its noise (a ramp's first second on a dry road
  // moves it by 0.002 only).
  // What is left of the slip's noise in the averages still flattens the
  // line; its variance, from the raw slip's second differences (6 sigma^2
  // for white noise; the slip's own second difference is small at these
  // rates), comes off sxx (the method-of-moments correction for errors in
  // variables). A window whose spread is not clearly above that noise has
  // no slope.
  double d2 = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double d = terms[i + 1].kappa - 2.0 * terms[i].kappa + terms[i - 1].kappa;
    d2 += d * d;
  }
  const double noise_var = n > 2 ? d2 / (6.0 * static_cast<double>(n - 2)) / (2.0 * static_cast<double>(h) + 1.0) : 0.0;
  out.spread = std::sqrt(sxx / m);
  if (!(sxx > 2.0 * m * noise_var) || !(sxx > 0)) return out;
  sxx -= m * noise_var;
  out.slope = sxy / sxx;
  out.offset = mk - mr / out.slope;
  // Residuals, their variance and lag-one autocorrelation: averaged
  // neighbours share their noise, a bend that the line misses follows
  // itself; the larger of sqrt(2 smooth + 1) and the AR(1) factor widens the
  // standard error (as trail's).
  double ss = 0, lag = 0, prev = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double e = r[i] - (mr + out.slope * (k[i] - mk));
    ss += e * e;
    if (i > 0) lag += e * prev;
    prev = e;
  }
  const double rho = ss > 0 ? std::clamp(lag / ss, 0.0, 0.999) : 0.0;
  const double inflation = std::max(std::sqrt(2.0 * static_cast<double>(h) + 1.0), std::sqrt((1.0 + rho) / (1.0 - rho)));
  out.sigma = std::sqrt(ss / std::max(1.0, m - 2.0) / sxx) * inflation;
  out.ok = std::isfinite(out.slope) && out.slope > 0 && std::isfinite(out.sigma);
  return out;
}

SlipSlopeFit FitSlipSlope(const std::vector<SlipSlopeTerm>& terms, const SlipSlopeOptions& o) {
  SlipSlopeFit f;
  // 1. Slope and offset from the linear samples: rho = k kappa - k delta.
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& t : terms)
    if (std::abs(t.rho) <= o.rho_linear && std::abs(t.kappa) <= o.kappa_linear) {
      n += 1;
      sx += t.kappa;
      sy += t.rho;
      sxx += t.kappa * t.kappa;
      sxy += t.kappa * t.rho;
    }
  f.linear = static_cast<std::size_t>(n);
  // Excitation: the slip must move beyond its noise over the window, else
  // (coasting, cruising) neither the slope nor the curve is observable.
  double m1 = 0, m2 = 0;
  for (const auto& t : terms) m1 += t.kappa, m2 += t.kappa * t.kappa;
  const double nt = static_cast<double>(terms.size());
  if (!(m2 / nt - (m1 / nt) * (m1 / nt) > o.min_kappa_spread * o.min_kappa_spread)) return f;
  // The starting slope and offset from the linear samples where they show one.
  double k = o.k_init;
  f.offset = 0;
  const double var = n >= 10 ? sxx / n - (sx / n) * (sx / n) : 0;
  if (var > 0.25 * o.min_kappa_spread * o.min_kappa_spread) {
    const double kl = (sxy / n - (sx / n) * (sy / n)) / var;
    if (kl > 0 && std::isfinite(kl)) {
      k = kl;
      f.offset = sx / n - (sy / n) / kl;
    }
  }
  f.slope_ok = true;
  f.slope = k;
  // 2. mu from the curvature, k and delta fixed: a log grid, then golden section.
  const double lo = std::log(o.mu_min), hi = std::log(o.mu_max);
  constexpr int kGrid = 48;
  int best = 0;
  double best_cost = INFINITY;
  for (int i = 0; i <= kGrid; ++i) {
    const double c = Cost(terms, k, f.offset, std::exp(lo + (hi - lo) * i / kGrid));
    if (c < best_cost) best_cost = c, best = i;
  }
  double a = lo + (hi - lo) * std::max(0, best - 1) / kGrid, b = lo + (hi - lo) * std::min(kGrid, best + 1) / kGrid;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double c1 = Cost(terms, k, f.offset, std::exp(x1)), c2 = Cost(terms, k, f.offset, std::exp(x2));
  for (int it = 0; it < 80 && b - a > 1e-10; ++it) {
    if (c1 <= c2) {
      b = x2, x2 = x1, c2 = c1;
      x1 = b - r * (b - a);
      c1 = Cost(terms, k, f.offset, std::exp(x1));
    } else {
      a = x1, x1 = x2, c1 = c2;
      x2 = a + r * (b - a);
      c2 = Cost(terms, k, f.offset, std::exp(x2));
    }
  }
  // 3. Joint Levenberg-Marquardt on (mu, k, delta) from there: the slope of
  // the linear samples is only a start where the curve bends early (ice).
  double p[3] = {std::exp(0.5 * (a + b)), k, f.offset};
  auto normal = [&](const double* q, Eigen::Matrix3d* h, Eigen::Vector3d* g) {
    double c = 0;
    h->setZero();
    g->setZero();
    for (const auto& t : terms) {
      const double sd = t.kappa - q[2], sg = sd >= 0 ? 1.0 : -1.0;
      const double th = q[1] * std::abs(sd) / (3.0 * q[0]);
      Eigen::Vector3d j;
      double rho;
      if (th >= 1.0) {
        rho = sg * q[0];
        j << sg, 0.0, 0.0;
      } else {
        const double qq = 1.0 - th, gg = 1.0 - qq * qq * qq, gp = 3.0 * qq * qq;
        rho = sg * q[0] * gg;
        j << sg * (gg - th * gp), sg * q[0] * gp * th / q[1], -gp * q[1] / 3.0;
      }
      const double r = rho - t.rho;
      c += r * r;
      *h += j * j.transpose();
      *g += j * r;
    }
    return 0.5 * c;
  };
  const double lo3[3] = {o.mu_min, 0.05 * k, -0.2}, hi3[3] = {o.mu_max, 20.0 * k, 0.2};
  Eigen::Matrix3d h;
  Eigen::Vector3d g;
  double cost = normal(p, &h, &g), lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    bool accepted = false;
    double q[3];
    while (lambda < 1e16) {
      Eigen::Matrix3d m = h;
      for (int d = 0; d < 3; ++d) m(d, d) += lambda * h(d, d) + 1e-15 * (1.0 + h(d, d));
      const Eigen::Vector3d step = m.ldlt().solve(-g);
      for (int d = 0; d < 3; ++d) q[d] = std::clamp(p[d] + (std::isfinite(step(d)) ? step(d) : 0.0), lo3[d], hi3[d]);
      Eigen::Matrix3d h2;
      Eigen::Vector3d g2;
      const double c2 = normal(q, &h2, &g2);
      if (c2 <= cost) {
        const double gain = cost - c2;
        std::copy(q, q + 3, p);
        h = h2, g = g2;
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        if (gain <= 1e-14 * cost) it = 1000;  // converged
        cost = c2;
        break;
      }
      lambda *= 10.0;
    }
    if (!accepted) break;
  }
  f.mu = p[0];
  f.slope = p[1];
  f.offset = p[2];
  double ss = 0, rho, d, u;
  for (const auto& t : terms) {
    Curve(t.kappa - f.offset, f.slope, f.mu, &rho, &d, &u);
    ss += (rho - t.rho) * (rho - t.rho);
    f.utilisation = std::max(f.utilisation, u);
  }
  f.cost = 0.5 * ss;
  f.rms = std::sqrt(ss / std::max<double>(1.0, static_cast<double>(terms.size()) - 3.0));
  // Standard error of mu from the parameters the window determines: a window
  // of saturated samples shows mu (the plateau) but not the slope.
  std::vector<int> keep = {0};
  for (int d = 1; d < 3; ++d)
    if (h(d, d) > 1e-10 * (h(0, 0) + 1e-300) * (d == 1 ? f.slope * f.slope : 1e-4)) keep.push_back(d);
  Eigen::MatrixXd hs(keep.size(), keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r)
    for (std::size_t c = 0; c < keep.size(); ++c) hs(r, c) = h(keep[r], keep[c]);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(hs);
  const double v = lu.isInvertible() ? lu.inverse()(0, 0) * f.rms * f.rms : INFINITY;
  f.sigma_mu = v > 0 ? std::sqrt(v) : INFINITY;
  f.mu_ok = std::isfinite(f.mu) && std::isfinite(f.cost);
  return f;
}

void SlipSlopeEstimator::Reset() {
  memory_.Reset();
  win_.Reset();
  previous_ok_ = false;
  previous_mu_ = 0;
  last_ = MuEstimate{};
  last_fit_ = SlipSlopeFit{};
}

MuEstimate SlipSlopeEstimator::Update(const TireSample& s) { return memory_.Apply(s, Claim(s)); }

MuEstimate SlipSlopeEstimator::Claim(const TireSample& s) {
  const bool usable = std::isfinite(s.kappa) && std::abs(s.kappa) <= 1.0 && std::isfinite(s.fx_n) && std::isfinite(s.fz_n) && s.fz_n > 0 &&
                      s.fz_n <= 1e6 && std::abs(s.fx_n) <= 5 * s.fz_n && std::isfinite(s.fy_n) && std::abs(s.fy_n) <= 5 * s.fz_n;
  const SlipSlopeTerm t = usable ? SlipSlopeTerm{s.fx_n / s.fz_n, s.kappa, s.fz_n, std::hypot(s.fx_n, s.fy_n) / s.fz_n} : SlipSlopeTerm{};
  const bool due = win_.Add(usable, t, s.discontinuity, o_.cadence);
  NextEstimate(&last_, due, win_.skipped(), [this] {
    const bool change = RoadChanged();
    MuEstimate e = FitWindow();
    e.road_change = change;
    return e;
  });
  return last_;
}

PeakSeen FindPeak(const std::vector<SlipSlopeTerm>& terms, const SlipSlopeOptions& o, double slope) {
  PeakSeen p;
  if (terms.size() < 2 * kSmooth + 1) return p;
  // The force ratio and slip averaged over 2 kSmooth + 1 samples: the peak of
  // the raw samples would be the curve's peak plus the largest noise draw.
  std::vector<double> fr(terms.size()), ka(terms.size());
  double sf = 0, sk = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    sf += terms[i].f_ratio, sk += std::abs(terms[i].kappa);
    if (i >= 2 * kSmooth + 1) sf -= terms[i - 2 * kSmooth - 1].f_ratio, sk -= std::abs(terms[i - 2 * kSmooth - 1].kappa);
    if (i >= 2 * kSmooth) fr[i - kSmooth] = sf / (2 * kSmooth + 1), ka[i - kSmooth] = sk / (2 * kSmooth + 1);
  }
  std::size_t top = kSmooth;
  for (std::size_t i = kSmooth; i + kSmooth < terms.size(); ++i)
    if (fr[i] > fr[top]) top = i;
  const double rt = fr[top];
  // The largest of many averages still sits some of their noise high (on a
  // plateau, the most): four of their standard deviations.
  p.noise = 4.0 * o.force_sigma_n / terms[top].fz / std::sqrt(2.0 * kSmooth + 1.0);
  // On a plateau (the brush) the largest average is anywhere along it: the
  // peak's slip is where the force first came within that noise of it.
  for (std::size_t i = kSmooth; i < top; ++i)
    if (fr[i] >= rt - p.noise) {
      top = i;
      break;
    }
  const double kt = ka[top];
  // Below the peak: samples with under half its slip and force. Past it: the
  // samples with more slip than the peak's, reaching beyond it by at least
  // max(kappa_past, half its slip), along which the force no longer grows: their
  // least-squares slope of |F| / Fz on |kappa| is under flat_share of the
  // linear slope (wheel dynamics and noise make a rising curve look like a
  // peak otherwise).
  std::size_t below = 0, past = 0;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, far = 0;
  // In time order: the rise before the peak, the slide after it (a wheel
  // coming back from a spin passes the peak the other way, and a window that
  // holds only that may be the road the car has just left).
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const SlipSlopeTerm& t = terms[i];
    const double k = std::abs(t.kappa);
    below += i < top && k < 0.5 * kt && t.f_ratio < 0.5 * rt;
    if (i > top && k >= kt) {
      ++past;
      n += 1, sx += k, sy += t.f_ratio, sxx += k * k, sxy += k * t.f_ratio;
      far = std::max(far, k);
    }
  }
  const double var = n > 1 ? sxx / n - (sx / n) * (sx / n) : 0;
  const double slope_past = var > 0 ? (sxy / n - (sx / n) * (sy / n)) / var : INFINITY;
  const bool flat = slope_past <= o.flat_share * slope && far - kt >= std::max(o.kappa_past, 0.5 * kt);
  past = flat ? past : 0;
  p.seen = rt > p.noise && below >= 10 && past >= 10;
  p.mu = rt;
  return p;
}

bool SlipSlopeEstimator::RoadChanged() {
  // The newest step's samples against the last converged curve: an RMS error
  // above change_ratio times the fit's own (at least the force noise) means
  // another road; the window keeps only those samples.
  const SlipSlopeFit& f = last_fit_;
  if (!(o_.change_ratio > 0) || last_.status != MuStatus::kConverged || !f.mu_ok || win_.empty()) return false;
  const std::size_t first = win_.FirstWithin(o_.cadence.step);
  const std::vector<SlipSlopeTerm>& ring = win_.terms();
  if (ring.size() - first < 10) return false;
  double ss = 0, noise = 0;
  for (std::size_t i = first; i < ring.size(); ++i) {
    const double r = SlipCurve(ring[i].kappa - f.offset, f.slope, f.mu) - ring[i].rho;
    ss += r * r;
    noise += o_.force_sigma_n / ring[i].fz;
  }
  const double n = static_cast<double>(ring.size() - first);
  const double scale = std::max(f.rms, noise / n);
  if (!(std::sqrt(ss / n) > o_.change_ratio * scale)) return false;
  win_.KeepFrom(first);
  return true;
}

MuEstimate SlipSlopeEstimator::FitWindow() {
  MuEstimate e;
  e.fresh = e.solved = true;
  const std::size_t newest = win_.FirstWithin(o_.cadence.step);
  const std::vector<SlipSlopeTerm>& ring = win_.terms();
  e.samples_used = ring.size();
  const SlipSlopeFit f = FitSlipSlope(ring, o_);
  last_fit_ = f;
  // confirm: whether the window before gave a mapped mu; set again only by
  // one that does (any other outcome of this window clears it).
  const bool had_previous = previous_ok_;
  previous_ok_ = false;
  e.final_cost = f.cost;
  // The model-free bound from the newest step only: the window may still
  // hold the grip of a road the car has left.
  double bound = 0;
  for (std::size_t i = newest; i < ring.size(); ++i) bound = std::max(bound, ring[i].f_ratio - 2.0 * o_.force_sigma_n / ring[i].fz);
  auto as_bound = [&]() {
    if (bound > 0) {
      e.status = MuStatus::kLowerBound;
      e.mu_lower = bound;
    } else {
      e.status = MuStatus::kNoData;  // nothing the tire showed bounds mu
    }
    return e;
  };
  // The brush stage needs the slip to move over the window (else coasting:
  // its slope is unobservable); the map's linear slope judges its own
  // excitation by its standard error.
  if (f.slope_ok && !f.mu_ok && map_.empty()) {
    e.status = MuStatus::kDiverged;
    return e;
  }
  if (f.slope_ok && f.mu_ok) {
    // The peak, seen: the window rises through a largest force and goes on to
    // more slip without more force (wheel spin, a locking wheel). Then mu is
    // that largest force ratio, whatever the tire's curve; it is the rule on
    // every tire family, since past the peak a real (Magic Formula) tire's force
    // falls and the brush curve's plateau would read its sliding level as mu.
    const PeakSeen peak = FindPeak(ring, o_, f.slope);
    if (peak.seen) {
      e.status = MuStatus::kConverged;
      e.mu = peak.mu;
      e.mu_lower = std::max(0.0, peak.mu - peak.noise);
      e.mu_upper = peak.mu * (1.0 + o_.model_error) + peak.noise;
      return e;
    }
    const double span = std::log(o_.mu_max / o_.mu_min);
    const bool at_end = std::log(f.mu / o_.mu_min) < 1e-6 * span || std::log(o_.mu_max / f.mu) < 1e-6 * span;
    // The curvature alone, below the peak: the fitted curve must bend (a
    // sliding fit, utilisation 1, is the plateau case, which FindPeak judges).
    if (o_.use_curvature && !at_end && f.utilisation >= o_.min_utilisation && f.utilisation < 1.0 && f.sigma_mu <= o_.max_relative_error * f.mu) {
      e.status = MuStatus::kConverged;
      e.mu = f.mu;
      const double half = kZ90 * f.sigma_mu + o_.model_error * f.mu;
      e.mu_lower = std::max(0.0, f.mu - half);
      e.mu_upper = f.mu + half;
      return e;
    }
  }
  if (!map_.empty()) {
    // The slope-to-mu map, piecewise linear, held at its ends, at the linear
    // range's slope (Gustafsson's slip slope) and at its 90 % interval's ends.
    const LinearSlope ls = FitLinearSlope(ring, o_);
    last_fit_.linear_slope = ls;
    if (!ls.ok || !(ls.sigma <= o_.max_slope_error * ls.slope)) return as_bound();
    // The newest step against the rest of the window: a road change in the
    // linear range (dry to wet moves the slope by a fifth at a slip of 0.003,
    // under the force noise's floor of the change test) shows as two slopes
    // that differ beyond their standard errors; such a window is neither road's.
    if (newest > 0 && newest < ring.size()) {
      const std::span<const SlipSlopeTerm> all(ring);
      const LinearSlope a = FitLinearSlope(all.first(newest), o_), b = FitLinearSlope(all.subspan(newest), o_);
      if (a.ok && b.ok && std::abs(a.slope - b.slope) > kZ90 * std::hypot(a.sigma, b.sigma) + o_.max_slope_error * ls.slope)
        return as_bound();
    }
    const double mu = std::max(MapSlope(ls.slope), bound);  // never below what the tire showed
    const double lower = std::max(0.0, std::min(mu, MapSlope(ls.slope - kZ90 * ls.sigma)) - o_.map_error);
    const double upper = std::max(mu, MapSlope(ls.slope + kZ90 * ls.sigma)) + o_.map_error;
    // Two windows in a row must agree: one that straddles a road change
    // fits a slope between the roads' (a dry-to-wet window read as dry).
    const bool agrees = !o_.confirm || (had_previous && lower <= previous_mu_ && previous_mu_ <= upper);
    previous_ok_ = true;
    previous_mu_ = mu;
    if (!agrees) return as_bound();
    e.status = MuStatus::kConverged;
    e.mu = mu;
    e.mu_lower = lower;
    e.mu_upper = upper;
    return e;
  }
  return as_bound();
}

double SlipSlopeEstimator::MapSlope(double k) const {
  if (k >= map_.back().first) return map_.back().second;
  if (k <= map_.front().first) return map_.front().second;
  for (std::size_t j = 1; j < map_.size(); ++j)
    if (k <= map_[j].first) {
      const double w = (k - map_[j - 1].first) / (map_[j].first - map_[j - 1].first);
      return map_[j - 1].second + w * (map_[j].second - map_[j - 1].second);
    }
  return map_.back().second;
}

std::unique_ptr<MuEstimator> CreateSlipSlope(const OptionMap& options) {
  return std::make_unique<SlipSlopeEstimator>(ParseOptions<SlipSlopeOptions>(options, "slip_slope"));
}

}  // namespace mubench
