// Tests of the per-run logs (io/run_logs.h): counter unwrapping, and the
// encoder and trajectory readers on small hand-written files.
#include "odocal/io/run_logs.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/io/csv.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::WriteText;

// A 16-bit counter that wraps forward (left) and backward through zero
// (right): the unwrapped counts are the true ones, hand-written here.
TEST(ReadEncoderLog, UnwrapsCountersOfCounterBits) {
  const std::string dir = MakeTempDir("wrap-log");
  // True left: 65500, 65530, 65600, 70000, 60000; raw = true mod 65536.
  // True right: 20, 5, -10, -30000, 2000; raw = true mod 65536.
  WriteText(dir + "/a.csv",
            "t_s,left_ticks,right_ticks\n"
            "0,65500,20\n"
            "0.1,65530,5\n"
            "0.2,64,65526\n"
            "0.3,4464,35536\n"
            "0.4,60000,2000\n");
  std::vector<EncoderSample> log;
  std::string error;
  internal::RunLogOptions options;
  options.counter_bits = 16;
  ASSERT_TRUE(internal::ReadEncoderLog(
      dir + "/a.csv", options, &log, /*warnings=*/nullptr, &error))
      << error;
  const std::vector<int64_t> left = {65500, 65530, 65600, 70000, 60000};
  const std::vector<int64_t> right = {20, 5, -10, -30000, 2000};
  const std::vector<double> times_s = {0.0, 0.1, 0.2, 0.3, 0.4};
  ASSERT_EQ(log.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(log[k].left_ticks, left[k]) << k;
    EXPECT_EQ(log[k].right_ticks, right[k]) << k;
    EXPECT_EQ(log[k].t_s, times_s[k]) << k;
  }
}

TEST(UnwrapCounterDelta, MapsDeltasIntoTheHalfOpenSignedRange) {
  using internal::UnwrapCounterDelta;
  // 8 bits: deltas live in [-128, 128).
  EXPECT_EQ(UnwrapCounterDelta(0, 127, 8), 127);
  EXPECT_EQ(UnwrapCounterDelta(0, 128, 8), -128);
  EXPECT_EQ(UnwrapCounterDelta(200, 10, 8), 66);  // 10 + 256 - 200.
  EXPECT_EQ(UnwrapCounterDelta(10, 200, 8), -66);
  EXPECT_EQ(UnwrapCounterDelta(-5, 5, 8), 10);  // Signed raw values.
  // 64 bits: plain two's-complement wrap.
  const int64_t max = std::numeric_limits<int64_t>::max();
  const int64_t min = std::numeric_limits<int64_t>::min();
  EXPECT_EQ(UnwrapCounterDelta(max, min, 64), 1);
  EXPECT_EQ(UnwrapCounterDelta(min, max, 64), -1);
  // 63 bits: the largest non-trivial case.
  EXPECT_EQ(UnwrapCounterDelta(0, (int64_t{1} << 62), 63), -(int64_t{1} << 62));
}

TEST(ReadTrajectoryLog, ReadsPosesAndRefusesTimeThatDoesNotIncrease) {
  const std::string dir = MakeTempDir("trajectory");
  WriteText(dir + "/gt.csv", "t_s,x_m,y_m,yaw_rad\n0,0,0,0\n0.5,1.25,-2,0.1\n");
  std::vector<TrajectorySample> trajectory;
  std::string error;
  ASSERT_TRUE(internal::ReadTrajectoryLog(
      dir + "/gt.csv", {}, &trajectory, nullptr, &error))
      << error;
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[1].t_s, 0.5);
  EXPECT_EQ(trajectory[1].T_w_b.x_m, 1.25);
  EXPECT_EQ(trajectory[1].T_w_b.y_m, -2.0);
  EXPECT_EQ(trajectory[1].T_w_b.yaw_rad, 0.1);

  WriteText(dir + "/back.csv", "t_s,x_m,y_m,yaw_rad\n0,0,0,0\n0,1,0,0\n");
  EXPECT_FALSE(internal::ReadTrajectoryLog(
      dir + "/back.csv", {}, &trajectory, nullptr, &error));
  EXPECT_EQ(error,
            dir + "/back.csv:3: t_s: time does not increase (0 after 0)");
}

