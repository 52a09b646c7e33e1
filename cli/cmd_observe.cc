#include <cstdio>
#include <fstream>
#include <iostream>

#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/output.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/sensor_sample.h"
#include "benchmarks/harness/observer_metrics.h"
#include "core/force_source.h"
#include "estimators/observers/observer_registry.h"

namespace mubench::cli {

namespace {

struct ObserveArgs {
  std::string dataset, observer = "ukf", out;
  bool production = false, score = false;
  std::vector<std::string> sets;
};

}  // namespace

Action AddObserve(CLI::App& app) {
  auto a = std::make_shared<ObserveArgs>();
  app.add_option("--dataset", a->dataset, "Dataset stem DIR/NAME")->required();
  app.add_option("--observer", a->observer, "linear_kf, ekf, ukf (or truth, measured)")->capture_default_str();
  app.add_option("--out", a->out, "Output CSV, one row per sample (required unless --score)");
  app.add_flag("--score", a->score, "Print the accuracy against the dataset's true_* columns as JSON on stdout (docs/observers.md)");
  app.add_flag("--production-sensors", a->production, "Ignore roll rate and deflections: ax, ay, yaw_rate, steer, vx/omega only");
  app.add_option("--set", a->sets, "Observer option KEY=VALUE (repeatable; mubench list --json shows them)");
  return [a] {
    OptionMap options;
    for (const auto& s : a->sets) {
      auto [k, v] = SplitKeyValue(s, "--set");
      options[k] = v;
    }
    auto obs = CreateObserver(a->observer, options);
    std::vector<std::string> warnings;
    const Dataset ds = ReadDataset(a->dataset, &warnings);
    CheckObservedRows(ds, a->dataset);
    for (const auto& w : warnings) Warn(w);
    for (const auto& key : ds.meta.vehicle.defaulted_keys)
      Warn(fmt::format("{}: vehicle.{} not given; using the default {}", a->dataset, key, "of core/vehicle_params.h"));
    if (a->out.empty() && !a->score) throw InputError("--out: required (or --score)");
    if (a->out == "-" && a->score) throw InputError("--out -: standard output already carries --score's JSON; give a file");
    std::optional<OutputFile> file;  // checked before the work, not after it
    if (!a->out.empty()) file.emplace(a->out);
    const std::vector<TireStates> states = RunObserver(*obs, ds, a->production);
    std::size_t failures = 0, reinits = 0;
    for (const auto& st : states) {
      failures += !st.ok;
      reinits += st.reinitialised;
    }
    if (a->score) {
      nlohmann::ordered_json j;
      j["dataset"] = ds.meta.name;
      j["observer"] = a->observer;
      j["accuracy"] = ToJson(ScoreObserver(ds, states));
      std::cout << j.dump() << '\n';
    }
    if (failures) Warn(fmt::format("{} steps reported numerical trouble (column ok = 0)", failures));
    if (reinits) Warn(fmt::format("the observer re-initialised {} times (column reinit = 1)", reinits));
    if (a->out.empty()) return 0;
    const auto& t = ds.Get("t");
    std::ostringstream out;
    auto spill = [&] {
      if (out.tellp() > (1 << 20)) {
        file->Write(out.str());
        out.str("");
      }
    };
    out << "t,vx,beta";
    for (const char* p : {"fy_", "fz_", "alpha_", "var_fy_", "var_fz_", "var_alpha_"})
      for (auto w : kWheelNames) out << ',' << p << w;
    out << ",var_beta,ok,reinit\n";
    char buf[64];
    auto num = [&](double v) { return std::string(buf, static_cast<std::size_t>(FormatNumber(v, buf, sizeof buf))); };
    for (std::size_t i = 0; i < states.size(); ++i) {
      const TireStates& st = states[i];
      out << num(t[i]) << ',' << num(st.vx) << ',' << num(st.beta);
      for (int k = 0; k < 6; ++k)
        for (int w = 0; w < kNumWheels; ++w) {
          const TireState& t = st.tires[w];
          const double v[] = {t.fy_n, t.fz_n, t.alpha_rad, t.var_fy, t.var_fz, t.var_alpha};
          out << ',' << num(v[k]);
        }
      out << ',' << num(st.var_beta) << ',' << (st.ok ? 1 : 0) << ',' << (st.reinitialised ? 1 : 0) << '\n';
      spill();
    }
    file->Write(out.str());
    file->Commit();
    return 0;
  };
}

}  // namespace mubench::cli
