// mubench import: a CSV log -> a dataset through a column map (docs/import.md).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "datasets/import_map.h"
#include "datasets/log_import.h"

namespace mubench::cli {

namespace {

struct ImportArgs {
  std::string map, log, out, vehicle, show_map;
  double rate = 0.0;
  std::vector<std::string> sets, vehicle_sets;
  bool list_maps = false;
};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

Action AddImport(CLI::App& app) {
  auto a = std::make_shared<ImportArgs>();
  const std::string shipped = JoinNames(ShippedMapNames());
  app.add_option("log", a->log, "The CSV log to import, or a signal folder (one NAME.txt per signal, one value per line; docs/import.md)");
  app.add_option("--map", a->map,
                 fmt::format("Column map: a FILE.yaml, or the name of a shipped map ({}); docs/import.md", shipped));
  app.add_option("--out", a->out, "Output stem DIR/NAME: writes DIR/NAME.csv and DIR/NAME.json");
  auto* rate = app.add_option("--rate", a->rate,
                              "Output sample rate (Hz): resample (linear interpolation, and a zero-phase low-pass below the log's "
                              "rate); replaces the map's resample.rate_hz (default: the map's, else the log's own times)");
  app.add_option("--vehicle", a->vehicle,
                 "Vehicle preset (midsize, compact_fwd, midsize_rwd, suv) under the map's vehicle keys; replaces the map's "
                 "vehicle_preset");
  app.add_option("--vehicle-set", a->vehicle_sets, "Vehicle KEY=VALUE over the map's (dataset-format.md's keys; repeatable)");
  app.add_option("--set", a->sets, "Map constant NAME=VALUE (e.g. steering_ratio=15.5; repeatable)");
  app.add_option("--show-map", a->show_map, "Print a map's text (e.g. a shipped one, to copy and adapt) and exit");
  app.add_flag("--list-maps", a->list_maps, "List the shipped maps and exit");
  return [a, rate, shipped] {
    if (a->list_maps) {
      for (const auto& n : ShippedMapNames()) {
        const ImportMap m = ParseImportMap(FindShippedMap(n), fmt::format("maps/{}.yaml", n));
        std::cout << fmt::format("{:<12} {}\n", n, m.description);
      }
      return 0;
    }
    if (!a->show_map.empty()) {
      std::string path;
      std::cout << LoadImportMapText(a->show_map, &path);
      return 0;
    }
    if (a->map.empty()) throw InputError(fmt::format("--map is required (a FILE.yaml or a shipped map: {})", shipped));
    if (a->log.empty()) throw InputError("the CSV log to import is required: mubench import --map MAP LOG.csv --out DIR/NAME");
    if (a->out.empty()) throw InputError("--out is required: the output stem DIR/NAME");
    if (a->out == "-") throw InputError("--out -: a dataset is two files (NAME.csv and NAME.json); give a stem DIR/NAME");
    std::vector<std::pair<std::string, double>> constants;
    for (const auto& s : a->sets) {
      auto [k, v] = SplitKeyValue(s, "--set");
      constants.emplace_back(k, ParseNumber(v, "--set " + k));
    }
    std::string map_path;
    const std::string text = LoadImportMapText(a->map, &map_path);
    const ImportMap map = ParseImportMap(text, map_path, constants, "--set");
    ImportOptions opt;
    if (!rate->empty()) {
      if (!(a->rate > 0.0)) throw InputError(fmt::format("--rate: expected a positive rate (Hz), found {}", a->rate));
      opt.rate_hz = a->rate;
    }
    opt.vehicle_preset = a->vehicle;
    for (const auto& s : a->vehicle_sets) {
      auto [k, v] = SplitKeyValue(s, "--vehicle-set");
      opt.vehicle_sets.emplace_back(k, ParseNumber(v, "--vehicle-set " + k));
    }
    const std::string stem = StemOf(a->out);
    for (const char* ext : {".csv", ".json"}) {
      std::error_code ec;
      if (std::filesystem::equivalent(a->log, stem + ext, ec))
        throw InputError(fmt::format("--out {}: would replace the log {} being imported; choose another stem", a->out, a->log));
    }
    opt.name = std::filesystem::path(stem).filename().string();
    std::string cmd = fmt::format("mubench import --map {} {}", a->map, a->log);
    if (opt.rate_hz) cmd += fmt::format(" --rate {}", *opt.rate_hz);
    if (!a->vehicle.empty()) cmd += " --vehicle " + a->vehicle;
    for (const auto& s : a->vehicle_sets) cmd += " --vehicle-set " + s;
    for (const auto& s : a->sets) cmd += " --set " + s;
    opt.generator = cmd;
    std::vector<std::string> warnings;
    const Dataset ds = ImportLog(map, a->log, opt, &warnings);
    for (const auto& w : warnings) Warn(w);
    WriteDataset(ds, a->out);
    const auto& t = ds.Get("t");
    std::cerr << fmt::format("wrote {}.csv and {}.json ({} samples, {:.2f} s, {} columns)\n", stem, stem, ds.rows(),
                             t.back() - t.front(), ds.num_columns());
    return 0;
  };
}

}  // namespace mubench::cli