TEST(ReadEncoderLog, RefusesALogOfOneSample) {
  const std::string dir = MakeTempDir("one-sample");
  WriteText(dir + "/a.csv", "t_s,left_ticks,right_ticks\n0,1,2\n");
  std::vector<EncoderSample> log;
  std::string error;
  EXPECT_FALSE(
      internal::ReadEncoderLog(dir + "/a.csv", {}, &log, nullptr, &error));
  EXPECT_EQ(error, dir + "/a.csv:3: t_s: 1 samples, a log needs at least 2");
}

}  // namespace
}  // namespace odocal

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::WriteText;

TEST(ReadEncoderLog, MatchesColumnsByNameAndWarnsOnceAboutUnknownOnes) {
  const std::string dir = MakeTempDir("any-order");
  WriteText(dir + "/a.csv",
            "right_ticks,battery_v,t_s,left_ticks,note\n"
            "5,12.1,0,7,start\n"
            "9,12.0,0.1,8,\n");
  std::vector<EncoderSample> log;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(
      internal::ReadEncoderLog(dir + "/a.csv", {}, &log, &warnings, &error))
      << error;
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[1].t_s, 0.1);
  EXPECT_EQ(log[1].left_ticks, 8);
  EXPECT_EQ(log[1].right_ticks, 9);
  EXPECT_EQ(warnings,
            (std::vector<std::string>{
                dir + "/a.csv:1: header: unknown columns \"battery_v\", "
                      "\"note\" ignored"}));
}

// CONTRACT: encoders may log wheel angles (t_s,left_rad,right_rad), as ROS
// JointState gives them. A turn of the wheel (2 pi rad) is counts_per_rev
// counts; angles are rounded to the nearest count.
TEST(ReadEncoderLog, ConvertsWheelAnglesToCountsWithCountsPerRev) {
  const std::string dir = MakeTempDir("radians");
  WriteText(dir + "/a.csv",
            "t_s,left_rad,right_rad\n"
            "0,0,0\n"
            "0.1,6.283185307179586,-3.141592653589793\n"
            "0.2,12.566370614359172,0.000314\n");
  internal::RunLogOptions options;
  options.counts_per_rev = 10000.0;
  options.counter_bits = 16;  // Angles never wrap: 20000 > 2^15 stays.
  std::vector<EncoderSample> log;
  std::string error;
  ASSERT_TRUE(
      internal::ReadEncoderLog(dir + "/a.csv", options, &log, nullptr, &error))
      << error;
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[1].left_ticks, 10000);   // One turn.
  EXPECT_EQ(log[1].right_ticks, -5000);  // Half a turn backwards.
  EXPECT_EQ(log[2].left_ticks, 20000);
  // 0.000314 rad = 0.4997 counts: rounds to 0.
  EXPECT_EQ(log[2].right_ticks, 0);

  WriteText(dir + "/huge.csv", "t_s,left_rad,right_rad\n0,0,0\n0.1,1e300,0\n");
  EXPECT_FALSE(internal::ReadEncoderLog(
      dir + "/huge.csv", options, &log, nullptr, &error));
  EXPECT_EQ(error.rfind(dir + "/huge.csv:3: left_rad: out of range once "
                              "converted to counts",
                        0),
            0u)
      << error;
}

TEST(ReadTrajectoryLog, MatchesColumnsByName) {
  const std::string dir = MakeTempDir("gt-order");
  WriteText(dir + "/gt.csv", "yaw_rad,y_m,x_m,t_s\n0,0,0,0\n0.3,2,1,0.5\n");
  std::vector<TrajectorySample> trajectory;
  std::string error;
  ASSERT_TRUE(internal::ReadTrajectoryLog(
      dir + "/gt.csv", {}, &trajectory, nullptr, &error))
      << error;
  ASSERT_EQ(trajectory.size(), 2u);
  EXPECT_EQ(trajectory[1].t_s, 0.5);
  EXPECT_EQ(trajectory[1].T_w_b.x_m, 1.0);
  EXPECT_EQ(trajectory[1].T_w_b.y_m, 2.0);
  EXPECT_EQ(trajectory[1].T_w_b.yaw_rad, 0.3);
}

