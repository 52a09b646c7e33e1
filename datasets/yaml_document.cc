#include "datasets/yaml_document.h"

#include <algorithm>
#include <set>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"

namespace mubench {

namespace {

[[noreturn]] void Fail(const std::string& path, const YAML::Mark& m, const std::string& what) {
  throw InputError(fmt::format("{}:{}:{}: {}", path, m.line + 1, m.column + 1, what));
}

// Nesting depth of flow or block collections by brackets and indentation is
// what the parser recurses on: bounded here on the text, before parsing.
void CheckDepth(const std::string& text, const std::string& path) {
  int depth = 0, line = 1, col = 1;
  bool quoted = false;
  char quote = 0;
  std::vector<int> indents;
  bool line_start = true;
  int indent = 0;
  for (char c : text) {
    if (c == '\n') {
      ++line;
      col = 1;
      line_start = true;
      indent = 0;
      quoted = false;  // an apostrophe in a plain scalar ("driver's") ends with its line
      continue;
    }
    if (line_start && (c == ' ' || c == '-')) {
      ++indent;
      ++col;
      continue;
    }
    if (line_start) {
      line_start = false;
      while (!indents.empty() && indents.back() >= indent) indents.pop_back();
      indents.push_back(indent);
    }
    if (quoted) {
      if (c == quote) quoted = false;
    } else if (c == '"' || c == '\'') {
      quoted = true;
      quote = c;
    } else if (c == '#') {
      // a comment runs to the end of the line: nothing in it nests
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    }
    if (depth + static_cast<int>(indents.size()) > kMaxYamlDepth)
      throw InputError(fmt::format("{}:{}:{}: nested deeper than {} levels", path, line, col, kMaxYamlDepth));
    ++col;
  }
}

void CheckKeys(const YAML::Node& n, const std::string& path, int depth, const std::string& prefix) {
  if (depth > kMaxYamlDepth) Fail(path, n.Mark(), fmt::format("nested deeper than {} levels", kMaxYamlDepth));
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const std::string full = prefix.empty() ? key : prefix + "." + key;
      if (kv.first.IsScalar() && !seen.insert(key).second)
        Fail(path, kv.first.Mark(), fmt::format("key '{}' appears twice (the second would silently replace the first)", full));
      CheckKeys(kv.second, path, depth + 1, full);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& x : n) CheckKeys(x, path, depth + 1, fmt::format("{}[{}]", prefix, i++));
  }
}

}  // namespace

// A document marker `---` at the start of a line after content: a second
// document (read on the text: yaml-cpp 0.7's LoadAll loops forever on some
// invalid inputs, such as a lone ",", where Load stops with an error).
void CheckOneDocument(const std::string& text, const std::string& path) {
  bool content = false;
  int line = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view l(text.data() + start, end - start);
    const bool marker = l.substr(0, 3) == "---" && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content)
      throw InputError(fmt::format("{}:{}:1: a second YAML document: a file holds one (the rest would not be read)", path, line));
    const auto first = l.find_first_not_of(" \t\r");
    if (!marker && first != std::string_view::npos && l[first] != '#' && l[first] != '%') content = true;
    if (end == text.size()) break;
    start = end + 1;
    ++line;
  }
}

YAML::Node LoadYamlDocument(const std::string& text, const std::string& path) {
  CheckDepth(text, path);
  CheckOneDocument(text, path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    Fail(path, e.mark, "invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    Fail(path, e.mark, "invalid YAML: " + e.msg);
  }
  CheckKeys(root, path, 0, "");
  return root;
}

}  // namespace mubench
