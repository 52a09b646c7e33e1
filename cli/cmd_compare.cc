// mubench compare: the rows of a results file against each other
// (benchmarks/harness/compare.h, docs/metrics.md "Comparing rows").
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "benchmarks/harness/compare.h"
#include "benchmarks/harness/report.h"
#include "benchmarks/harness/suite.h"
#include "cli/commands.h"
#include "core/dataset_io.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output.h"
#include "core/text_escape.h"

namespace mubench::cli {

namespace {

nlohmann::ordered_json ReadResultsAt(const std::string& in, std::string* path_out) {
  const bool file = in.size() > 5 && in.ends_with(".json");
  const std::string path = file ? in : (std::filesystem::path(in) / "results.json").string();
  auto r = ParseJson(ReadInputFile(path, kMaxResultsJsonBytes, "a results file"), path);
  ValidateResults(r, path);
  if (path_out) *path_out = path;
  return r;
}

}  // namespace

Action AddCompare(CLI::App& app) {
  struct Args {
    std::string results, control, out, dev, test;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  app.add_option("results", a->results, "A results folder or results.json");
  app.add_option("--dev", a->dev, "With --test: a dev-split run; shows each row's dev-test gap");
  app.add_option("--test", a->test, "With --dev: a run of the same suite with --split test");
  app.add_option("--control", a->control, "The row (estimator label) every other row is tested against; default: each force source's best by mean rank");
  app.add_option("--out", a->out, "Folder for compare.md, winrate.csv, winrate.svg and critical-difference.svg (default: compare/ beside the results)");
  app.add_flag("--force", a->force, "Replace --out even if it is a file or a non-empty folder mubench did not write");
  return [a] {
    if (!a->dev.empty() || !a->test.empty()) {
      if (a->dev.empty() || a->test.empty() || !a->results.empty())
        throw InputError("compare: give --dev DEV and --test TEST together, without a RESULTS argument");
      std::string dev_path, test_path;
      const auto dev = ReadResultsAt(a->dev, &dev_path);
      const auto test = ReadResultsAt(a->test, &test_path);
      const SplitGap gap = CompareSplits(dev, test, dev_path, test_path);
      const std::string out = a->out.empty() ? (std::filesystem::path(test_path).parent_path() / "split-gap").string() : a->out;
      OutputFolder folder(out, a->force, "split-gap");
      folder.Write("split-gap.md", gap.markdown);
      nlohmann::ordered_json marker;
      marker["written_by"] = "mubench compare";
      folder.Commit(marker.dump() + "\n");
      std::cout << fmt::format("{} rows in both runs, {} flagged (dev - test above {:g} points and above its interval): {}\nwrote {}/split-gap.md\n",
                               gap.rows, gap.flagged.size(), kSplitGapPoints, gap.flagged.empty() ? "none" : TerminalText(fmt::format("{}", fmt::join(gap.flagged, ", "))),
                               TerminalText(out));
      return 0;
    }
    if (a->results.empty()) throw InputError("compare: expected RESULTS (a results folder or results.json), or --dev DEV --test TEST");
    std::string path;
    const auto results = ReadResultsAt(a->results, &path);
    const auto c = CompareRows(results, a->control);
    const std::string out = a->out.empty() ? (std::filesystem::path(path).parent_path() / "compare").string() : a->out;
    OutputFolder folder(out, a->force, "compare");
    folder.Write("compare.md", CompareMarkdown(c, path));
    folder.Write("winrate.csv", WinRateCsv(c));
    folder.Write("winrate.svg", WinRateSvg(c));
    folder.Write("critical-difference.svg", CriticalDifferenceSvg(c));
    nlohmann::ordered_json marker;
    marker["written_by"] = "mubench compare";
    folder.Commit(marker.dump() + "\n");
    for (const auto& f : c) {
      std::size_t worse = 0;
      for (const auto& t : f.against_control) worse += t.p_holm < 0.05 && t.mean_difference < 0;
      if (f.blocks)
        std::cout << fmt::format("{}: {} rows over {} common jobs, Friedman p {:.3g}, critical difference {:.2f}; best mean rank {} ({:.2f}); "
                                 "control {}: {} of {} rows below it (Holm p < 0.05)\n",
                                 TerminalText(f.force), f.compared.size(), f.blocks, f.p, f.critical_difference, TerminalText(f.rows[0]), f.mean_rank[0],
                                 TerminalText(f.control), worse, f.against_control.size());
      else
        std::cout << fmt::format("{}: {} row(s), no common jobs to test\n", TerminalText(f.force), f.rows.size());
    }
    const std::string o = TerminalText(out);
    std::cout << fmt::format("wrote {}/compare.md, {}/winrate.csv, {}/winrate.svg, {}/critical-difference.svg\n", o, o, o, o);
    return 0;
  };
}

}  // namespace mubench::cli