// The size is checked before reading: a sparse file of 256 MiB + 1 byte (no
// disk space used) is refused at once.
TEST(ReadEncoderLog, RefusesAFileAboveTheSizeLimitFromItsSize) {
  const std::string path = MakeTempDir("huge-csv") + "/a.csv";
  WriteText(path, "t_s,left_ticks,right_ticks\n");
  std::filesystem::resize_file(path, internal::kMaxCsvBytes + 1);
  std::vector<EncoderSample> log;
  std::string error;
  EXPECT_FALSE(internal::ReadEncoderLog(path, {}, &log, nullptr, &error));
  EXPECT_EQ(error,
            path + ": file too large (268435457 bytes; the limit is 256 MiB)");
}

// Rows of three numbers are parsed as they are split (EncoderLogReader's
// fast path), any other row field by field: both give the values written
// here by hand, in any column order, through CR LF ends, blanks, '+' and
// exponents, and the same errors at the same lines.
TEST(ReadEncoderLog, ReadsPlainAndUnusualRowsAlike) {
  const std::string dir = MakeTempDir("row-forms");
  WriteText(dir + "/a.csv",
            "right_ticks,t_s,left_ticks\r\n"
            "-3,0,4\r\n"
            "5, 0.1 ,6\r\n"
            "+7,2e-1,8\r\n"
            "9,0.30000000000000004,-10\r\n"
            "11,\t0.4,12\r\n");
  std::vector<EncoderSample> log;
  std::string error;
  ASSERT_TRUE(
      internal::ReadEncoderLog(dir + "/a.csv", {}, &log, nullptr, &error))
      << error;
  const std::vector<double> times_s = {0.0, 0.1, 0.2, 0.30000000000000004, 0.4};
  const std::vector<int64_t> left = {4, 6, 8, -10, 12};
  const std::vector<int64_t> right = {-3, 5, 7, 9, 11};
  ASSERT_EQ(log.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(log[k].t_s, times_s[k]) << k;
    EXPECT_EQ(log[k].left_ticks, left[k]) << k;
    EXPECT_EQ(log[k].right_ticks, right[k]) << k;
  }

  // Each line: a file of a good row and then one bad row; the error names
  // the bad line, as the field-by-field reading always did.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0.1,1,2,3", "3: column 4: extra field (row has 4 fields, expected 3)"},
      {"0.1,1", "3: right_ticks: missing (row has 2 fields, expected 3)"},
      {"0.1,1,x", "3: right_ticks: expected an integer, got \"x\""},
      {"nan,1,2", "3: t_s: expected a finite number, got \"nan\""},
      {"0,1,2", "3: t_s: time does not increase (0 after 0)"},
      {"0.1,9223372036854775807,2",
       "3: left_ticks/right_ticks: count jumps beyond the int64 range"}};
  for (const auto& [row, message] : cases) {
    WriteText(dir + "/b.csv",
              "t_s,left_ticks,right_ticks\n0,-5,0\n" + row + "\n");
    EXPECT_FALSE(
        internal::ReadEncoderLog(dir + "/b.csv", {}, &log, nullptr, &error))
        << row;
    EXPECT_EQ(error, dir + "/b.csv:" + message) << row;
  }
}

// What ReadEncoderLog gives for one file: the outcome, the error, and the
// samples' bits.
struct EncoderRead {
  bool ok = false;
  std::string error;
  std::vector<std::array<uint64_t, 3>> samples;
};

EncoderRead ReadEncoderBits(const std::string& path,
                            const internal::RunLogOptions& options) {
  EncoderRead read;
  std::vector<EncoderSample> log;
  read.ok = internal::ReadEncoderLog(path, options, &log, nullptr, &read.error);
  for (const EncoderSample& sample : log) {
    std::array<uint64_t, 3> bits{};
    std::memcpy(&bits[0], &sample.t_s, sizeof(double));
    bits[1] = static_cast<uint64_t>(sample.left_ticks);
    bits[2] = static_cast<uint64_t>(sample.right_ticks);
    read.samples.push_back(bits);
  }
  return read;
}

