#include "core/provenance.h"

#include <fmt/format.h>

#include "core/build_config.h"
#include "core/provenance_generated.h"

namespace mubench {

const BuildProvenance& Provenance() {
  static const BuildProvenance p{MUBENCH_PROVENANCE_COMMIT,   MUBENCH_PROVENANCE_COMMIT_DATE, MUBENCH_PROVENANCE_BUILD_TYPE,
                                 MUBENCH_PROVENANCE_FLAVOUR,  MUBENCH_PROVENANCE_COMPILER,    MUBENCH_PROVENANCE_FLAGS};
  return p;
}

bool KnownCommit(const std::string& commit) { return !commit.empty() && commit != "unknown"; }

std::string VersionLine() {
  const BuildProvenance& p = Provenance();
  return fmt::format("mubench {} (commit {}{}; {}, {}; {}; flags {})", MUBENCH_VERSION, p.commit,
                     p.commit_date.empty() ? "" : ", " + p.commit_date, p.build_type.empty() ? "no build type" : p.build_type, p.flavour,
                     p.compiler, p.flags.empty() ? "none" : p.flags);
}

}  // namespace mubench
