#include "benchmarks/harness/observer_metrics.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/wheels.h"

namespace mubench {

namespace {

constexpr double kDeg = 180.0 / M_PI;

double Rms(double sum_sq, std::size_t n) { return n ? std::sqrt(sum_sq / static_cast<double>(n)) : kNaN; }

const std::vector<double>* Col(const Dataset& ds, const std::string& name) { return ds.Find(name); }

}  // namespace

ObserverAccuracy ScoreObserver(const Dataset& ds, const std::vector<TireStates>& st, double settle_s) {
  ObserverAccuracy a;
  const std::size_t n = std::min(st.size(), ds.rows());
  const auto& t = ds.Get("t");
  for (std::size_t i = 0; i < n; ++i) a.reinitialisations += st[i].reinitialised;
  std::size_t first = 0;
  while (first < n && t[first] - t[0] < settle_s) ++first;
  a.samples = n > first ? n - first : 0;
  if (a.samples == 0) return a;

  // Utilisation of the most used tire, where the truth has what it needs.
  std::vector<double> use(n, kNaN);
  bool have_use = true;
  for (auto w : kWheelNames)
    for (const char* p : {"true_mu_", "true_fy_", "true_fz_"}) have_use = have_use && ds.Has(p + std::string(w));
  if (have_use)
    for (int w = 0; w < kNumWheels; ++w) {
      const std::string sw(kWheelNames[w]);
      const auto& mu = ds.Get("true_mu_" + sw);
      const auto& fy = ds.Get("true_fy_" + sw);
      const auto& fz = ds.Get("true_fz_" + sw);
      const auto* fx = Col(ds, "true_fx_" + sw);
      for (std::size_t i = 0; i < n; ++i) {
        const double f = std::hypot(fx ? (*fx)[i] : 0.0, fy[i]);
        const double u = f / (mu[i] * fz[i]);
        use[i] = std::isnan(use[i]) ? u : std::max(use[i], u);
      }
    }

  if (const auto* beta = Col(ds, "true_beta")) {
    double s = 0, s_lin = 0, s_non = 0, s_lim = 0;
    for (std::size_t i = first; i < n; ++i) {
      const double e = (st[i].beta - (*beta)[i]) * kDeg;
      s += e * e;
      if (std::isnan(use[i])) continue;
      BetaBand& b = use[i] < 0.5 ? a.linear : use[i] <= 0.9 ? a.nonlinear : a.limit;
      (use[i] < 0.5 ? s_lin : use[i] <= 0.9 ? s_non : s_lim) += e * e;
      ++b.samples;
    }
    a.beta_rmse_deg = Rms(s, a.samples);
    a.linear.rmse_deg = Rms(s_lin, a.linear.samples);
    a.nonlinear.rmse_deg = Rms(s_non, a.nonlinear.samples);
    a.limit.rmse_deg = Rms(s_lim, a.limit.samples);
    // Drift: the mean error over every 10 s stretch (1 s apart).
    const double span = t[n - 1] - t[first];
    const double len = std::min(10.0, span);
    double worst = 0;
    std::size_t lo = first;
    // The starts step 1 s, skipping a gap's empty stretches at once, so the
    // loop is bounded by the samples whatever the time's scale (epoch seconds,
    // nanoseconds, a gap of 1e12 s); where 1 s no longer changes the time
    // (t >= 2^53 s) it stops after one stretch.
    for (double start = t[first]; start + len <= t[n - 1] + 1e-9;) {
      while (lo < n && t[lo] < start) ++lo;
      if (lo < n && t[lo] - start > len + 1.0) {
        // A gap: on to the first whole-second start whose stretch reaches its
        // next sample (the starts skipped held no sample, as before).
        const double jumped = start + std::floor(t[lo] - start - len);
        if (!(jumped > start)) break;
        start = jumped;
        continue;
      }
      double sum = 0;
      std::size_t k = 0;
      for (std::size_t i = lo; i < n && t[i] <= start + len; ++i, ++k) sum += (st[i].beta - (*beta)[i]) * kDeg;
      if (k) worst = std::max(worst, std::abs(sum / static_cast<double>(k)));
      const double next = start + 1.0;
      if (len <= 0 || !(next > start)) break;
      start = next;
    }
    a.beta_max_drift_deg = worst;

    if (const auto* tvx = Col(ds, "true_vx")) {
      std::vector<std::size_t> jumps;
      for (std::size_t i = 1; i < n; ++i)
        if (std::abs((*tvx)[i] - (*tvx)[i - 1]) > 1.0) jumps.push_back(i);
      a.speed_jumps = jumps.size();
      if (!jumps.empty()) a.worst_recovery_s = 0;
      for (std::size_t j = 0; j < jumps.size(); ++j) {
        const std::size_t from = jumps[j], to = j + 1 < jumps.size() ? jumps[j + 1] : n;
        // The last sample outside 0.5 deg before the next jump (or the end).
        std::size_t last_bad = from;
        bool any_bad = false;
        for (std::size_t i = from; i < to; ++i)
          if (std::abs(st[i].beta - (*beta)[i]) * kDeg >= 0.5) {
            last_bad = i;
            any_bad = true;
          }
        const double rec = any_bad ? t[std::min(last_bad + 1, n - 1)] - t[from] : 0.0;
        a.worst_recovery_s = std::max(a.worst_recovery_s, rec);
      }
    }
  }

  bool have_forces = true;
  for (auto w : kWheelNames) have_forces = have_forces && ds.Has("true_fy_" + std::string(w));
  if (have_forces) {
    double worst_axle = 0, worst_split = 0, worst_tire = 0;
    for (bool front : {true, false}) {
      const int l = front ? kFL : kRL, r = front ? kFR : kRR;
      const auto& tl = ds.Get("true_fy_" + std::string(kWheelNames[l]));
      const auto& tr = ds.Get("true_fy_" + std::string(kWheelNames[r]));
      double peak = 0, s = 0;
      for (std::size_t i = first; i < n; ++i) {
        peak = std::max(peak, std::abs(tl[i] + tr[i]));
        const double e = st[i].tires[l].fy_n + st[i].tires[r].fy_n - tl[i] - tr[i];
        s += e * e;
      }
      if (peak > 0) worst_axle = std::max(worst_axle, 100 * Rms(s, a.samples) / peak);
      for (int w : {l, r}) {
        const auto& tw = w == l ? tl : tr;
        double tpeak = 0, se = 0, ss = 0;
        std::size_t ns = 0;
        for (std::size_t i = first; i < n; ++i) {
          tpeak = std::max(tpeak, std::abs(tw[i]));
          const double e = st[i].tires[w].fy_n - tw[i];
          se += e * e;
          const double est_axle = st[i].tires[l].fy_n + st[i].tires[r].fy_n;
          if (std::abs(est_axle) > 1e-3 * std::max(peak, 1.0)) {
            const double share = st[i].tires[w].fy_n / est_axle;
            const double es = share * (tl[i] + tr[i]) - tw[i];
            ss += es * es;
            ++ns;
          }
        }
        if (tpeak > 0) {
          worst_tire = std::max(worst_tire, 100 * Rms(se, a.samples) / tpeak);
          if (ns) worst_split = std::max(worst_split, 100 * Rms(ss, ns) / tpeak);
        }
      }
    }
    a.axle_fy_rmse_pct = worst_axle;
    a.split_rmse_pct = worst_split;
    a.tire_fy_rmse_pct = worst_tire;
  }

  bool have_fz = true;
  for (auto w : kWheelNames) have_fz = have_fz && ds.Has("true_fz_" + std::string(w));
  if (have_fz) {
    double worst = 0;
    for (int w = 0; w < kNumWheels; ++w) {
      const auto& fz = ds.Get("true_fz_" + std::string(kWheelNames[w]));
      double s = 0;
      for (std::size_t i = first; i < n; ++i) s += std::pow(st[i].tires[w].fz_n - fz[i], 2);
      worst = std::max(worst, 100 * Rms(s, a.samples) / ds.meta.vehicle.static_load_n(w));
    }
    a.fz_rmse_pct = worst;
  }

  const auto* tvx = Col(ds, "true_vx");
  const auto* tvy = Col(ds, "true_vy");
  const auto* tr = Col(ds, "true_yaw_rate");
  if (tvx && tvy && tr) {
    std::size_t in = 0, below = 0, above = 0;
    for (std::size_t i = first; i < n; ++i) {
      Eigen::Matrix3d p;
      for (int k = 0; k < 9; ++k) p(k / 3, k % 3) = st[i].cov_body[k];
      if (!p.allFinite()) continue;
      const Eigen::Vector3d e(st[i].vx - (*tvx)[i], st[i].vy - (*tvy)[i], st[i].r - (*tr)[i]);
      Eigen::LDLT<Eigen::Matrix3d> ldlt(p);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
        ++above;
        continue;
      }
      const double nees = e.dot(ldlt.solve(e));
      if (nees < 0.2158) ++below;        // chi-square, 3 dof, 2.5 %
      else if (nees > 9.348) ++above;    // 97.5 %
      else ++in;
    }
    const double tot = static_cast<double>(in + below + above);
    if (tot > 0) {
      a.nees_inside_pct = 100 * in / tot;
      a.nees_below_pct = 100 * below / tot;
      a.nees_above_pct = 100 * above / tot;
    }
  }
  return a;
}

