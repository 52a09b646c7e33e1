#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <mutex>
#include <fstream>
#include <iostream>

#include <cmath>

#include <fmt/format.h>

#include "benchmarks/harness/gate.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"
#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output.h"

namespace mubench::cli {

namespace {

nlohmann::ordered_json ReadJson(const std::string& path) {
  return ParseJson(ReadInputFile(path, kMaxResultsJsonBytes, "a results file"), path);
}

}  // namespace

Action AddRun(CLI::App& app) {
  struct Args {
    std::string suite, out, shard;
    int jobs = 2;
    int repetitions = 5;
    bool force = false;
    long long progress_every = 100;
    int repeat_updates = 1;
    std::string print = "summary";
    std::string split = "dev";
    std::string split_seed;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--suite", a->suite, "paper, quick, tires, tires-quick, roads, families, ablation, full or a suite FILE.yaml")->required();
  app.add_option("--jobs", a->jobs, "Worker threads")->capture_default_str();
  app.add_option("--repetitions", a->repetitions,
                 "Times each job's estimator is timed (the first run gives the results; the gate needs 5 to test a slowdown)")
      ->capture_default_str();
  auto* out_opt = app.add_option("--out", a->out, "Results folder (default results/SUITE); replaced only if mubench wrote it");
  app.add_flag("--force", a->force, "Replace --out even if it is a file or a non-empty folder mubench did not write");
  app.add_option("--progress-every", a->progress_every,
                 "Where stderr is not a terminal: a progress line every N jobs (0: none; on a terminal a bar is drawn)")
      ->capture_default_str();
  app.add_option("--shard", a->shard, "I/N: run every N-th job starting at I (merge the shards with mubench merge)");
  app.add_option("--print", a->print, "summary: each table's top rows and where the files are; full: the whole leaderboard.md")
      ->check(CLI::IsMember({"summary", "full"}))
      ->capture_default_str();
  app.add_option("--split", a->split, "dev: the suite as written (committed results, the gate); test: the held-out split, drawn from --split-seed")
      ->check(CLI::IsMember({"dev", "test"}))
      ->capture_default_str();
  app.add_option("--split-seed", a->split_seed, "With --split test: the seed of its instances (keep it private; results record only its hash)");
  // A test of the timing gate (scripts/gate-under-load.sh), not for results:
  // hidden from --help, recorded in results.json (docs/metrics.md, "Timing").
  app.add_option("--test-repeat-updates", a->repeat_updates)->group("");
  return [a, out_opt] {
    Suite suite = LoadSuite(a->suite);
    if (a->split == "test") {
      if (a->split_seed.empty()) throw InputError("--split test: needs --split-seed N (a whole number given at run time, never committed)");
      std::uint64_t seed = 0;
      const auto [ptr, ec] = std::from_chars(a->split_seed.data(), a->split_seed.data() + a->split_seed.size(), seed);
      if (ec != std::errc() || ptr != a->split_seed.data() + a->split_seed.size())
        throw InputError(fmt::format("--split-seed: expected a non-negative whole number, found '{}'", a->split_seed));
      suite = TestSplitOf(suite, seed);
    } else if (!a->split_seed.empty()) {
      throw InputError("--split-seed: only with --split test");
    }
    RunOptions ro;
    if (a->jobs < 1 || a->jobs > 1024) throw InputError(fmt::format("--jobs: expected 1 to 1024 threads, found {}", a->jobs));
    ro.jobs = a->jobs;
    if (a->repetitions < 1 || a->repetitions > 100)
      throw InputError(fmt::format("--repetitions: expected 1 to 100, found {}", a->repetitions));
    ro.repetitions = a->repetitions;
    if (a->repeat_updates < 1 || a->repeat_updates > 4)
      throw InputError(fmt::format("--test-repeat-updates: expected 1 to 4, found {}", a->repeat_updates));
    ro.repeat_updates = a->repeat_updates;
    ro.progress = isatty(2);
    if (a->progress_every < 0) throw InputError(fmt::format("--progress-every: expected 0 or more jobs, found {}", a->progress_every));
    ro.progress_every = static_cast<std::size_t>(a->progress_every);
    if (!a->shard.empty()) {
      const auto slash = a->shard.find('/');
      if (slash == std::string::npos) throw InputError(fmt::format("--shard: expected I/N, found '{}'", a->shard));
      auto integer = [&](const std::string& t) {
        const double v = ParseNumber(t, "--shard");
        if (v != std::floor(v) || v < 0 || v > 100000) throw InputError(fmt::format("--shard: expected whole numbers I/N, found '{}'", a->shard));
        return static_cast<int>(v);
      };
      ro.shard_index = integer(a->shard.substr(0, slash));
      ro.shard_count = integer(a->shard.substr(slash + 1));
    }
    if (out_opt->count() > 0 && a->out.empty()) throw InputError("--out: expected a folder name, found ''");
    if (a->out.empty() && SafeFileName(suite.name) != suite.name)
      throw InputError(fmt::format("suite name '{}' is not a plain folder name; give --out", suite.name));
    const std::string out = a->out.empty() ? "results/" + suite.name : a->out;
    OutputFolder folder(out, a->force);  // checked before the run, not after it
    // Each job is reduced as it finishes and written in job order (RunWriter):
    // memory holds the jobs in flight and the metrics, not the suite's samples.
    RunWriter writer(suite, folder, ro.shard_index, ro.shard_count, ro.repeat_updates);
    const std::size_t count = RunSuite(suite, ro, [&](std::size_t i, JobResult&& job) {
      writer.Add(i, job);
      job = JobResult{};
    });
    if (count == 0) throw InputError(fmt::format("--shard {}: this shard of suite '{}' has no jobs", a->shard, suite.name));
    const auto results = writer.Finish();
    std::cout << (a->print == "full" ? writer.leaderboard() : TerminalSummary(results, out));
    std::cerr << fmt::format("wrote {}/results.json, leaderboard.md, leaderboard.csv and plots/ ({} jobs)\n", out, count);
    return 0;
  };
}

Action AddMerge(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
    bool force = false;
    long long progress_every = 100;
    std::string print = "summary";
  };
  auto a = std::make_shared<Args>();
  app.add_option("inputs", a->inputs, "Shard results folders or results.json files")->required();
  app.add_option("--print", a->print, "summary: each table's top rows and where the files are; full: the whole leaderboard.md")
      ->check(CLI::IsMember({"summary", "full"}))
      ->capture_default_str();
  app.add_option("--out", a->out, "Merged results folder; replaced only if mubench wrote it")->required();
  app.add_flag("--force", a->force, "Replace --out even if it is a file or a non-empty folder mubench did not write");
  return [a] {
    OutputFolder folder(a->out, a->force);
    std::vector<nlohmann::ordered_json> shards;
    for (const auto& in : a->inputs) {
      const bool file = in.size() > 5 && in.ends_with(".json");
      const std::string path = file ? in : in + "/results.json";
      shards.push_back(ReadJson(path));
      ValidateResults(shards.back(), path, true);
    }
    const auto merged = MergeResults(shards);
    WriteRunFolder(merged, folder);
    std::cout << (a->print == "full" ? LeaderboardMarkdown(merged) : TerminalSummary(merged, a->out));
    return 0;
  };
}

Action AddGate(CLI::App& app) {
  struct Args {
    std::string baseline, current;
    std::vector<std::string> reruns;
    bool update = false;
    double per_sample_ratio = GateTolerances{}.per_sample_ratio, solve_ratio = GateTolerances{}.solve_ratio;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--baseline", a->baseline, "Baseline results.json")->required();
  app.add_option("--current", a->current, "Current results.json")->required();
  app.add_option("--rerun", a->reruns,
                 "Another run of the same suite after the current one (repeatable): a timing regression counts only if every rerun shows it too");
  app.add_flag("--update-baseline", a->update, "Write the current results as the new baseline (deliberately) and exit 0");
  app.add_option("--per-sample-ratio", a->per_sample_ratio,
                 "Slowdown of an estimator's per-sample cost (relative to the reference workload) that is a regression when significant")
      ->capture_default_str()
      ->check(FinitePositive());
  app.add_option("--solve-ratio", a->solve_ratio, "The same for the pooled solve p99")->capture_default_str()->check(FinitePositive());
  return [a] {
    const auto current = ReadJson(a->current);
    ValidateResults(current, a->current);  // fail closed: empty, partial or foreign results are not compared
    if (a->update) {
      WriteOutputFile(a->baseline, current.dump(1) + "\n");
      std::cerr << fmt::format("baseline {} updated from {}\n", a->baseline, a->current);
      return 0;
    }
    const auto baseline = ReadJson(a->baseline);
    ValidateResults(baseline, a->baseline);
    GateTolerances tol;
    tol.per_sample_ratio = a->per_sample_ratio;
    tol.solve_ratio = a->solve_ratio;
    std::vector<nlohmann::ordered_json> reruns;
    for (const auto& path : a->reruns) {
      reruns.push_back(ReadJson(path));
      ValidateResults(reruns.back(), path);
    }
    const GateResult g = Gate(baseline, current, tol, reruns);
    if (g.exit_code == 2) {
      std::cerr << "mubench: error: gate: " << g.table;
      return 2;
    }
    std::cout << g.table;
    std::cout << (g.exit_code == 0 ? "gate: pass\n" : "gate: FAIL\n");
    return g.exit_code;
  };
}

}  // namespace mubench::cli
