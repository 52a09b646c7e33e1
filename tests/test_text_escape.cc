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

TEST(TextEscape, CsvFieldIsQuotedOnlyWhenItMustBe) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace mubench