nlohmann::ordered_json ToJson(const ObserverAccuracy& a) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json j;
  j["samples"] = a.samples;
  j["beta_rmse_deg"] = num(a.beta_rmse_deg);
  for (auto [name, b] : {std::pair{"beta_linear", &a.linear}, {"beta_nonlinear", &a.nonlinear}, {"beta_limit", &a.limit}})
    j[name] = {{"samples", b->samples}, {"rmse_deg", num(b->rmse_deg)}};
  j["beta_max_drift_deg"] = num(a.beta_max_drift_deg);
  j["axle_fy_rmse_pct"] = num(a.axle_fy_rmse_pct);
  j["split_rmse_pct"] = num(a.split_rmse_pct);
  j["tire_fy_rmse_pct"] = num(a.tire_fy_rmse_pct);
  j["fz_rmse_pct"] = num(a.fz_rmse_pct);
  j["nees_inside_pct"] = num(a.nees_inside_pct);
  j["nees_below_pct"] = num(a.nees_below_pct);
  j["nees_above_pct"] = num(a.nees_above_pct);
  j["reinitialisations"] = a.reinitialisations;
  j["speed_jumps"] = a.speed_jumps;
  j["worst_recovery_s"] = num(a.worst_recovery_s);
  return j;
}

}  // namespace mubench
