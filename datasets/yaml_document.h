#pragma once
// The one YAML reader of the project's input files (suites, scenario files,
// import maps): one document per file, nesting at most kMaxYamlDepth deep, no
// key twice in a map. yaml-cpp alone reads the first document and ignores the
// rest, keeps the last of two equal keys, and recurses without a bound.
#include <string>

#include <yaml-cpp/yaml.h>

namespace mubench {

inline constexpr int kMaxYamlDepth = 64;

/// The document of `text`; InputError "PATH:LINE:COLUMN: ..." for invalid
/// YAML, a second document, nesting deeper than kMaxYamlDepth or a key given
/// twice in one map.
YAML::Node LoadYamlDocument(const std::string& text, const std::string& path);

}  // namespace mubench
