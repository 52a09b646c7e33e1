#pragma once
// Run outputs (docs/metrics.md): results.json (schema-versioned, with
// provenance), leaderboard.md and .csv (ranked, overall and per road), SVG
// plots, and for the paper suite a table next to the seed's Tables I and II.
// Everything is rendered from the results JSON, so shards merge exactly.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/output.h"

#include "benchmarks/harness/metrics.h"
#include "benchmarks/harness/runner.h"
#include "benchmarks/harness/suite.h"

namespace mubench {

/// Schema of results.json (MAJOR.MINOR): the major changes when a reader of
/// the old one would misread the new one; files of other majors are refused.
inline constexpr const char* kResultsSchema = "mubench.results/3.0";
/// The major part of a "NAME/MAJOR.MINOR" or "MAJOR.MINOR" version ("" if none).
std::string VersionMajor(const std::string& version);

/// One job reduced to what results.json keeps of it: its metrics, a
/// downsampled series and its timings (the samples can then be dropped).
nlohmann::ordered_json JobJson(const JobResult& job);
/// results.json content for a run (or one shard of it) from its reduced jobs,
/// in the shard's job order.
nlohmann::ordered_json BuildResults(const Suite& suite, nlohmann::ordered_json jobs, int shard_index, int shard_count);
/// The same from whole jobs.
nlohmann::ordered_json BuildResults(const Suite& suite, const std::vector<JobResult>& jobs, int shard_index, int shard_count);
/// Checks that `r` is a complete results file a gate or a merge can trust:
/// the schema, a suite, a positive reference workload, at least one job, each
/// with its keys and numeric (or null) metrics; and, unless `shard_ok`, not a
/// single shard of several. InputError naming `where` and the key otherwise.
void ValidateResults(const nlohmann::ordered_json& r, const std::string& where, bool shard_ok = false);
/// Combines shard results into one (jobs in suite order); InputError when they do not fit.
nlohmann::ordered_json MergeResults(const std::vector<nlohmann::ordered_json>& shards);
/// The leaderboard as markdown (what `mubench run` prints).
std::string LeaderboardMarkdown(const nlohmann::ordered_json& results);
/// Writes results.json, leaderboard.md, leaderboard.csv and plots/ into the
/// output folder and swaps it into place (core/output.h: the folder is checked
/// when `out` is made, before any work, and replaced only if mubench wrote it).
void WriteRunFolder(const nlohmann::ordered_json& results, OutputFolder& out);
/// The same into `dir` (refused unless empty, absent or a results folder, or `force`).
void WriteRunFolder(const nlohmann::ordered_json& results, const std::string& dir, bool force = false);

/// Time of the reference workload (ns), measured in the same run as the
/// estimators so the gate can compare latencies as ratios across machines.
double ReferenceWorkloadNs();

}  // namespace mubench
