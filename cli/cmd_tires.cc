// mubench tires: the tire truths side by side - a table of each preset's peak
// slip, fall-off and load dependence, and SVG plots of Fy/Fz against the slip
// angle at the nominal load and at twice it (docs/tires.md).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/output.h"
#include "core/text_escape.h"
#include "core/tire_presets.h"
#include "datasets/simulator.h"

namespace mubench::cli {

namespace {

constexpr double kMu = 1.0;         // the plots' road: Fy/Fz reads as utilisation of mu 1
constexpr double kMaxDeg = 15.0;    // plotted slip-angle range
constexpr double kDeg = std::numbers::pi / 180.0;

struct Choice {
  std::string name, model, description, params;
};

std::vector<Choice> Choices() {
  std::vector<Choice> out;
  for (const auto& p : TirePresets()) {
    std::string text;
    for (const auto& [k, v] : p.params) text += (text.empty() ? "" : ", ") + fmt::format("{} {}", k, v);
    out.push_back({p.name, p.model, p.description, text});
  }
  // The families no preset stands for with its defaults.
  for (const auto& [n, d] : TireModelNames())
    if (n == "dugoff" || n == "brush") out.push_back({n, n, d, "defaults"});
  return out;
}

// The truth as the simulator builds it for a tire of the default parameters
// (C_alpha 60 kN/rad at Fz0 4 kN): stiffness load dependent for the Magic
// Formula and TMeasy only.
std::unique_ptr<TireModel> Build(const Choice& c) {
  SimulationConfig cfg;
  (void)ApplyTireChoice(c.name, &cfg.tire_model, &cfg.tire, "tires");
  TireParams p = cfg.tire;
  if (cfg.tire_model != "magic_formula" && cfg.tire_model != "tmeasy") p.load_sensitivity_p = 0.0;
  return CreateTireModel(cfg.tire_model, p);
}

double Fy(const TireModel& t, double fz, double alpha_rad) { return -t.Forces(fz, 0.0, alpha_rad, kMu).fy_n / fz; }

struct Stats {
  double peak_deg[2], peak[2], at15, sliding;
};

Stats Characterise(const TireModel& t) {
  const double fz0 = TireParams{}.nominal_load_n;
  Stats s{};
  for (int k = 0; k < 2; ++k) {
    const double fz = fz0 * (k + 1);
    double best = -1, best_a = 0;
    for (int i = 1; i <= 90000; ++i) {  // 0.001 deg steps to 90 deg
      const double a = i * 0.001 * kDeg;
      const double f = Fy(t, fz, a);
      if (f > best) best = f, best_a = a;
    }
    s.peak_deg[k] = best_a / kDeg;
    s.peak[k] = best;
  }
  s.at15 = Fy(t, fz0, kMaxDeg * kDeg) / s.peak[0];
  s.sliding = Fy(t, fz0, 89.9 * kDeg) / s.peak[0];
  return s;
}

// Fy/Fz against the slip angle, one path per (tire, load).
struct Series {
  std::string label, color;
  const TireModel* tire;
  double fz;
  bool dashed;
};

std::string Plot(const std::string& title, const std::vector<Series>& series) {
  const double W = 640, H = 400, L = 55, R = 200, T = 34, B = 45, ymax = 1.1;
  auto X = [&](double deg) { return L + (W - L - R) * deg / kMaxDeg; };
  auto Y = [&](double f) { return T + (H - T - B) * (1 - std::clamp(f, 0.0, ymax) / ymax); };
  std::string s = fmt::format("<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif' font-size='12'>\n", W, H);
  s += fmt::format("<rect width='{}' height='{}' fill='white'/>\n", W, H);
  s += fmt::format("<text x='{}' y='20'>{}</text>\n", L, Xml(title));
  s += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='none' stroke='#888'/>\n", L, T, W - L - R, H - T - B);
  for (double f = 0; f <= ymax + 1e-9; f += 0.2)
    s += fmt::format("<line x1='{}' x2='{}' y1='{:.1f}' y2='{:.1f}' stroke='#eee'/><text x='{}' y='{:.1f}' text-anchor='end'>{:.1f}</text>\n", L,
                     W - R, Y(f), Y(f), L - 5, Y(f) + 4, f);
  for (int d = 0; d <= 15; d += 3)
    s += fmt::format("<text x='{:.1f}' y='{}' text-anchor='middle'>{}</text>\n", X(d), H - B + 16, d);
  s += fmt::format("<text x='{}' y='{}' text-anchor='middle'>slip angle (deg)</text>\n", L + (W - L - R) / 2, H - 8);
  s += fmt::format("<text x='14' y='{}' transform='rotate(-90 14 {})' text-anchor='middle'>Fy / Fz (mu 1)</text>\n", T + (H - T - B) / 2,
                   T + (H - T - B) / 2);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& c = series[k];
    std::string d;
    for (int i = 0; i <= 300; ++i) {
      const double deg = kMaxDeg * i / 300.0;
      d += fmt::format("{}{:.1f},{:.1f} ", i ? "L" : "M", X(deg), Y(Fy(*c.tire, c.fz, deg * kDeg)));
    }
    s += fmt::format("<path d='{}' fill='none' stroke='{}' stroke-width='1.6'{}/>\n", d, c.color, c.dashed ? " stroke-dasharray='6 4'" : "");
    const double ly = T + 12 + 16 * k;
    s += fmt::format("<line x1='{}' x2='{}' y1='{}' y2='{}' stroke='{}' stroke-width='1.6'{}/><text x='{}' y='{}'>{}</text>\n", W - R + 8,
                     W - R + 30, ly - 4, ly - 4, c.color, c.dashed ? " stroke-dasharray='6 4'" : "", W - R + 36, ly, Xml(c.label));
  }
  s += "</svg>\n";
  return s;
}

}  // namespace

