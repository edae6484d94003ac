#include "odocal/files.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::FileExists;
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

TEST(WriteFilesAtomically, RestoresEarlierTargetsWhenTheLastRenameFails) {
  const std::string dir = MakeTempDir("files-rename");
  ASSERT_TRUE(WriteFileAtomically(dir + "/a.txt", "old", nullptr));
  // A directory as the last target: its temporary is written, its rename
  // fails (EISDIR) after a.txt and b.txt were renamed.
  ASSERT_EQ(::mkdir((dir + "/c").c_str(), 0755), 0);
  std::string error;
  EXPECT_FALSE(WriteFilesAtomically(
      {{dir + "/a.txt", "new"}, {dir + "/b.txt", "beta"}, {dir + "/c", "x"}},
      &error));
  EXPECT_NE(error.find("/c: cannot write"), std::string::npos) << error;
  EXPECT_EQ(ReadFile(dir + "/a.txt"), "old");
  EXPECT_FALSE(FileExists(dir + "/b.txt"));
}

TEST(AtomicFileWriter, StreamsAppendsAndRenamesOnlyAtCommit) {
  const std::string path = MakeTempDir("writer") + "/out.jsonl";
  std::string error;
  {
    AtomicFileWriter writer;
    ASSERT_TRUE(writer.Open(path, &error)) << error;
    EXPECT_FALSE(writer.streams());
    ASSERT_TRUE(writer.Append("{}\n", &error));
    EXPECT_FALSE(FileExists(path));  // Only the temporary so far.
    EXPECT_TRUE(FileExists(writer.temporary_path()));
    ASSERT_TRUE(writer.Append("[]\n", &error));
    ASSERT_TRUE(writer.Commit(&error)) << error;
  }
  EXPECT_EQ(ReadFile(path), "{}\n[]\n");
  std::string temporary;
  {
    AtomicFileWriter writer;  // Destroyed without Commit: aborted.
    ASSERT_TRUE(writer.Open(path, &error));
    ASSERT_TRUE(writer.Append("partial", &error));
    temporary = writer.temporary_path();
  }
  EXPECT_FALSE(FileExists(temporary));
  EXPECT_EQ(ReadFile(path), "{}\n[]\n");
}

// The writer buffers 256 KiB: content of several buffers, appended in
// pieces that straddle the buffer's edges, and reused for a second file,
// reads back byte for byte.
TEST(AtomicFileWriter, ContentLargerThanItsBufferReadsBackWhole) {
  const std::string dir = MakeTempDir("writer-large");
  std::mt19937 random(29);
  std::string expected;
  AtomicFileWriter writer;
  std::string error;
  for (const char* name : {"/a.jsonl", "/b.jsonl"}) {
    expected.clear();
    ASSERT_TRUE(writer.Open(dir + name, &error)) << error;
    while (expected.size() < (size_t{1} << 20)) {  // 4 buffers.
      std::string piece(1 + random() % 9000, ' ');
      for (char& c : piece) c = static_cast<char>('a' + random() % 26);
      ASSERT_TRUE(writer.Append(piece, &error)) << error;
      expected += piece;
    }
    ASSERT_TRUE(writer.Commit(&error)) << error;
    EXPECT_EQ(ReadFile(dir + name), expected) << name;
  }
}

TEST(AtomicFileWriter, NewFilesGetTheUmaskNotMode0600) {
  const std::string path = MakeTempDir("writer-mode") + "/out.txt";
  const mode_t previous = ::umask(022);
  const bool written = WriteFileAtomically(path, "x", nullptr);
  ::umask(previous);
  ASSERT_TRUE(written);
  struct stat info;
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
}

TEST(AtomicFileWriter, DevicesAreWrittenInPlace) {
  EXPECT_TRUE(IsStreamPath("-"));
  EXPECT_TRUE(IsStreamPath("/dev/null"));
  EXPECT_FALSE(IsStreamPath("/tmp"));
  std::string error;
  EXPECT_TRUE(WriteFileAtomically("/dev/null", "x", &error)) << error;
  struct stat info;
  ASSERT_EQ(::stat("/dev/null", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
  EXPECT_FALSE(WriteFileAtomically("/dev/full", "x", &error));
  EXPECT_NE(error.find("/dev/full: cannot write"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal
