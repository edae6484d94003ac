#include "odocal/io/csv_scan.h"

#include <string>
#include <string_view>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "test_util/cli.h"

namespace odocal::internal {
namespace {

// Keeps what the scanner hands over; refuses the row on line 'refuse_line'
// (0: none) with "refused".
class RecordingVisitor : public CsvVisitor {
 public:
  bool OnHeader(const CsvTable& table,
                size_t max_rows,
                std::string* /*error*/) override {
    header = table.header;
    this->max_rows = max_rows;
    return true;
  }
  bool OnRow(const CsvTable& /*table*/,
             int line,
             const std::vector<std::string_view>& fields,
             std::string* error) override {
    if (line == refuse_line) {
      *error = "refused";
      return false;
    }
    lines.push_back(line);
    rows.emplace_back(fields.begin(), fields.end());
    return true;
  }
  bool OnEnd(const CsvTable& /*table*/, std::string* /*error*/) override {
    ended = true;
    return true;
  }

  int refuse_line = 0;
  std::vector<std::string> header;
  size_t max_rows = 0;
  std::vector<int> lines;
  std::vector<std::vector<std::string>> rows;
  bool ended = false;
};

// 100 000 rows of about 20 bytes: about 2 MB, so rows straddle the 1 MiB
// blocks; every field comes back as written, with its line number.
TEST(ScanCsvFile, ReadsRowsAcrossBlockBoundariesAsWritten) {
  const std::string path = testing::MakeTempDir("scan") + "/long.csv";
  std::string text = "a,b,c\r\n";
  constexpr int kRows = 100000;
  for (int i = 0; i < kRows; ++i) {
    text += std::to_string(i) + " , " + std::to_string(7 * i) + ",x" +
            std::to_string(i % 97) + (i % 2 == 0 ? "\n" : "\r\n");
  }
  testing::WriteText(path, text);
  RecordingVisitor visitor;
  CsvOptions options;
  options.count_rows = true;
  std::string error;
  ASSERT_TRUE(ScanCsvFile(path, options, &visitor, &error)) << error;
  EXPECT_TRUE(visitor.ended);
  EXPECT_EQ(visitor.header, (std::vector<std::string>{"a", "b", "c"}));
  // The bound is the number of line ends plus one.
  EXPECT_EQ(visitor.max_rows, static_cast<size_t>(kRows + 2));
  ASSERT_EQ(visitor.rows.size(), static_cast<size_t>(kRows));
  for (int i = 0; i < kRows; i += 997) {
    EXPECT_EQ(visitor.lines[i], i + 2);
    EXPECT_EQ(visitor.rows[i],
              (std::vector<std::string>{std::to_string(i),
                                        std::to_string(7 * i),
                                        "x" + std::to_string(i % 97)}));
  }
}

// A 3 MiB header line is longer than a block: the block grows to hold it.
TEST(ScanCsvFile, ReadsALineLongerThanABlock) {
  const std::string path = testing::MakeTempDir("scan") + "/wide.csv";
  const std::string wide(3 << 20, 'w');
  testing::WriteText(path, "t," + wide + "\n1,2\n");
  RecordingVisitor visitor;
  std::string error;
  ASSERT_TRUE(ScanCsvFile(path, CsvOptions{}, &visitor, &error)) << error;
  ASSERT_EQ(visitor.header.size(), 2u);
  EXPECT_EQ(visitor.header[1].size(), wide.size());
  EXPECT_EQ(visitor.rows, (std::vector<std::vector<std::string>>{{"1", "2"}}));
}

// The precedence of errors (io/csv_scan.h): binary data anywhere, then the
// structure of the lines, then what the visitor refuses.
TEST(ScanCsv, BinaryDataLaterInTheFileOutranksAnEarlierRaggedRow) {
  RecordingVisitor visitor;
  std::string error;
  EXPECT_FALSE(ScanCsv("a,b\n1\n2,3\n4,\x01\n", "f.csv", {}, &visitor, &error));
  EXPECT_EQ(error, "f.csv:4: byte 3: binary data (0x01), expected a text CSV");
}

TEST(ScanCsv, ARaggedRowLaterInTheFileOutranksARefusedRow) {
  RecordingVisitor visitor;
  visitor.refuse_line = 2;
  std::string error;
  EXPECT_FALSE(ScanCsv("a,b\n1,2\n3,4\n5\n", "f.csv", {}, &visitor, &error));
  EXPECT_EQ(error, "f.csv:4: b: missing (row has 1 fields, expected 2)");
  // Without the ragged row, the refusal is the error, and no later row is
  // handed over.
  RecordingVisitor second;
  second.refuse_line = 2;
  EXPECT_FALSE(ScanCsv("a,b\n1,2\n3,4\n", "f.csv", {}, &second, &error));
  EXPECT_EQ(error, "refused");
  EXPECT_TRUE(second.rows.empty());
  EXPECT_FALSE(second.ended);
}

TEST(ScanCsv, TrailingBlankLinesAreDroppedAndABlankLineBetweenRowsIsNot) {
  RecordingVisitor visitor;
  std::string error;
  EXPECT_TRUE(ScanCsv("a,b\n1,2\n \n\t\n", "f.csv", {}, &visitor, &error));
  EXPECT_EQ(visitor.rows.size(), 1u);
  RecordingVisitor between;
  EXPECT_FALSE(ScanCsv("a,b\n1,2\n\n\n3,4\n", "f.csv", {}, &between, &error));
  EXPECT_EQ(error, "f.csv:3: blank line between rows");
}

}  // namespace
}  // namespace odocal::internal