Action AddTires(CLI::App& app) {
  auto svg = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  app.add_option("--svg", *svg, "Also write DIR/tire-NAME.svg per preset and DIR/tires.svg (all presets at nominal load)");
  app.add_flag("--json", *json, "Print the table as JSON");
  return [svg, json] {
    const double fz0 = TireParams{}.nominal_load_n;
    const std::vector<Choice> choices = Choices();
    std::vector<std::unique_ptr<TireModel>> tires;
    for (const auto& c : choices) tires.push_back(Build(c));
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    std::cout << fmt::format(
        "Fy/Fz against slip angle, pure lateral slip, mu 1, C_alpha 60 kN/rad at Fz0 = 4 kN (the simulator's default tire)\n"
        "| tire | family | peak slip (deg) at Fz0 / 2 Fz0 | peak Fy/Fz at Fz0 / 2 Fz0 | Fy(15 deg)/peak | sliding/peak (89.9 deg) |\n"
        "|---|---|---|---|---|---|\n");
    for (std::size_t i = 0; i < choices.size(); ++i) {
      const Stats s = Characterise(*tires[i]);
      const auto& c = choices[i];
      std::cout << fmt::format("| `{}` | {} | {:.1f} / {:.1f} | {:.3f} / {:.3f} | {:.3f} | {:.3f} |\n", c.name, c.model, s.peak_deg[0],
                               s.peak_deg[1], s.peak[0], s.peak[1], s.at15, s.sliding);
      rows.push_back({{"name", c.name}, {"model", c.model}, {"params", c.params}, {"peak_slip_deg", {s.peak_deg[0], s.peak_deg[1]}},
                      {"peak_fy_over_fz", {s.peak[0], s.peak[1]}}, {"fy_15deg_over_peak", s.at15}, {"sliding_over_peak", s.sliding}});
    }
    if (*json) std::cout << rows.dump(2) << "\n";
    if (!svg->empty()) {
      static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
      std::vector<Series> all;
      for (std::size_t i = 0; i < choices.size(); ++i) {
        const std::string title = fmt::format("{} ({}): Fy/Fz vs slip angle", choices[i].name, choices[i].model);
        WriteOutputFile(*svg + "/tire-" + SafeFileName(choices[i].name) + ".svg",
                        Plot(title, {{"Fz0 = 4 kN", "#1f77b4", tires[i].get(), fz0, false},
                                     {"2 Fz0 = 8 kN", "#d62728", tires[i].get(), 2 * fz0, true}}));
        all.push_back({choices[i].name, colors[i % 8], tires[i].get(), fz0, i >= 8});
      }
      WriteOutputFile(*svg + "/tires.svg", Plot("every tire at Fz0 = 4 kN: Fy/Fz vs slip angle", all));
      std::cerr << fmt::format("wrote {} plots into {}\n", choices.size() + 1, *svg);
    }
    return 0;
  };
}

}  // namespace mubench::cli
