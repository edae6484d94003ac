#include "odocal/files.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::MakeTempDir;
using testing::ReadFile;

TEST(FormatDouble, WritesTheShortestTextThatReadsBack) {
  EXPECT_EQ(FormatDouble(0.385), "0.385");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatDouble(4.0), "4");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  EXPECT_EQ(FormatDouble(1e-7), "1e-07");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::infinity()), "inf");
}

TEST(FormatDouble, CountsUpToFifteenDigitsStayInPlainNotation) {
  EXPECT_EQ(FormatDouble(10000.0), "10000");
  EXPECT_EQ(FormatDouble(1e6), "1000000");
  EXPECT_EQ(FormatDouble(123456789012.0), "123456789012");
  EXPECT_EQ(FormatDouble(1e15), "1e+15");
}

TEST(FormatDouble, EveryDoubleReadsBackExactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    const double value = mantissa(rng) * std::pow(10.0, exponent(rng));
    const std::string text = FormatDouble(value);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    ASSERT_LE(text.size(), 24u) << text;
  }
}

TEST(WriteFilesAtomically, WritesEveryFileOrNone) {
  const std::string dir = MakeTempDir("files");
  std::string error;
  ASSERT_TRUE(WriteFilesAtomically(
      {{dir + "/a.txt", "alpha"}, {dir + "/b.txt", "beta"}}, &error))
      << error;
  EXPECT_EQ(ReadFile(dir + "/a.txt"), "alpha");
  EXPECT_EQ(ReadFile(dir + "/b.txt"), "beta");
  EXPECT_FALSE(WriteFilesAtomically(
      {{dir + "/a.txt", "new"}, {dir + "/missing/c.txt", "gamma"}}, &error));
  EXPECT_NE(error.find("missing/c.txt"), std::string::npos) << error;
  EXPECT_EQ(ReadFile(dir + "/a.txt"), "alpha");  // Untouched.
  EXPECT_TRUE(WriteFileAtomically(dir + "/a.txt", "new", nullptr));
  EXPECT_EQ(ReadFile(dir + "/a.txt"), "new");
  EXPECT_FALSE(WriteFileAtomically(dir + "/missing/d.txt", "x", nullptr));
}

}  // namespace
}  // namespace odocal
