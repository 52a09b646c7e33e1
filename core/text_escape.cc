#include "core/text_escape.h"

#include <charconv>
#include <cstring>

#include <fmt/format.h>

namespace mubench {

namespace {

// Each character through `entity` (nullptr: kept as it is).
template <class Entity>
std::string Escape(const std::string& text, Entity entity) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (const char* e = entity(c)) out += e;
    else out += c;
  }
  return out;
}

const char* Markup(char c) {
  switch (c) {
    case '<': return "&lt;";
    case '>': return "&gt;";
    case '&': return "&amp;";
    default: return nullptr;
  }
}

}  // namespace

std::string Xml(const std::string& text) {
  return Escape(text, [](char c) -> const char* {
    // XML 1.0 forbids most control characters: a space keeps the file well formed.
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return " ";
    if (c == '\'') return "&apos;";
    if (c == '"') return "&quot;";
    return Markup(c);
  });
}

std::string MdCell(const std::string& text) {
  return Escape(text, [](char c) -> const char* {
    if (c == '|') return "\\|";
    if (static_cast<unsigned char>(c) < 0x20) return " ";
    return Markup(c);
  });
}

std::string CsvField(const std::string& raw) {
  // Control characters (terminal escapes, line breaks) as spaces: a field is
  // one line of text wherever the file is shown.
  std::string text = raw;
  for (auto& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  // A spreadsheet reads a cell that starts with = + - @ as a formula (OWASP's
  // CSV injection): such text gets a leading apostrophe; a number stays one.
  if (!text.empty() && std::strchr("=+-@", text[0]) != nullptr) {
    double v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || ptr != text.data() + text.size()) text = "'" + text;
  }
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string out = "\"";
  out += Escape(text, [](char c) -> const char* { return c == '"' ? "\"\"" : nullptr; });
  out += '"';
  return out;
}

std::string TerminalText(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return out;
}

}  // namespace mubench
