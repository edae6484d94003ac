// Tests of the strict CSV reader (io/csv.h) and its number parsers.
#include "odocal/io/csv.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace odocal {
namespace {

using internal::CsvOptions;
using internal::CsvTable;
using internal::ParseCsv;

TEST(ParseCsv, AcceptsCrlfTrailingBlankLinesAndSpacesAroundFields) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ParseCsv(
      "a, b\r\n1 ,2\r\n3,\t4\n\n\n", "f.csv", CsvOptions{}, &table, &error))
      << error;
  EXPECT_EQ(table.header, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1].fields, (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(table.rows[1].line, 3);
}

TEST(ParseCsv, RefusesBlankLinesBetweenRowsAndLoneCarriageReturns) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(ParseCsv("a\n1\n\n2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error, "f.csv:3: blank line between rows");
  EXPECT_FALSE(ParseCsv("a\n1\r2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error.rfind("f.csv:2: byte 2: binary data (0x0d)", 0), 0u) << error;
}

TEST(ParseCsv, NamesTheMissingAndTheExtraColumn) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(
      ParseCsv("x,y,z\n1,2,3\n1,2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error, "f.csv:3: z: missing (row has 2 fields, expected 3)");
  EXPECT_FALSE(ParseCsv("x,y\n1,2,3\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error,
            "f.csv:2: column 3: extra field (row has 3 fields, expected 2)");
}

TEST(ParseNumbers, AreStrict) {
  double value = 0.0;
  int64_t integer = 0;
  EXPECT_TRUE(internal::ParseFiniteDouble("-1.5e-3", &value));
  EXPECT_EQ(value, -1.5e-3);
  EXPECT_TRUE(internal::ParseFiniteDouble("+2", &value));
  EXPECT_EQ(value, 2.0);
  for (const char* bad : {"",
                          "+",
                          "-",
                          "1.5x",
                          "0x10",
                          "1,5",
                          " 1",
                          "nan",
                          "inf",
                          "-inf",
                          "1e999",
                          "+-1",
                          "++1",
                          "."}) {
    EXPECT_FALSE(internal::ParseFiniteDouble(bad, &value)) << bad;
  }
  EXPECT_TRUE(internal::ParseInt64("-9223372036854775808", &integer));
  EXPECT_EQ(integer, std::numeric_limits<int64_t>::min());
  EXPECT_TRUE(internal::ParseInt64("+17", &integer));
  EXPECT_EQ(integer, 17);
  for (const char* bad :
       {"", "12a", "1.0", "1e3", "9223372036854775808", "0x1", "--1", " 3"}) {
    EXPECT_FALSE(internal::ParseInt64(bad, &integer)) << bad;
  }
}

}  // namespace
}  // namespace odocal
