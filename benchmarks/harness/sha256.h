#pragma once
// SHA-256 (FIPS 180-4), small and dependency-free: the content hash that
// identifies a run in the history database (benchmarks/harness/history.h).
#include <string>
#include <string_view>

namespace mubench {

/// The SHA-256 digest of `bytes` as 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

}  // namespace mubench