// 'text' with every "\n" written as "\r\n".
std::string WithCrLf(const std::string& text) {
  std::string crlf;
  for (const char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  return crlf;
}

// 'text' with a blank after the first field of every line but the header.
std::string WithBlanks(const std::string& text) {
  std::string blanked;
  bool header = true;
  bool first_comma = true;
  for (const char c : text) {
    if (c == ',' && first_comma && !header) {
      blanked += ' ';
      first_comma = false;
    }
    if (c == '\n') {
      header = false;
      first_comma = true;
    }
    blanked += c;
  }
  return blanked;
}

// 'text' with the fields of every line of three rotated 'by' places to the
// right ("a,b,c" by 1: "c,a,b").
std::string Rotated(const std::string& text, int by) {
  std::string rotated;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    const size_t first = line.find(',');
    const size_t second =
        first == std::string::npos ? first : line.find(',', first + 1);
    if (second == std::string::npos ||
        line.find(',', second + 1) != std::string::npos) {
      rotated += line;
    } else {
      std::string fields[3] = {line.substr(0, first),
                               line.substr(first + 1, second - first - 1),
                               line.substr(second + 1)};
      for (int i = 0; i < 3; ++i) {
        rotated += (i > 0 ? "," : "") + fields[(i + 3 - by) % 3];
      }
    }
    if (end < text.size()) rotated += '\n';
    start = end + 1;
  }
  return rotated;
}

// The rows of a window go to EncoderLogReader::OnLines as runs, any other
// line through OnLine (a CR LF file has no runs) or OnRow (a blank around a
// field): a log of 'rows' rows of 10 Hz times ("%.17g",
// 0.30000000000000004) and random counts, with 'odd' lines put in before
// row 'at', read as written, with CR LF ends and with a blank in every row,
// gives the same samples to the bit or the same error, whose text contains
// 'expected' (hand-written, "" for none); when it reads, so does a short
// log with t_s in the second or the last column.
void ExpectSameReadOnEveryPath(const std::string& dir,
                               int rows,
                               int at,
                               const std::string& odd,
                               const internal::RunLogOptions& options,
                               const std::string& expected,
                               bool final_newline = true) {
  std::mt19937_64 random(static_cast<uint64_t>(rows + at));
  std::string text = "t_s,left_ticks,right_ticks\n";
  double t_s = 0.0;
  int64_t left = 1000;
  for (int row = 0; row < rows; ++row) {
    if (row == at) text += odd;
    char time[32];
    std::snprintf(time, sizeof(time), "%.17g", t_s);
    text += std::string(time) + "," + std::to_string(left) + "," +
            std::to_string(static_cast<int64_t>(random() % 2000000) - 1000000) +
            "\n";
    t_s += 0.1;
    left += static_cast<int64_t>(random() % 900);
    if (options.counter_bits == 16) left %= 65536;
  }
  if (at >= rows) text += odd;
  if (!final_newline) text.pop_back();
  const std::string path = dir + "/log.csv";
  WriteText(path, text);
  const EncoderRead plain = ReadEncoderBits(path, options);
  WriteText(path, WithCrLf(text));
  const EncoderRead crlf = ReadEncoderBits(path, options);
  WriteText(path, WithBlanks(text));
  const EncoderRead blanks = ReadEncoderBits(path, options);
  SCOPED_TRACE("odd lines \"" + odd + "\" before row " + std::to_string(at));
  EXPECT_EQ(plain.ok, expected.empty());
  EXPECT_NE(plain.error.find(expected), std::string::npos) << plain.error;
  for (const EncoderRead* other : {&crlf, &blanks}) {
    EXPECT_EQ(other->ok, plain.ok);
    EXPECT_EQ(other->error, plain.error);
    EXPECT_TRUE(other->samples == plain.samples);
  }
  for (const int by : {1, 2}) {
    if (!plain.ok || rows > 1000) break;
    WriteText(path, Rotated(text, by));
    const EncoderRead rotated = ReadEncoderBits(path, options);
    EXPECT_TRUE(rotated.ok) << rotated.error;
    EXPECT_TRUE(rotated.samples == plain.samples) << by;
  }
  if (expected.empty()) {
    EXPECT_GE(plain.samples.size(), static_cast<size_t>(rows));
  }
}

