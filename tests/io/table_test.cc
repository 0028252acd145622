#include "io/table.h"

#include <gtest/gtest.h>

namespace wingman::io {
namespace {

const Table kTable{{"scenario", "win"}, {{"2v1", "99"}, {"3v2", "<b>&"}}};

TEST(TableTest, MarkdownHasHeaderRuleAndRows) {
  EXPECT_EQ(MarkdownTable(kTable), "| scenario | win |\n|---|---|\n| 2v1 | 99 |\n| 3v2 | <b>& |\n");
}

TEST(TableTest, HtmlEscapesEveryCell) {
  EXPECT_EQ(HtmlTable(kTable),
            "<table>\n<thead><tr><th>scenario</th><th>win</th></tr></thead>\n<tbody>\n"
            "<tr><td>2v1</td><td>99</td></tr>\n<tr><td>3v2</td><td>&lt;b&gt;&amp;</td></tr>\n</tbody>\n</table>\n");
}

}  // namespace
}  // namespace wingman::io
