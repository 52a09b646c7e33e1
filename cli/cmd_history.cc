// mubench history add|show|check and mubench report --html (docs/history.md).
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "benchmarks/harness/dashboard.h"
#include "benchmarks/harness/history.h"
#include "benchmarks/harness/report.h"
#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output.h"
#include "core/provenance.h"

namespace mubench::cli {

namespace {

// A results folder (RUN_DIR/results.json) or a results.json file, checked.
nlohmann::ordered_json ReadResults(const std::string& path_or_dir, bool shard_ok, std::string* path_out) {
  const bool file = path_or_dir.size() > 5 && path_or_dir.ends_with(".json");
  const std::string path = file ? path_or_dir : path_or_dir + "/results.json";
  if (!std::ifstream(path, std::ios::binary))
    throw InputError(fmt::format("{}: cannot open file (expected a results folder of mubench run, or its results.json)", path));
  auto r = ParseJson(ReadInputFile(path, kMaxResultsJsonBytes, "a results file"), path);
  ValidateResults(r, path, shard_ok);
  if (path_out) *path_out = path;
  return r;
}

}  // namespace

Action AddHistory(CLI::App& app) {
  struct Args {
    std::string db = kDefaultHistoryDb, results, estimator, suite, metric = "score", commit;
  };
  auto a = std::make_shared<Args>();
  app.require_subcommand(1);
  const std::string db_help = fmt::format("History database (SQLite; default {})", kDefaultHistoryDb);
  CLI::App* add = app.add_subcommand("add", "Store a run's results.json in the history (a run already there is not added again)");
  add->add_option("results", a->results, "results.json of a run (or its results folder)")->required();
  add->add_option("--db", a->db, db_help);
  add->add_option("--commit", a->commit,
                  "The commit the run was built from, where its results.json says 'unknown' (a build outside a git checkout)");
  CLI::App* show = app.add_subcommand("show", "Print estimators' metrics over commits (oldest first)");
  show->add_option("--db", a->db, db_help);
  show->add_option("--estimator", a->estimator, "Only this estimator (label as in the leaderboard)");
  show->add_option("--suite", a->suite, "Only runs of this suite");
  show->add_option("--metric", a->metric, "A job metric of results.json (score, mae, accuracy, per_sample_ns, road.delay_s, ...)")->capture_default_str();
  CLI::App* check = app.add_subcommand("check", "Exit 1 with a table when a metric stepped to worse across commits");
  check->add_option("--db", a->db, db_help);
  return [a, add, show, check] {
    if (add->parsed()) {
      std::string path;
      const auto results = ReadResults(a->results, false, &path);
      // A run without its commit cannot be placed among the others: history
      // check would compare nothing with it.
      const std::string commit = results["provenance"].value("git_commit", "");
      if (a->commit.empty() && !KnownCommit(commit))
        throw InputError(fmt::format("{}: provenance.git_commit is '{}': the build did not know its commit; give it with --commit HASH",
                                     path, commit.empty() ? "missing" : commit));
      if (!a->commit.empty() && (a->commit.size() < 4 || a->commit.find_first_not_of("0123456789abcdef") != std::string::npos))
        throw InputError(fmt::format("--commit: expected a commit hash (at least 4 hexadecimal digits), found '{}'", a->commit));
      CreateParentFolders(a->db);  // the default results/ may not exist yet
      HistoryDb db(a->db, HistoryDb::Mode::kCreate);
      const auto r = db.Add(results, path, a->commit);
      if (r.added)
        std::cout << fmt::format("history: added run {} ({} jobs, {} values; content {}) from {} to {}\n", r.run_id, r.jobs, r.values,
                                 r.hash.substr(0, 16), path, a->db);
      else
        std::cout << fmt::format("history: {} is already run {} of {} (same content {}); nothing added\n", path, r.run_id, a->db, r.hash.substr(0, 16));
      return 0;
    }
    HistoryDb db(a->db, HistoryDb::Mode::kReadOnly);
    const auto topo = GitTopoOrder();
    if (show->parsed()) {
      std::cout << ShowHistory(db, topo, a->estimator, a->suite, a->metric);
      return 0;
    }
    if (check->parsed()) {
      const auto c = CheckHistory(db, topo);
      std::cout << c.table;
      return c.exit_code;
    }
    return 2;
  };
}

Action AddReport(CLI::App& app) {
  struct Args {
    std::string html, results, db;
    bool force = false;
    std::size_t inline_plots = kDashboardInlinePlots;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--html", a->html, "Output folder of the dashboard (index.html; replaced only if mubench wrote it)")->required();
  app.add_option("--results", a->results, "A run's results folder (or its results.json)")->required();
  app.add_option("--db", a->db, "History database: adds each estimator's score over commits");
  app.add_option("--inline-plots", a->inline_plots, "Plots inlined in the page; the rest are linked SVG files")->capture_default_str();
  app.add_flag("--force", a->force, "Replace --html even if it is a file or a non-empty folder mubench did not write");
  return [a] {
    OutputFolder out(a->html, a->force, "dashboard");  // checked before any work
    std::string path;
    const auto results = ReadResults(a->results, true, &path);
    std::unique_ptr<HistoryDb> db;
    if (!a->db.empty()) db = std::make_unique<HistoryDb>(a->db, HistoryDb::Mode::kReadOnly);
    const Dashboard d = BuildDashboard(results, db.get(), db ? GitTopoOrder() : std::vector<std::string>{}, a->inline_plots);
    WriteDashboard(d, out);
    std::cerr << fmt::format("wrote {}/index.html ({} kB; {} jobs, {} plots inline, {} linked, {} trend charts)\n", a->html, d.html.size() / 1024,
                             d.rows, d.inline_plots, d.linked_plots, d.trend_charts);
    return 0;
  };
}

}  // namespace mubench::cli
