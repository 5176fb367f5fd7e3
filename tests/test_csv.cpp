// CSV tables: RFC 4180 quoting, line ends, a BOM, and errors that name the line.
#include <gtest/gtest.h>

#include <string>

#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"

namespace mm {
namespace {

TEST(Csv, QuotesLineEndsAndBlankLines) {
  const DataTable t = parse_csv(
      "\xEF\xBB\xBF city , income,\"age, median\",flag\r\nPrague,30,40,x\nBrno,10,35,\"say \"\"hi\"\"\"\n\n"
      "\"Ostrava,\nCZ\",20,45,z",
      "t.csv");
  EXPECT_EQ(t.source, "t.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"city", "income", "age, median", "flag"}));
  ASSERT_EQ(t.records.size(), 3u);
  EXPECT_EQ(t.records[1][3], "say \"hi\"");
  EXPECT_EQ(t.records[2][0], "Ostrava,\nCZ");       // a quoted cell may hold a line end
  EXPECT_EQ(t.records[2][3], "z");                  // the last line needs no line end
  EXPECT_EQ(t.lines, (std::vector<int>{2, 3, 5}));  // where each record starts, for messages
}

TEST(Csv, ErrorsNameTheFileAndLine) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_csv(text, "bad.csv");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("a,b\n1,2\n1\n"), "bad.csv:3: 1 cells, the header has 2");
  EXPECT_EQ(message("a,b\n\"1,2\n"), "bad.csv:2: unterminated quoted cell");
  EXPECT_EQ(message("a,b\n\"1\n\n2\"\n"), "bad.csv:2: 1 cells, the header has 2");  // where the record starts
  EXPECT_EQ(message(""), "bad.csv: empty table (no header line)");
  EXPECT_THROW((void)read_csv("/nonexistent/table.csv"), IoError);
}

}  // namespace
}  // namespace mm
