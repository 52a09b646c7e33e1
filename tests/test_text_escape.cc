// Escaping of untrusted text where it lands (core/text_escape.h).
#include <gtest/gtest.h>

#include "core/text_escape.h"

namespace mubench {
namespace {

TEST(TextEscape, XmlKeepsAMarkupLabelALabel) {
  EXPECT_EQ(Xml("<script>a&'\"</script>"), "&lt;script&gt;a&amp;&apos;&quot;&lt;/script&gt;");
  EXPECT_EQ(Xml("../x"), "../x");
}

TEST(TextEscape, MarkdownCellStaysOneCell) {
  EXPECT_EQ(MdCell("a|b\nc<d>"), "a\\|b c&lt;d&gt;");
}

TEST(TextEscape, XmlDropsTheControlCharactersXmlCannotHold) {
  EXPECT_EQ(Xml(std::string("a\x01") + "b\x1b" + "c"), "a b c");
  EXPECT_EQ(Xml("tab\tline\n"), "tab\tline\n");
}

TEST(TextEscape, TerminalTextCannotDriveTheTerminal) {
  EXPECT_EQ(TerminalText("lm"), "lm");
  EXPECT_EQ(TerminalText("a\x1b[2Jb"), "a\\x1b[2Jb");
  EXPECT_EQ(TerminalText("x\ny\rz\x7f"), "x\\x0ay\\x0dz\\x7f");
  EXPECT_EQ(TerminalText("<script>,../x"), "<script>,../x");  // printable text stays as it is
}

TEST(TextEscape, CsvFieldIsQuotedOnlyWhenItMustBe) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "two lines");  // one line of text: control characters as spaces
}

TEST(TextEscape, CsvFieldIsNoFormulaAndNoTerminalEscape) {
  // OWASP's CSV injection: a cell starting with = + - @ is a formula in a spreadsheet.
  EXPECT_EQ(CsvField("=HYPERLINK(\"http://evil\")"), "\"'=HYPERLINK(\"\"http://evil\"\")\"");
  EXPECT_EQ(CsvField("+1+1"), "'+1+1");
  EXPECT_EQ(CsvField("-x"), "'-x");
  EXPECT_EQ(CsvField("@SUM(A1)"), "'@SUM(A1)");
  // Numbers stay numbers.
  EXPECT_EQ(CsvField("-0.25"), "-0.25");
  // A terminal escape is no escape.
  EXPECT_EQ(CsvField("a\x1b[31mred"), "a [31mred");
}

}  // namespace
}  // namespace mubench
