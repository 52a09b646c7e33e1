#pragma once
// `mubench compare`: the rows of one results file compared against each other,
// force source by force source (docs/metrics.md, "Comparing rows"): the
// win-rate matrix, the Friedman / Iman-Davenport test over the jobs every
// compared row ran with the Nemenyi critical difference and its diagram
// (Demsar 2006), and Wilcoxon signed-rank tests against a control row, Holm-
// corrected. Written as compare.md, winrate.csv, winrate.svg and
// critical-difference.svg.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

struct WinCell {
  std::size_t wins = 0, ties = 0, n = 0;  ///< jobs the row beat the column on, tied on (|d| <= 1e-6), common jobs
  double share() const { return n ? static_cast<double>(wins) / static_cast<double>(n) : NAN; }
};

struct ControlTest {
  std::string row;
  std::size_t n = 0, wins = 0, ties = 0, losses = 0;  ///< of the row against the control, on their common jobs
  double mean_difference = NAN;                        ///< row minus control, score points
  double p = NAN, p_holm = NAN;
};

struct ForceComparison {
  std::string force;
  std::vector<std::string> rows;  ///< every estimator of this force source, by mean rank (compared ones first)
  std::vector<std::vector<WinCell>> win;  ///< win[i][j]: row i against row j
  std::vector<double> mean_score;         ///< per row, over its own jobs
  std::vector<std::size_t> jobs;          ///< per row: scored jobs
  // Friedman over the blocks every compared row ran.
  std::vector<std::size_t> compared;      ///< indices into rows
  std::vector<std::string> left_out;      ///< rows that ran fewer jobs, with the count ("trail: 56 of 64 jobs")
  std::size_t blocks = 0;
  std::vector<double> mean_rank;          ///< per compared row, 1 = best
  double chi2 = NAN, iman_davenport = NAN, df1 = NAN, df2 = NAN, p = NAN, critical_difference = NAN;
  std::string control;
  std::vector<ControlTest> against_control;
};

/// Compares the rows of `results` per force source. `control`: an estimator
/// label (every force source that has it), or empty for each force source's
/// best row by mean rank. InputError when a control is named that no force
/// source has.
std::vector<ForceComparison> CompareRows(const nlohmann::ordered_json& results, const std::string& control);

std::string CompareMarkdown(const std::vector<ForceComparison>& c, const std::string& source);
std::string WinRateCsv(const std::vector<ForceComparison>& c);
/// Heat map of the win rates, one panel per force source.
std::string WinRateSvg(const std::vector<ForceComparison>& c);
/// Demsar's critical-difference diagram, one panel per force source.
std::string CriticalDifferenceSvg(const std::vector<ForceComparison>& c);

/// The dev-test gap per row (estimator x force source present in both runs;
/// docs/metrics.md, "Held-out split"): dev score, test score, their gap with
/// its 95 % half width, flagged above kSplitGapPoints and its interval.
struct SplitGap {
  std::size_t rows = 0;
  std::vector<std::string> flagged;  ///< "estimator on force"
  std::string markdown;
};
/// InputError when `test` is not a test-split run or `dev` not a dev one, or
/// they are runs of different suites.
SplitGap CompareSplits(const nlohmann::ordered_json& dev, const nlohmann::ordered_json& test, const std::string& dev_name,
                       const std::string& test_name);

}  // namespace mubench
