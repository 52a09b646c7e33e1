#include <cstdio>
#include <fstream>
#include <iostream>

#include <sstream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/output.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/force_source.h"
#include "core/sensor_sample.h"
#include "estimators/observers/observer_registry.h"
#include "core/wheels.h"
#include "estimators/registry.h"

namespace mubench::cli {

namespace {

struct EstimateArgs {
  std::string dataset, estimator = "lm", forces = "truth", wheel = "fl", out;
  std::vector<std::string> sets, observer_sets;
};

std::string Num(const std::optional<double>& v) {
  if (!v) return "";
  char buf[64];
  const int n = FormatNumber(*v, buf, sizeof buf);
  return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace

Action AddEstimate(CLI::App& app) {
  auto a = std::make_shared<EstimateArgs>();
  app.add_option("--dataset", a->dataset, "Dataset stem DIR/NAME")->required();
  app.add_option("--estimator", a->estimator, "Estimator name (mubench list)")->capture_default_str();
  app.add_option("--forces", a->forces,
                 "Tire forces from an observer: truth (true_* columns), measured (fy_*, fz_*, alpha_*), ekf or ukf (sensors only)")
      ->capture_default_str();
  app.add_option("--wheel", a->wheel, "fl, fr, rl, rr or all")->capture_default_str()->check(CLI::IsMember({"fl", "fr", "rl", "rr", "all"}));
  app.add_option("--out", a->out, "Output CSV (one row per sample and wheel)")->required();
  app.add_option("--set", a->sets, "Estimator option KEY=VALUE (repeatable; mubench list --json shows them)");
  app.add_option("--observer-set", a->observer_sets, "Option KEY=VALUE of the --forces observer (repeatable; e.g. q_mu=0.01)");
  return [a] {
    OptionMap options;
    for (const auto& s : a->sets) {
      auto [k, v] = SplitKeyValue(s, "--set");
      options[k] = v;
    }
    // Validate the estimator and its options before reading the data.
    const EstimatorInfo* info = FindEstimator(a->estimator);
    const bool vehicle = info && !info->create;
    if (vehicle)
      (void)CreateVehicleEstimator(a->estimator, options);
    else
      (void)CreateEstimator(a->estimator, options);
    std::unique_ptr<Observer> observer;
    try {
      OptionMap observer_options;
      for (const auto& s : a->observer_sets) {
        auto [k, v] = SplitKeyValue(s, "--observer-set");
        observer_options[k] = v;
      }
      observer = CreateObserver(a->forces, observer_options);
    } catch (const InputError& e) {
      throw InputError(std::string("--forces: ") + e.what());
    }
    std::vector<std::string> warnings;
    const Dataset ds = ReadDataset(a->dataset, &warnings);
    for (const auto& w : warnings) Warn(w);
    std::vector<int> wheels;
    if (a->wheel == "all")
      wheels = {kFL, kFR, kRL, kRR};
    else
      wheels = {*WheelFromName(a->wheel)};
    OutputFile file(a->out);  // core/output.h: "-", devices, links, atomic replacement
    std::ostringstream out;
    auto spill = [&] {
      if (out.tellp() > (1 << 20)) {
        file.Write(out.str());
        out.str("");
      }
    };
    out << "t,wheel,mu,status,mu_lower,mu_upper,road_state,mu_used,margin,true_mu,iterations,final_cost,mean_force_error_n,"
           "samples_used,samples_skipped,fresh\n";
    // road_state: the class of the estimate; with a bound only, "dry" when the
    // bound alone reaches the dry limit, else empty (the class is not known).
    auto road_state = [](const MuEstimate& e) -> std::string {
      if (e.status == MuStatus::kConverged && e.mu) return std::string(RoadClassOf(*e.mu));
      if (e.mu_lower && *e.mu_lower >= 0.75) return "dry";
      return "";
    };
    auto write = [&](double t, int w, const MuEstimate& e, double tm, std::optional<double> used) {
      std::optional<double> margin;
      if (used && e.mu_lower) margin = *e.mu_lower - *used;
      out << Num(t) << ',' << kWheelNames[w] << ',' << Num(e.mu) << ',' << ToString(e.status) << ',' << Num(e.mu_lower) << ','
          << Num(e.mu_upper) << ',' << road_state(e) << ',' << Num(used) << ',' << Num(margin) << ','
          << (std::isnan(tm) ? "" : Num(tm)) << ',' << e.iterations << ',' << Num(e.final_cost) << ','
          << Num(e.mean_force_error_n) << ',' << e.samples_used << ',' << e.samples_skipped << ',' << (e.fresh ? 1 : 0) << '\n';
      spill();
    };
    // Friction in use: the combined force over the load (empty where unknown).
    auto used_of = [](const TireSample& s) -> std::optional<double> {
      if (!(s.fz_n > 0) || !std::isfinite(s.fy_n)) return std::nullopt;
      return std::hypot(s.fy_n, std::isfinite(s.fx_n) ? s.fx_n : 0.0) / s.fz_n;
    };
    if (vehicle) {
      // Joint state-and-friction filters read the sensors; --forces does not apply.
      auto est = CreateVehicleEstimator(a->estimator, options);
      est->Reset(ds.meta.vehicle);
      std::vector<std::vector<double>> truth;
      for (int w : wheels) truth.push_back(TrueMu(ds, w));
      const auto sensors = SensorSamples(ds);
      for (std::size_t i = 0; i < sensors.size(); ++i) {
        const auto all = est->Update(sensors[i]);
        for (std::size_t k = 0; k < wheels.size(); ++k) write(sensors[i].t, wheels[k], all[wheels[k]], truth[k][i], std::nullopt);
      }
    } else {
    // Every force source is an observer: one code path for truth, hubs and filters.
    if (a->forces == "truth" || a->forces == "measured")
      (void)TireSamplesFromColumns(ds, a->forces == "truth" ? "true_" : "", wheels.front());  // names a missing column
    const std::vector<TireStates> states = RunObserver(*observer, ds);
    std::vector<std::vector<TireSample>> samples;
    std::vector<std::vector<double>> truth;
    std::vector<std::unique_ptr<MuEstimator>> est;
    for (int w : wheels) {
      samples.push_back(TireSamplesFromStates(ds, states, w));
      truth.push_back(TrueMu(ds, w));
      est.push_back(CreateEstimator(a->estimator, options));
    }
    for (std::size_t i = 0; i < ds.rows(); ++i) {
      for (std::size_t k = 0; k < wheels.size(); ++k) {
        write(samples[k][i].t_s, wheels[k], est[k]->Update(samples[k][i]), truth[k][i], used_of(samples[k][i]));
      }
    }
    }
    file.Write(out.str());
    file.Commit();
    return 0;
  };
}

}  // namespace mubench::cli
