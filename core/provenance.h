#pragma once
// Where this mubench came from, read at build time (cmake/provenance.cmake):
// the commit (with "-dirty" when the tree had changes; "unknown" outside a git
// checkout of mubench), its date, the build type, flavour, compiler and flags.
// results.json, the Google Benchmark programs' context and `mubench --version`
// carry it (docs/metrics.md, "Provenance").
#include <string>

namespace mubench {

struct BuildProvenance {
  std::string commit;       ///< abbreviated hash, "-dirty" appended for a changed tree, or "unknown"
  std::string commit_date;  ///< ISO 8601 date of the commit ("" when unknown)
  std::string build_type;   ///< CMAKE_BUILD_TYPE (Release, Debug, ...)
  std::string flavour;      ///< portable, native or asan+ubsan
  std::string compiler;     ///< compiler id and version
  std::string flags;        ///< the C++ flags every unit was compiled with
};

/// This build's provenance.
const BuildProvenance& Provenance();

/// True when `commit` names a commit ("unknown" and "" do not).
bool KnownCommit(const std::string& commit);

/// One line for --version: "mubench VERSION (commit COMMIT, DATE; BUILD_TYPE, FLAVOUR; COMPILER; flags FLAGS)".
std::string VersionLine();

}  // namespace mubench
