// mubench: the command line (../shared/spec/cli.md).
// Exit status: 0 success, 1 a failed gate or check, 2 bad usage or bad input.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <map>
#include <streambuf>

#include <fmt/format.h>

#include "cli/commands.h"
#include "core/error.h"
#include "core/output.h"
#include "core/provenance.h"
#include "core/text_escape.h"
#include "estimators/plugin_loader.h"

namespace mubench::cli {

// Messages may quote file contents (a log's header, a suite's key, a label):
// control characters reach the terminal as \xHH, never as escape sequences.
void Warn(const std::string& message) { std::cerr << "mubench: warning: " << TerminalText(message) << "\n"; }

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::pair<std::string, std::string> SplitKeyValue(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("{}: expected KEY=VALUE, found '{}'", option, text));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void CheckObservedRows(const Dataset& ds, const std::string& stem) {
  if (ds.rows() > kMaxObservedRows)
    throw InputError(fmt::format("{}: {} rows; an observer runs over at most {} here (its states would pass 1 GB; split the dataset, "
                                 "docs/cli.md \"Errors and input limits\")",
                                 stem, ds.rows(), kMaxObservedRows));
}

CLI::Validator FinitePositive() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        const char* end = text.data() + text.size();
        auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || !(v > 0))
          return "expected a finite number above 0, found '" + text + "'";
        return "";
      },
      "POSITIVE");
}

std::uint64_t ParseWholeNumber(const std::string& text, const std::string& option) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() || ptr != end)
    throw InputError(fmt::format("{}: expected a whole number from 0 to 18446744073709551615, found '{}'", option, text));
  return v;
}

double ParseNumber(const std::string& text, const std::string& option) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v))
    throw InputError(fmt::format("{}: expected a number, found '{}'", option, text));
  return v;
}

}  // namespace mubench::cli

namespace {

// std::cout through stdio as before (unbuffered here, so it interleaves with
// what goes to stdout directly), keeping the reason of the first failed write:
// a full disk or a closed pipe is reported with it at exit.
class StdoutBuf : public std::streambuf {
 public:
  int error() const { return error_; }
  void Record() {
    if (!error_) error_ = errno ? errno : EIO;
  }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    errno = 0;
    if (std::fputc(c, stdout) == EOF) {
      Record();
      return traits_type::eof();
    }
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    errno = 0;
    const std::size_t w = std::fwrite(s, 1, static_cast<std::size_t>(n), stdout);
    if (w != static_cast<std::size_t>(n)) Record();
    return static_cast<std::streamsize>(w);
  }
  int sync() override {
    errno = 0;
    if (std::fflush(stdout) != 0) {
      Record();
      return -1;
    }
    return 0;
  }

 private:
  int error_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace mubench;
  static StdoutBuf stdout_buf;
  std::cout.rdbuf(&stdout_buf);
  CLI::App app{"mubench: a benchmark for tire/road friction (mu_max) estimators"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  app.set_version_flag("--version", VersionLine(), "Print the version, the commit it was built from, the build type, flavour, compiler and flags");
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "Load an out-of-tree estimator or observer (a shared library, docs/plugins.md); repeatable. "
                 "MUBENCH_PLUGIN_PATH (':'-separated files or folders of *.so) is loaded first")
      ->type_name("PATH.so");
  app.fallthrough();
  std::map<CLI::App*, cli::Action> actions;
  std::map<std::string, CLI::App*> actions_by_name;
  auto add = [&](const char* name, const char* desc, cli::Action (*fn)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, desc);
    actions[sub] = fn(*sub);
    actions_by_name[name] = sub;
  };
  add("list", "List registered estimators, observers, scenarios, roads, tire models and presets, vehicle presets and suites", cli::AddList);
  add("inspect", "Validate a dataset and summarise it", cli::AddInspect);
  add("simulate", "Simulate a scenario on one or more roads and write a dataset", cli::AddSimulate);
  add("estimate", "Run one mu_max estimator over a dataset's tire forces", cli::AddEstimate);
  add("observe", "Run an observer over a dataset's sensor columns", cli::AddObserve);
  add("run", "Run a suite and write results.json, leaderboards and plots", cli::AddRun);
  add("merge", "Merge the results of shards into one results folder", cli::AddMerge);
  add("gate", "Compare a run with a baseline; exit 1 on a regression", cli::AddGate);
  add("compare", "Compare a run's rows: win rates, Friedman and Nemenyi's critical difference, tests against a control", cli::AddCompare);
  add("history", "Store runs in a history database; show metrics over commits; check for step changes", cli::AddHistory);
  add("report", "Write a run's dashboard: one static HTML page (leaderboard, plots, trends)", cli::AddReport);
  add("import", "Turn a CSV log (CarMaker export, a vehicle logger...) into a dataset through a column map", cli::AddImport);
  add("tires", "Characterise the tire truths (peak slip, fall-off, load) and plot their curves as SVG", cli::AddTires);
  if (argc > 1 && argv[1][0] != '-' && !actions_by_name.count(argv[1])) {
    std::string valid;
    for (const auto& [name, sub] : actions_by_name) valid += (valid.empty() ? "" : ", ") + name;
    std::cerr << "mubench: error: unknown subcommand '" << argv[1] << "'; valid: " << valid << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mubench: error: " << TerminalText(e.what()) << " (see mubench --help)\n";
    return 2;
  }
  // Ctrl-C or a TERM during a write removes the output's temporaries.
  InstallSignalCleanup();
  try {
    LoadPluginsFromEnvironment();
    for (const auto& p : plugins) LoadPlugin(p);
    for (auto& [sub, action] : actions)
      if (sub->parsed()) {
        const int code = action();
        // What went to standard output must have arrived: a full disk or a
        // closed pipe is an error, not a silent exit 0.
        std::cout.flush();
        if (std::fflush(stdout) != 0) stdout_buf.Record();
        if (stdout_buf.error() || std::ferror(stdout) || !std::cout) {
          const int err = stdout_buf.error() ? stdout_buf.error() : EIO;
          std::cerr << "mubench: error: standard output: write failed: " << std::strerror(err) << "\n";
          return 2;
        }
        return code;
      }
  } catch (const InputError& e) {
    std::cerr << "mubench: error: " << TerminalText(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mubench: internal error: " << TerminalText(e.what()) << "\n";
    return 3;
  }
  return 2;
}
