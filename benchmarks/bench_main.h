#pragma once
// The main of every Google Benchmark program: the run's context (the JSON
// "context" and the console header) carries the build's provenance
// (core/provenance.h), so a benchmark file names the commit, build type,
// flavour, compiler and flags it measured.
#include <benchmark/benchmark.h>

#include "core/build_config.h"
#include "core/provenance.h"

#define MUBENCH_BENCHMARK_MAIN()                                                   \
  int main(int argc, char** argv) {                                                \
    const mubench::BuildProvenance& p = mubench::Provenance();                     \
    benchmark::AddCustomContext("mubench_version", MUBENCH_VERSION);               \
    benchmark::AddCustomContext("mubench_git_commit", p.commit);                   \
    benchmark::AddCustomContext("mubench_git_commit_date", p.commit_date);         \
    benchmark::AddCustomContext("mubench_build_type", p.build_type);               \
    benchmark::AddCustomContext("mubench_build_flavour", p.flavour);               \
    benchmark::AddCustomContext("mubench_compiler", p.compiler);                   \
    benchmark::AddCustomContext("mubench_compiler_flags", p.flags);                \
    benchmark::Initialize(&argc, argv);                                            \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;              \
    benchmark::RunSpecifiedBenchmarks();                                           \
    benchmark::Shutdown();                                                         \
    return 0;                                                                      \
  }                                                                                \
  static_assert(true, "")
