// Tests of the strict CSV reader (io/csv.h) and its number parsers.
#include "odocal/io/csv.h"

#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/io/csv_number.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using internal::CsvOptions;
using internal::CsvTable;
using internal::ParseCsv;

// ReadBoundedFile reads a file in one read when fstat's size is right; a
// file with more than its size (one that grew while read, or a /proc file,
// whose stat says 0 bytes: proc(5)) is read on to its end and refused past
// the limit: "file too large (more than ...)".
TEST(ReadBoundedFile, ReadsPastTheStatSizeToTheEndAndRefusesPastTheLimit) {
  const std::string dir = testing::MakeTempDir("bounded");
  const std::string text = std::string(70000, 'a') + "end\n";
  std::ofstream(dir + "/text", std::ios::binary) << text;
  std::ofstream(dir + "/empty", std::ios::binary);
  std::string content = "stale";
  std::string error;
  ASSERT_TRUE(
      internal::ReadBoundedFile(dir + "/text", 1 << 20, &content, &error))
      << error;
  EXPECT_EQ(content, text);
  ASSERT_TRUE(
      internal::ReadBoundedFile(dir + "/empty", 1 << 20, &content, &error))
      << error;
  EXPECT_EQ(content, "");
  const std::string proc = "/proc/self/status";
  struct stat info;
  if (::stat(proc.c_str(), &info) != 0 || info.st_size != 0) {
    GTEST_SKIP() << "no /proc whose files stat as 0 bytes";
  }
  ASSERT_TRUE(internal::ReadBoundedFile(proc, 1 << 20, &content, &error))
      << error;
  // proc(5): status starts with the Name: line and has a Pid: line.
  EXPECT_EQ(content.rfind("Name:\t", 0), 0u) << content;
  EXPECT_NE(content.find("\nPid:\t"), std::string::npos) << content;
  EXPECT_EQ(content.back(), '\n');
  EXPECT_FALSE(internal::ReadBoundedFile(proc, 100, &content, &error));
  EXPECT_EQ(error, proc + ": file too large (more than 100 bytes)");
}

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
  EXPECT_EQ(error,
            "f.csv:2: byte 2: a line ends in CR alone (classic Mac line "
            "ends); odocal reads lines ended by LF or CR LF");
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

// std::from_chars on the whole of 'text', the reference of the parsers
// below; a leading '+' (which from_chars refuses) is skipped, "+-" is not.
template <typename T>
struct FromCharsReference {
  bool ok = false;            // The whole text is one number.
  bool out_of_range = false;  // The whole text is a number out of range.
  T value = T();
};

template <typename T>
FromCharsReference<T> ReferenceParse(const std::string& text) {
  const char* begin =
      text.data() +
      (text.rfind("+", 0) == 0 && text.rfind("+-", 0) != 0 ? 1 : 0);
  const char* end = text.data() + text.size();
  FromCharsReference<T> out;
  const auto result = std::from_chars(begin, end, out.value);
  out.ok = result.ec == std::errc() && result.ptr == end;
  out.out_of_range =
      result.ec == std::errc::result_out_of_range && result.ptr == end;
  return out;
}

// ParseInt64 reads short counts digit by digit (issue 29): it agrees with
// std::from_chars (the reference) on every length of digits up to 20, with
// and without a sign, leading zeros, the int64 limits and non-digits.
TEST(ParseInt64, AgreesWithFromCharsOnEveryLengthAndSign) {
  std::mt19937_64 random(29);
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "-",
                                    "007",
                                    "-007",
                                    "9223372036854775807",
                                    "-9223372036854775808",
                                    "9223372036854775808",
                                    "999999999999999999",
                                    "-999999999999999999",
                                    "1/",
                                    "1:",
                                    "12 ",
                                    "1-2",
                                    "+5",
                                    "+-5",
                                    // The first non-digit just below '0',
                                    // above '9' or not ASCII, late.
                                    "1234567/",
                                    "123:45678",
                                    "12345678\xff"
                                    "9",
                                    "1\x80"
                                    "2345678",
                                    "-1234567\xb0",
                                    "12345678901234567:"};
  for (int length = 1; length <= 20; ++length) {
    for (int k = 0; k < 20; ++k) {
      std::string digits;
      for (int i = 0; i < length; ++i) digits += char('0' + random() % 10);
      texts.push_back(digits);
      texts.push_back("-" + digits);
    }
  }
  for (const std::string& text : texts) {
    const FromCharsReference<int64_t> reference = ReferenceParse<int64_t>(text);
    int64_t got = 0;
    bool out_of_range = false;
    EXPECT_EQ(internal::ParseInt64(text, &got, &out_of_range), reference.ok)
        << text;
    if (reference.ok) {
      EXPECT_EQ(got, reference.value) << text;
    }
    EXPECT_EQ(out_of_range, reference.out_of_range) << text;
  }
}

}  // namespace
}  // namespace odocal