TEST(ReadEncoderLog, RunsOfRowsReadAsOneRowAtATime) {
  const std::string dir = MakeTempDir("row-runs");
  const internal::RunLogOptions plain;
  internal::RunLogOptions wrapping;
  wrapping.counter_bits = 16;
  internal::RunLogOptions wide;
  wide.counter_bits = 64;
  constexpr int kRows = 300;
  // At the start (the first row is line 2), in the middle, at the end.
  for (const int at : {0, 150, kRows}) {
    const std::string line = std::to_string(at + 2) + ": ";
    ExpectSameReadOnEveryPath(dir, kRows, at, "", plain, "");
    ExpectSameReadOnEveryPath(dir, kRows, at, "", wrapping, "");
    // Other forms of numbers that are read (from_chars, OnRow).
    ExpectSameReadOnEveryPath(
        dir,
        kRows,
        at,
        "1e9,+5,-1000000000000000000\n",
        plain,
        at == kRows ? "" : "t_s: time does not increase (");
    ExpectSameReadOnEveryPath(
        dir,
        kRows,
        at,
        "-0.5, 7 ,1\n",
        plain,
        at == 0 ? "" : line + "t_s: time does not increase (-0.5 after ");
    ExpectSameReadOnEveryPath(
        dir,
        kRows,
        at,
        "0.5,1,x\n",
        plain,
        line + "right_ticks: expected an integer, got \"x\"");
    ExpectSameReadOnEveryPath(dir,
                              kRows,
                              at,
                              "0.5,1\n",
                              plain,
                              line + "right_ticks: missing (row has 2");
    ExpectSameReadOnEveryPath(
        dir, kRows, at, "0.5,1,2,3\n", plain, line + "column 4: extra field");
    ExpectSameReadOnEveryPath(dir,
                              kRows,
                              at,
                              "nan,1,2\n",
                              plain,
                              line + "t_s: expected a finite number");
    ExpectSameReadOnEveryPath(dir,
                              kRows,
                              at,
                              "0.5,1,9223372036854775808\n",
                              plain,
                              line + "right_ticks: expected an integer");
    ExpectSameReadOnEveryPath(dir,
                              kRows,
                              at,
                              "\n",
                              plain,
                              at == kRows ? "" : "blank line between rows");
    ExpectSameReadOnEveryPath(
        dir,
        kRows,
        at,
        "1e6,-9223372036854775807,0\n1e7,9223372036854775807,0\n",
        plain,
        // From a left count of 1000 or more the first odd line jumps too.
        std::to_string(at == 0 ? 3 : at + 2) +
            ": left_ticks/right_ticks: count jumps beyond the int64 range");
    ExpectSameReadOnEveryPath(
        dir,
        kRows,
        at,
        "1e6,9223372036854775807,0\n1e7,-9223372036854775808,0\n",
        wide,
        std::to_string(at + 3) +
            ": left_ticks/right_ticks: unwrapped count overflows int64");
  }
  ExpectSameReadOnEveryPath(dir, kRows, kRows, "\n\n", plain, "");
  ExpectSameReadOnEveryPath(dir,
                            kRows,
                            kRows,
                            "",
                            plain,
                            "",
                            /*final_newline=*/false);
  ExpectSameReadOnEveryPath(dir,
                            kRows,
                            kRows,
                            "99,1,x\n",
                            plain,
                            "302: right_ticks: expected an integer",
                            /*final_newline=*/false);
  // 42 000 rows, about 1.2 MB: the runs end at the 1 MiB block boundary,
  // where the rest of a line is read with the next block.
  ExpectSameReadOnEveryPath(dir,
                            42000,
                            41000,
                            "0.5,1,x\n",
                            plain,
                            "41002: right_ticks: expected an integer");
}

}  // namespace
}  // namespace odocal
