#pragma once
// Subcommands of the `mubench` executable (../shared/spec/cli.md). Each Add*
// function declares its options on `app` and returns the action to run when
// the subcommand was chosen; the action returns the exit status.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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
/// CLI11 check: a finite number above 0 (CLI::PositiveNumber lets "nan" through).
CLI::Validator FinitePositive();
/// Parses a whole number in [0, 2^64 - 1] written in digits (a seed: "-1",
/// "1e23" or 2^64 are refused, not wrapped); throws InputError naming the option.
std::uint64_t ParseWholeNumber(const std::string& text, const std::string& option);

}  // namespace mubench::cli