namespace odocal {
namespace {

using internal::CsvFiniteDouble;
using internal::CsvInt64;
using internal::CsvOptions;
using internal::CsvTable;
using internal::ParseCsv;

TEST(ParseCsv, AcceptsAUtf8ByteOrderMarkBeforeTheHeader) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(
      ParseCsv("\xef\xbb\xbf"
               "a,b\n1,2\n",
               "f.csv",
               CsvOptions{},
               &table,
               &error))
      << error;
  EXPECT_EQ(table.header, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(table.rows.size(), 1u);
}

TEST(ParseCsv, SaysWhichForeignSeparatorAFileUses) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(ParseCsv("a\tb\n1\t2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error,
            "f.csv:1: fields are separated by tabs; odocal reads "
            "comma-separated values");
  EXPECT_FALSE(ParseCsv("a;b\n1;2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error,
            "f.csv:1: fields are separated by semicolons; odocal reads "
            "comma-separated values");
  // Headerless files with several expected columns are checked too.
  CsvOptions six;
  six.has_header = false;
  six.expected_columns = 6;
  EXPECT_FALSE(ParseCsv("0;1;2;3;4;5\n", "r.csv", six, &table, &error));
  EXPECT_EQ(error.rfind("r.csv:1: fields are separated by semicolons", 0), 0u)
      << error;
}

TEST(ParseCsv, RefusesACommentOrBlankLineBeforeTheHeaderWithItsOwnMessage) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(
      ParseCsv("# log\na\n1\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error.rfind("f.csv:1: comment line before the header", 0), 0u)
      << error;
  EXPECT_FALSE(ParseCsv(" \na\n1\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error.rfind("f.csv:1: blank line before the header", 0), 0u)
      << error;
  // Where comments are allowed (noise tables) they are still skipped.
  CsvOptions comments;
  comments.skip_comments_and_blank_lines = true;
  EXPECT_TRUE(ParseCsv("# log\n\na\n1\n", "f.csv", comments, &table, &error))
      << error;
  EXPECT_EQ(table.header_line, 3);
}

TEST(CsvFields, CallANumberBeyondTheTypesRangeOutOfRange) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ParseCsv("t_s,n\n1e400,9223372036854775808\n-1e-400,x\n",
                       "f.csv",
                       CsvOptions{},
                       &table,
                       &error))
      << error;
  double value = 0.0;
  int64_t integer = 0;
  EXPECT_FALSE(CsvFiniteDouble(table, table.rows[0], 0, "t_s", &value, &error));
  EXPECT_EQ(error,
            "f.csv:2: t_s: number out of range of a double, got \"1e400\"");
  EXPECT_FALSE(CsvFiniteDouble(table, table.rows[1], 0, "t_s", &value, &error));
  EXPECT_EQ(error,
            "f.csv:3: t_s: number out of range of a double, got \"-1e-400\"");
  EXPECT_FALSE(CsvInt64(table, table.rows[0], 1, "n", &integer, &error));
  EXPECT_EQ(error,
            "f.csv:2: n: expected an integer, got \"9223372036854775808\" "
            "(out of range of int64)");
  EXPECT_FALSE(CsvInt64(table, table.rows[1], 1, "n", &integer, &error));
  EXPECT_EQ(error, "f.csv:3: n: expected an integer, got \"x\"");
  // A table of a file outside the dataset quotes nothing of it.
  table.show_excerpts = false;
  EXPECT_FALSE(CsvInt64(table, table.rows[1], 1, "n", &integer, &error));
  EXPECT_EQ(error, "f.csv:3: n: expected an integer, got (text not shown)");
}

TEST(FindCsvColumns, MatchesByNameInAnyOrderAndListsUnknownColumns) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ParseCsv(
      "note,c,a,extra\nx,3,1,y\n", "f.csv", CsvOptions{}, &table, &error));
  std::vector<int> columns;
  std::vector<std::string> unknown;
  ASSERT_TRUE(internal::FindCsvColumns(
      table, {"a", "b", "c"}, &columns, &unknown, &error))
      << error;
  EXPECT_EQ(columns, (std::vector<int>{2, -1, 1}));
  EXPECT_EQ(unknown, (std::vector<std::string>{"note", "extra"}));
  EXPECT_EQ(internal::UnknownColumnsWarning(table, unknown),
            "f.csv:1: header: unknown columns \"note\", \"extra\" ignored");
  EXPECT_EQ(internal::UnknownColumnsWarning(
                table, {"a", "b", "c", "d", "e", "f", "g"}),
            "f.csv:1: header: unknown columns \"a\", \"b\", \"c\", \"d\", "
            "\"e\" and 2 more ignored");
  ASSERT_TRUE(
      ParseCsv("a,b,a\n1,2,3\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_FALSE(
      internal::FindCsvColumns(table, {"a", "b"}, &columns, &unknown, &error));
  EXPECT_EQ(error, "f.csv:1: header: column 3 \"a\" repeats column 1");
}

// ParseDouble reads "[-]digits[.digits]" of at most 19 digits, exact in a
// double, itself (m / 10^k, one rounding); std::from_chars is the reference
// for every text: random decimals of 1 to 21 digits with the point
// anywhere, signs, leading zeros, the 2^53 and 10^22 limits, the forms that
// go to from_chars ("1.", ".5", exponents, '+') and non-numbers.
TEST(ParseDouble, AgreesWithFromCharsOnShortAndLongDecimals) {
  std::mt19937_64 random(2929);
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "0.0",
                                    "-0.0",
                                    "00.10",
                                    "1.",
                                    ".5",
                                    "-.5",
                                    "1e3",
                                    "+2",
                                    "+-2",
                                    "1.5.",
                                    "1..5",
                                    "-",
                                    ".",
                                    "",
                                    "0.1x",
                                    "1,5",
                                    " 1",
                                    "1 ",
                                    "nan",
                                    "inf",
                                    "9007199254740992",
                                    "9007199254740993",
                                    "-9007199254740993",
                                    "0.9007199254740993",
                                    "1.0000000000000000000000",
                                    "0.0000000000000000000001",
                                    "0.00000000000000000000001",
                                    "19.900000000000002",
                                    "0.30000000000000004",
                                    "1234567890123456789",
                                    "12345678901234567890"};
  for (int length = 1; length <= 21; ++length) {
    for (int k = 0; k < 30; ++k) {
      std::string digits;
      for (int i = 0; i < length; ++i) digits += char('0' + random() % 10);
      const size_t point = random() % (digits.size() + 1);
      std::string decimal = digits;
      if (point > 0 && point < digits.size()) decimal.insert(point, ".");
      texts.push_back(decimal);
      texts.push_back("-" + decimal);
    }
  }
  for (const std::string& text : texts) {
    const FromCharsReference<double> reference = ReferenceParse<double>(text);
    const double expected = reference.value;
    double got = 0.0;
    EXPECT_EQ(internal::ParseDouble(text, &got), reference.ok) << text;
    if (reference.ok) {
      // The same double, sign of zero included.
      EXPECT_EQ(std::signbit(got), std::signbit(expected)) << text;
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(got)) << text;
      } else {
        EXPECT_EQ(got, expected) << text;
      }
    }
  }
}

