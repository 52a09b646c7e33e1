#include "datasets/sign_check.h"

#include <cmath>

#include <fmt/format.h>

#include "core/wheels.h"

namespace mubench {

namespace {

// Counts excited samples and those whose signs contradict `same_sign_expected`.
struct Tally {
  std::size_t excited = 0, contradicting = 0;
  void Add(double a, double b, bool same_sign_expected) {
    ++excited;
    if (((a > 0) == (b > 0)) != same_sign_expected) ++contradicting;
  }
  double share() const { return excited ? static_cast<double>(contradicting) / static_cast<double>(excited) : 0.0; }
};

}  // namespace

std::vector<std::string> CheckSignConventions(const Dataset& ds, const SignCheckOptions& o) {
  std::vector<std::string> out;
  auto report = [&](const Tally& t, const std::string& what) {
    if (t.excited >= o.min_samples && t.share() > o.max_share)
      out.push_back(fmt::format("{} in {:.0f} % of {} excited samples: a sign in the map is probably wrong (flip: true)", what,
                                100.0 * t.share(), t.excited));
  };
  for (auto w : kWheelNames) {
    const auto* fy = ds.Find("fy_" + std::string(w));
    const auto* alpha = ds.Find("alpha_" + std::string(w));
    if (!fy || !alpha) continue;
    double peak = 0.0;
    for (double v : *fy)
      if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    Tally t;
    for (std::size_t i = 0; i < fy->size(); ++i) {
      const double f = (*fy)[i], a = (*alpha)[i];
      if (std::abs(a) > o.alpha_floor_rad && std::abs(f) > o.fy_floor_share * peak) t.Add(f, a, false);
    }
    report(t, fmt::format("fy_{0} and alpha_{0} have the same sign (the format: positive slip angle, negative force)", w));
  }
  const auto* ay = ds.Find("ay");
  const auto* r = ds.Find("yaw_rate");
  const auto* vx = ds.Find("vx");
  const auto* steer = ds.Find("steer");
  if (ay && r && vx) {
    Tally t;
    for (std::size_t i = 0; i < ay->size(); ++i) {
      const double c = (*r)[i] * (*vx)[i];
      if (std::abs((*ay)[i]) > o.accel_floor_mps2 && std::abs(c) > o.accel_floor_mps2) t.Add((*ay)[i], c, true);
    }
    report(t, "ay and yaw_rate x vx have opposite signs (the format: both positive turning left)");
  }
  if (steer && r && vx) {
    Tally t;
    for (std::size_t i = 0; i < steer->size(); ++i)
      if ((*vx)[i] > 2.0 && std::abs((*steer)[i]) > o.steer_floor_rad && std::abs((*r)[i]) > o.yaw_floor_radps)
        t.Add((*steer)[i], (*r)[i], true);
    report(t, "steer and yaw_rate have opposite signs while driving forward (the format: both positive turning left)");
  }
  return out;
}

}  // namespace mubench
