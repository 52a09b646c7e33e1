#pragma once
// Untrusted text (labels, names, file contents) where it lands: XML/SVG text
// and attributes, markdown table cells, CSV fields. A label `<script>`, `a|b`
// or `a,b` stays a label.
#include <string>

namespace mubench {

/// XML text or attribute value: < > & ' " as entities; control characters
/// XML cannot hold (all below 0x20 but tab, LF, CR; DEL) as spaces.
std::string Xml(const std::string& text);
/// A markdown table cell: '|' escaped, < > & as entities, control characters
/// (line breaks included) as spaces.
std::string MdCell(const std::string& text);
/// Text for a terminal: control characters (escape sequences, line breaks,
/// DEL) as \xHH, so a label cannot move the cursor or recolour the screen.
std::string TerminalText(const std::string& text);
/// A CSV field (RFC 4180): control characters as spaces; a leading
/// apostrophe where the text starts with = + - @ and is not a number (a
/// spreadsheet would run it as a formula); quoted, with '"' doubled, when it
/// holds , or ".
std::string CsvField(const std::string& text);

}  // namespace mubench
