#pragma once
// Reading a whole input file with a size cap (docs/cli.md, "Input limits"):
// JSON and YAML inputs are parsed whole, so a file of unbounded size (or
// /dev/zero) must be refused at its cap, naming the file, not read until the
// allocation fails.
#include <cstdint>
#include <string>

namespace mubench {

/// Caps on whole-file inputs (bytes). Results: above the largest results.json
/// the project writes (the `full` suite's, docs/cli.md gives the measurement).
inline constexpr std::uint64_t kMaxResultsJsonBytes = 2ull << 30;  ///< 2 GiB: results.json, a gate baseline (`full`'s: about 1.3 GB)
inline constexpr std::uint64_t kMaxMetadataJsonBytes = 16ull << 20; ///< 16 MiB: a dataset's .json
inline constexpr std::uint64_t kMaxYamlBytes = 16ull << 20;         ///< 16 MiB: suites, scenario files, import maps

/// The file's bytes; InputError "PATH: cannot open file", "PATH: larger
/// than CAP bytes, the limit of WHAT" when it holds more than `max_bytes`
/// (a regular file by its size, before reading; a device or a pipe that never
/// ends at the cap), or "PATH: byte N is NUL: not a text file" at its first
/// NUL byte (/dev/zero is refused at once).
std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes, const char* what);

}  // namespace mubench
