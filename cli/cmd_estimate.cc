#include <algorithm>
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
#include "core/grip_margin.h"
#include "core/sensor_sample.h"
#include "estimators/observers/observer_registry.h"
#include "core/wheels.h"
#include "estimators/filter_mu.h"
#include "estimators/registry.h"

namespace mubench::cli {

namespace {

struct EstimateArgs {
  std::string dataset, estimator = "lm", forces = "truth", wheel = "fl", out;
  std::vector<std::string> sets, observer_sets;
  GripOptions grip;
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
  std::string observers;
  for (const auto& o : Observers()) observers += (observers.empty() ? "" : ", ") + o.name;
  app.add_option("--forces", a->forces,
                 fmt::format("Tire forces from an observer (default truth): {}. truth reads the true_* columns, measured the "
                             "fy_*, fz_*, alpha_* columns, the filters the sensors only (mubench list: every observer)",
                             observers))
      ->capture_default_str();
  app.add_option("--wheel", a->wheel, "fl, fr, rl, rr or all")->capture_default_str()->check(CLI::IsMember({"fl", "fr", "rl", "rr", "all"}));
  app.add_option("--out", a->out, "Output CSV (one row per sample and wheel)")->required();
  app.add_option("--set", a->sets, "Estimator option KEY=VALUE (repeatable; mubench list --json shows them)");
  app.add_option("--observer-set", a->observer_sets, "Option KEY=VALUE of the --forces observer (repeatable; e.g. q_mu=0.01)");
  app.add_option("--warn-share", a->grip.warn_share, "Grip warning when mu_used reaches this share of mu_lower (1)")->capture_default_str();
  app.add_option("--drive-share-front", a->grip.drive_share_front,
                 "Share of traction on the front axle, where Fx comes from ax (1; 1 = front-wheel drive)")->capture_default_str();
  app.add_option("--brake-share-front", a->grip.brake_share_front,
                 "Share of braking on the front axle, where Fx comes from ax (1)")->capture_default_str();
  return [a] {
    {
      std::string err;
      if (!a->grip.IsValid(&err)) {
        std::string flag = err.substr(0, err.find(' '));
        std::replace(flag.begin(), flag.end(), '_', '-');
        throw InputError("--" + flag + ": " + err);
      }
    }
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
    if (a->forces != "truth" && a->forces != "measured") CheckObservedRows(ds, a->dataset);  // an observer's states, or a joint filter's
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
    out << "t,wheel,mu,status,mu_lower,mu_upper,road_state,p_dry,p_wet,p_snow,p_ice,mu_used,margin,warning,road_change,true_mu,"
           "iterations,final_cost,mean_force_error_n,samples_used,samples_skipped,fresh,evidence_from_s,evidence_to_s,claim_check\n";
    // road_state by the class limits (RoadStateOf); mu_used, margin and the
    // warning by core/grip_margin.h; p_* where the estimator has them.
    auto write = [&](double t, int w, const MuEstimate& e, double tm, std::optional<double> used) {
      const GripMargin g = GripMarginOf(e, used, a->grip.warn_share);
      out << Num(t) << ',' << kWheelNames[w] << ',' << Num(e.mu) << ',' << ToString(e.status) << ',' << Num(e.mu_lower) << ','
          << Num(e.mu_upper) << ',' << RoadStateOf(e) << ',';
      for (int c = 0; c < kRoadClasses; ++c)
        out << (e.road_p ? Num((*e.road_p)[static_cast<std::size_t>(c)]) : std::string()) << ',';
      out << Num(g.mu_used) << ',' << Num(g.margin) << ',' << (g.margin ? (g.warning ? "1" : "0") : "") << ','
          << (e.road_change ? 1 : 0) << ',' << (std::isnan(tm) ? "" : Num(tm)) << ',' << e.iterations << ','
          << Num(e.final_cost) << ',' << Num(e.mean_force_error_n) << ',' << e.samples_used << ',' << e.samples_skipped << ','
          << (e.fresh ? 1 : 0) << ',' << Num(e.evidence_from_s) << ',' << Num(e.evidence_to_s) << ',' << ToString(e.claim_check) << '\n';
      spill();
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
      for (int w : wheels) (void)TireSamplesFromColumns(ds, a->forces == "truth" ? "true_" : "", w);  // names a missing column of any wheel asked for
    const std::vector<TireStates> states = RunObserver(*observer, ds);
    std::vector<std::vector<TireSample>> samples;
    std::vector<std::vector<double>> truth, fx;
    std::vector<std::unique_ptr<MuEstimator>> est;
    for (int w : wheels) {
      samples.push_back(TireSamplesFromStates(ds, states, w));
      std::vector<double> source_fx(states.size());
      for (std::size_t i = 0; i < states.size(); ++i) source_fx[i] = states[i].tires[static_cast<std::size_t>(w)].fx_n;
      fx.push_back(GripFx(ds, w, source_fx, a->grip));
      truth.push_back(TrueMu(ds, w));
      est.push_back(CreateEstimator(a->estimator, options));
    }
    for (std::size_t i = 0; i < ds.rows(); ++i) {
      for (std::size_t k = 0; k < wheels.size(); ++k) {
        const TireSample& sk = samples[k][i];
        write(sk.t_s, wheels[k], est[k]->Update(sk), truth[k][i], MuUsed(sk.fy_n, fx[k][i], sk.fz_n));
      }
    }
    }
    file.Write(out.str());
    file.Commit();
    return 0;
  };
}

}  // namespace mubench::cli
