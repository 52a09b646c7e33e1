#include "core/dataset_summary.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/dataset_io.h"
#include "core/quantile.h"
#include "core/text_escape.h"

namespace mubench {

namespace {

std::vector<std::string> OptionalGroups(const Dataset& ds, bool present) {
  std::vector<std::string> out;
  auto all = [&](const char* prefix) {
    for (auto w : kWheelNames)
      if (!ds.Has(std::string(prefix) + std::string(w))) return false;
    return true;
  };
  const std::vector<std::pair<std::string, bool>> groups = {
      {"vx", ds.Has("vx")},
      {"omega_*", all("omega_")},
      {"roll_rate", ds.Has("roll_rate")},
      {"defl_*", all("defl_")},
      {"steer_torque", ds.Has("steer_torque")},
      {"fy_*", all("fy_")},
      {"fz_*", all("fz_")},
      {"alpha_*", all("alpha_")},
      {"fx_*", all("fx_")},
      {"mz_*", all("mz_")},
      {"kappa_*", all("kappa_")},
      {"true_mu_*", all("true_mu_")},
      {"true_fx_*", all("true_fx_")},
      {"true_fy_*", all("true_fy_")},
      {"true_fz_*", all("true_fz_")},
      {"true_alpha_*", all("true_alpha_")},
      {"true_mz_*", all("true_mz_")},
      {"true_kappa_*", all("true_kappa_")},
      {"true_vx", ds.Has("true_vx")},
      {"true_vy", ds.Has("true_vy")},
      {"true_beta", ds.Has("true_beta")},
      {"true_roll", ds.Has("true_roll")},
      {"true_yaw_rate", ds.Has("true_yaw_rate")},
  };
  for (const auto& [name, has] : groups)
    if (has == present) out.push_back(name);
  return out;
}

}  // namespace

DatasetSummary Summarize(const Dataset& ds) {
  DatasetSummary s;
  s.name = ds.meta.name;
  s.rows = ds.rows();
  const auto& t = ds.Get("t");
  if (!t.empty()) s.duration_s = t.back() - t.front();
  if (t.size() > 1) {
    std::vector<double> dts(t.size() - 1);
    for (std::size_t i = 1; i < t.size(); ++i) dts[i - 1] = t[i] - t[i - 1];
    s.sample_rate_hz = 1.0 / QuantileInPlace(dts, 0.5);
  }
  s.optional_present = OptionalGroups(ds, true);
  s.optional_absent = OptionalGroups(ds, false);
  for (const auto& n : ds.names())
    if (!IsKnownColumn(n)) s.unknown_columns.push_back(n);

  // Forces for the utilisation: truth first, then the measured hub forces.
  const char* fy_prefix = nullptr;
  const char* fz_prefix = nullptr;
  auto has_all = [&](const char* prefix) {
    for (auto w : kWheelNames)
      if (!ds.Has(std::string(prefix) + std::string(w))) return false;
    return true;
  };
  if (has_all("true_fy_") && has_all("true_fz_")) {
    fy_prefix = "true_fy_", fz_prefix = "true_fz_";
  } else if (has_all("fy_") && has_all("fz_")) {
    fy_prefix = "fy_", fz_prefix = "fz_";
  }
  const bool mu_columns = has_all("true_mu_");
  s.force_source = fy_prefix ? fmt::format("{}* / ({} * {}*)", fy_prefix, mu_columns ? "true_mu_*" : "segment mu", fz_prefix) : "none";

  std::vector<Segment> segs = ds.meta.segments;
  if (segs.empty() && !t.empty()) segs.push_back({t.front(), t.back(), "(whole dataset)", kNaN});
  const auto& ay = ds.Get("ay");
  for (double v : ay)
    if (std::isfinite(v)) s.peak_abs_ay_mps2 = std::max(s.peak_abs_ay_mps2, std::abs(v));
  for (const auto& seg : segs) {
    SegmentSummary ss;
    ss.segment = seg;
    const auto first = std::lower_bound(t.begin(), t.end(), seg.start_s - 1e-9) - t.begin();
    const auto last = std::upper_bound(t.begin(), t.end(), seg.end_s + 1e-9) - t.begin();
    ss.samples = last > first ? static_cast<std::size_t>(last - first) : 0;
    for (auto i = first; i < last; ++i)
      if (std::isfinite(ay[i])) ss.peak_abs_ay_mps2 = std::max(ss.peak_abs_ay_mps2, std::abs(ay[i]));
    for (int w = 0; w < kNumWheels && fy_prefix; ++w) {
      const std::string sw(kWheelNames[w]);
      const auto& fy = ds.Get(fy_prefix + sw);
      const auto& fz = ds.Get(fz_prefix + sw);
      const std::vector<double>* mu = mu_columns ? &ds.Get("true_mu_" + sw) : nullptr;
      if (!mu && std::isnan(seg.mu)) continue;
      std::size_t counted = 0, above = 0;
      double peak = 0.0;
      for (auto i = first; i < last; ++i) {
        const double m = mu ? (*mu)[i] : seg.mu;
        if (!std::isfinite(fy[i]) || !std::isfinite(fz[i]) || !(fz[i] > 0) || !(m > 0)) continue;
        const double u = std::abs(fy[i]) / (m * fz[i]);
        peak = std::max(peak, u);
        above += u > 0.5;
        ++counted;
      }
      if (counted == 0) continue;
      ss.tires[w] = {peak, static_cast<double>(above) / static_cast<double>(counted), true};
    }
    s.segments.push_back(ss);
  }
  return s;
}

std::string SummaryToText(const DatasetSummary& s) {
  std::string out;
  // Text from the file (its name, column names, roads) goes to a terminal:
  // control characters as \xHH (core/text_escape.h).
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (const auto& x : v) r += (r.empty() ? "" : ", ") + TerminalText(x);
    return r.empty() ? std::string("-") : r;
  };
  out += fmt::format("dataset   {}\n", TerminalText(s.name));
  out += fmt::format("samples   {}  duration {:.3f} s  rate {:.1f} Hz\n", s.rows, s.duration_s, s.sample_rate_hz);
  out += fmt::format("peak |ay| {:.2f} m/s^2\n", s.peak_abs_ay_mps2);
  out += fmt::format("optional  present: {}\n          absent:  {}\n", join(s.optional_present), join(s.optional_absent));
  if (!s.unknown_columns.empty()) out += fmt::format("unknown   {}\n", join(s.unknown_columns));
  out += fmt::format("utilisation u = {}   (mu observable only where u > 0.5)\n", s.force_source);
  out += fmt::format("{:<10} {:>8} {:>8} {:>6} {:>8} {:>9}", "segment", "start_s", "end_s", "mu", "samples", "peak|ay|");
  for (auto w : kWheelNames) out += fmt::format("  {:>5} {:>6}", fmt::format("u_{}", w), ">0.5");
  out += "\n";
  for (const auto& seg : s.segments) {
    out += fmt::format("{:<10} {:>8.3f} {:>8.3f} {:>6} {:>8} {:>9.2f}", TerminalText(seg.segment.road), seg.segment.start_s, seg.segment.end_s,
                       std::isnan(seg.segment.mu) ? std::string("-") : fmt::format("{:.3g}", seg.segment.mu), seg.samples,
                       seg.peak_abs_ay_mps2);
    for (const auto& tu : seg.tires) {
      if (tu.known)
        out += fmt::format("  {:>5.2f} {:>5.1f}%", tu.peak, 100.0 * tu.share_above_half);
      else
        out += fmt::format("  {:>5} {:>6}", "-", "-");
    }
    out += "\n";
  }
  return out;
}

