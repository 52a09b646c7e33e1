#pragma once
// Subcommands of the `mubench` executable (../shared/spec/cli.md). Each Add*
// function declares its options on `app` and returns the action to run when
// the subcommand was chosen; the action returns the exit status.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/dataset.h"

namespace mubench::cli {

using Action = std::function<int()>;

Action AddList(CLI::App& app);
Action AddInspect(CLI::App& app);
Action AddSimulate(CLI::App& app);
Action AddEstimate(CLI::App& app);
Action AddObserve(CLI::App& app);
Action AddRun(CLI::App& app);
Action AddMerge(CLI::App& app);
Action AddGate(CLI::App& app);
Action AddCompare(CLI::App& app);
Action AddTires(CLI::App& app);
Action AddHistory(CLI::App& app);
Action AddReport(CLI::App& app);
Action AddImport(CLI::App& app);

/// Prints a warning line to stderr.
void Warn(const std::string& message);
/// Splits "a,b,c".
std::vector<std::string> SplitComma(const std::string& text);
/// Parses KEY=VALUE; throws InputError naming the option.
std::pair<std::string, std::string> SplitKeyValue(const std::string& text, const std::string& option);
/// Parses a number; throws InputError naming the option.
double ParseNumber(const std::string& text, const std::string& option);
/// Rows an observer is run over from the command line (observe, estimate on
/// observer forces): its states take about 940 bytes a sample beside the
/// dataset's 590, so 500,000 rows (19.5 minutes at 426 Hz) stay within 1 GB
/// (docs/cli.md, "Errors and input limits").
inline constexpr std::size_t kMaxObservedRows = 500000;
/// InputError naming the dataset when it has more rows than kMaxObservedRows.
void CheckObservedRows(const Dataset& ds, const std::string& stem);
/// CLI11 check: a finite number above 0 (CLI::PositiveNumber lets "nan" through).
CLI::Validator FinitePositive();
/// Parses a whole number in [0, 2^64 - 1] written in digits (a seed: "-1",
/// "1e23" or 2^64 are refused, not wrapped); throws InputError naming the option.
std::uint64_t ParseWholeNumber(const std::string& text, const std::string& option);

}  // namespace mubench::cli
