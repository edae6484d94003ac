// OpenInputFile / ReadInputFile (odocal/files.h): the one open of user files.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/files.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;
using testing::MakeTempDir;

// A FIFO without a writer: a blocking open would wait forever for one. The
// open is non-blocking and fstat refuses it (this test would hang, not
// fail, without that: ctest's timeout catches it).
TEST(OpenInputFile, RefusesAFifoWithoutBlocking) {
  const std::string fifo = MakeTempDir("input-file") + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string content;
  std::string error;
  EXPECT_FALSE(ReadInputFile(fifo, 1 << 20, &content, &error));
  EXPECT_EQ(error, fifo + ": cannot open file: not a regular file (a FIFO)");
  InputFile file;
  EXPECT_FALSE(
      OpenInputFile(fifo, 1 << 20, /*directory_allowed=*/true, &file, &error));
  EXPECT_EQ(file.fd, -1);
}

// /dev/zero never ends: refused from fstat before a byte is read.
TEST(OpenInputFile, RefusesADevice) {
  std::string content;
  std::string error;
  EXPECT_FALSE(ReadInputFile("/dev/zero", 1 << 20, &content, &error));
  EXPECT_EQ(error,
            "/dev/zero: cannot open file: not a regular file (a character "
            "device)");
  EXPECT_TRUE(content.empty());
}

TEST(OpenInputFile, RefusesADirectoryUnlessOneIsExpected) {
  const std::string dir = MakeTempDir("input-file");
  std::string content;
  std::string error;
  EXPECT_FALSE(ReadInputFile(dir, 1 << 20, &content, &error));
  EXPECT_EQ(error,
            dir + ": cannot open file: not a regular file (a directory)");
  InputFile file;
  ASSERT_TRUE(
      OpenInputFile(dir, 1 << 20, /*directory_allowed=*/true, &file, &error))
      << error;
  EXPECT_TRUE(file.is_directory);
  close(file.fd);
}

TEST(OpenInputFile, RefusesAMissingFileAndOneLargerThanTheLimit) {
  const std::string dir = MakeTempDir("input-file");
  std::string content;
  std::string error;
  EXPECT_FALSE(ReadInputFile(dir + "/missing", 100, &content, &error));
  EXPECT_EQ(error, dir + "/missing: cannot open file: no such file");
  const std::string big = dir + "/big";
  std::ofstream(big) << std::string(101, 'x');
  EXPECT_FALSE(ReadInputFile(big, 100, &content, &error));
  EXPECT_EQ(error,
            big + ": file too large (101 bytes; the limit is 100 bytes)");
}

// The descriptor stays O_NONBLOCK (files.h): on a regular file that changes
// no read, which returns the whole file as a blocking one would.
TEST(ReadInputFile, ReadsARegularFileWholeThoughNonBlocking) {
  const std::string path = MakeTempDir("input-file") + "/text";
  const std::string text = std::string(200000, 'a') + "end\n";
  std::ofstream(path, std::ios::binary) << text;
  std::string content;
  std::string error;
  ASSERT_TRUE(ReadInputFile(path, 1 << 20, &content, &error)) << error;
  EXPECT_EQ(content, text);
  InputFile file;
  ASSERT_TRUE(OpenInputFile(path, 1 << 20, false, &file, &error)) << error;
  EXPECT_EQ(file.size_bytes, text.size());
  EXPECT_NE(fcntl(file.fd, F_GETFL) & O_NONBLOCK, 0);
  std::string read_back(text.size() + 1, '\0');
  EXPECT_EQ(read(file.fd, read_back.data(), read_back.size()),
            static_cast<ssize_t>(text.size()));
  read_back.resize(text.size());
  EXPECT_EQ(read_back, text);
  close(file.fd);
}

}  // namespace
}  // namespace odocal