nlohmann::ordered_json SummaryToJson(const DatasetSummary& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  j["samples"] = s.rows;
  j["duration_s"] = s.duration_s;
  j["sample_rate_hz"] = s.sample_rate_hz;
  j["peak_abs_ay_mps2"] = s.peak_abs_ay_mps2;
  j["optional_present"] = s.optional_present;
  j["optional_absent"] = s.optional_absent;
  j["unknown_columns"] = s.unknown_columns;
  j["utilisation_from"] = s.force_source;
  auto segs = nlohmann::ordered_json::array();
  for (const auto& seg : s.segments) {
    nlohmann::ordered_json o;
    o["road"] = seg.segment.road;
    o["start_s"] = seg.segment.start_s;
    o["end_s"] = seg.segment.end_s;
    o["mu"] = std::isnan(seg.segment.mu) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(seg.segment.mu);
    o["samples"] = seg.samples;
    o["peak_abs_ay_mps2"] = seg.peak_abs_ay_mps2;
    nlohmann::ordered_json tires = nlohmann::ordered_json::object();
    for (int w = 0; w < kNumWheels; ++w) {
      const auto& tu = seg.tires[w];
      tires[std::string(kWheelNames[w])] =
          tu.known ? nlohmann::ordered_json{{"peak_utilisation", tu.peak}, {"share_above_half", tu.share_above_half}}
                   : nlohmann::ordered_json(nullptr);
    }
    o["tires"] = tires;
    segs.push_back(o);
  }
  j["segments"] = segs;
  return j;
}

}  // namespace mubench