// The field parsers of the encoder rows stop at the field's ',' and read it
// as ParseDouble / ParseInt64 read the field alone; null for no number.
TEST(ParseDoubleField, ReadsUpToTheCommaAsTheWholeFieldWouldBeRead) {
  const std::string row = "0.1,-42,1e-3,+7, 8,9 ,x,";
  const char* const end = row.data() + row.size();
  double t = 0.0;
  int64_t count = 0;
  const char* p = internal::ParseDoubleField(row.data(), end, &t);
  ASSERT_EQ(p, row.data() + 3);
  EXPECT_EQ(t, 0.1);
  p = internal::ParseInt64Field(p + 1, end, &count);
  ASSERT_EQ(p, row.data() + 7);
  EXPECT_EQ(count, -42);
  p = internal::ParseDoubleField(p + 1, end, &t);  // Through from_chars.
  ASSERT_EQ(p, row.data() + 12);
  EXPECT_EQ(t, 1e-3);
  p = internal::ParseInt64Field(p + 1, end, &count);  // '+': from_chars.
  ASSERT_EQ(p, row.data() + 15);
  EXPECT_EQ(count, 7);
  // Blanks around a field, text, an empty field: no number.
  EXPECT_EQ(internal::ParseInt64Field(p + 1, end, &count), nullptr);
  EXPECT_EQ(internal::ParseInt64Field(row.data() + 19, end, &count), nullptr);
  EXPECT_EQ(internal::ParseDoubleField(row.data() + 22, end, &t), nullptr);
  EXPECT_EQ(internal::ParseDoubleField(row.data() + 21, end, &t), nullptr);
  EXPECT_EQ(internal::ParseDoubleField(end, end, &t), nullptr);
  // The last field ends at 'end'.
  const std::string last = "123";
  EXPECT_EQ(
      internal::ParseInt64Field(last.data(), last.data() + last.size(), &count),
      last.data() + last.size());
  EXPECT_EQ(count, 123);
}

}  // namespace
}  // namespace odocal
