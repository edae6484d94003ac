#include "odocal/bag/decompress.h"

#include <fstream>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<uint8_t> ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Content the compressors of others' code are given: 300 KB of a pattern.
std::vector<uint8_t> Content() {
  std::vector<uint8_t> bytes(300000);
  for (size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = static_cast<uint8_t>((i * 31) ^ (i >> 7));
  }
  return bytes;
}

class Compressed : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<uint8_t> content = Content();
    std::ofstream(plain_, std::ios::binary)
        .write(reinterpret_cast<const char*>(content.data()),
               static_cast<std::streamsize>(content.size()));
  }
  // Compresses 'plain_' with Python's bz2 or python3-roslz4 (the ROS 1
  // chunk compressors), or zstd-codec.
  std::vector<uint8_t> Compress(const std::string& codec) {
    const fs::path out = dir_.path() / ("c." + codec);
    std::string command;
    if (codec == "zstd") {
      command = std::string(ODOCAL_NODE) + " " +
                testing::Quote(testing::FixturesDir() / "write_cdr.js") +
                " --zstd-file " + testing::Quote(plain_) + " " +
                testing::Quote(out);
    } else {
      const std::string module = codec == "bz2" ? "bz2" : "roslz4";
      command = std::string(ODOCAL_PYTHON3) + " -c \"import sys, " + module +
                "; open(sys.argv[2], 'wb').write(" + module +
                ".compress(open(sys.argv[1], 'rb').read()))\" " +
                testing::Quote(plain_) + " " + testing::Quote(out);
    }
    std::string log;
    EXPECT_TRUE(testing::RunWriter(command, dir_.path() / "log", &log)) << log;
    return ReadBytes(out);
  }

  testing::ScratchDir dir_;
  fs::path plain_ = dir_.path() / "plain";
};

TEST_F(Compressed, DecompressesToExactlyTheDeclaredSize) {
  const std::vector<uint8_t> content = Content();
  for (const auto& [name, codec] : {std::pair{"bz2", Codec::kBz2},
                                    std::pair{"lz4", Codec::kLz4Frame},
                                    std::pair{"zstd", Codec::kZstd}}) {
    SCOPED_TRACE(name);
    const std::vector<uint8_t> compressed = Compress(name);
    ASSERT_FALSE(compressed.empty());
    std::vector<uint8_t> out;
    std::string error;
    ASSERT_TRUE(DecompressExact(codec,
                                compressed.data(),
                                compressed.size(),
                                content.size(),
                                &out,
                                &error))
        << error;
    EXPECT_EQ(out, content);
    EXPECT_FALSE(DecompressExact(codec,
                                 compressed.data(),
                                 compressed.size(),
                                 content.size() - 1,
                                 &out,
                                 &error));
    EXPECT_THAT(error, HasSubstr("more than the 299999 bytes declared"));
    EXPECT_FALSE(DecompressExact(codec,
                                 compressed.data(),
                                 compressed.size(),
                                 content.size() + 1,
                                 &out,
                                 &error));
    EXPECT_FALSE(DecompressExact(codec,
                                 compressed.data(),
                                 compressed.size() / 2,
                                 content.size(),
                                 &out,
                                 &error));
    EXPECT_THAT(error, HasSubstr(name));
  }
}

TEST_F(Compressed, BoundsAZstdFrameOfUnknownSize) {
  const std::vector<uint8_t> content = Content();
  const std::vector<uint8_t> compressed = Compress("zstd");
  std::vector<uint8_t> out;
  std::string error;
  ASSERT_TRUE(DecompressZstdBounded(
      compressed.data(), compressed.size(), content.size(), &out, &error))
      << error;
  EXPECT_EQ(out, content);
  EXPECT_FALSE(DecompressZstdBounded(
      compressed.data(), compressed.size(), 1000, &out, &error));
  EXPECT_THAT(error, HasSubstr("decompression bomb"));
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_FALSE(DecompressZstdBounded(junk, sizeof(junk), 1000, &out, &error));
}

TEST_F(Compressed, StreamsAZstdFileWithinItsLimit) {
  const std::vector<uint8_t> compressed = Compress("zstd");
  const fs::path in = dir_.path() / "c.zstd";
  const fs::path out = dir_.path() / "d";
  std::string error;
  ASSERT_TRUE(DecompressZstdFile(in, out, 1 << 20, &error)) << error;
  EXPECT_EQ(ReadBytes(out), Content());
  EXPECT_FALSE(DecompressZstdFile(in, out, 100000, &error));
  EXPECT_THAT(error, HasSubstr("decompression bomb"));
  fs::resize_file(in, compressed.size() / 2);
  EXPECT_FALSE(DecompressZstdFile(in, out, 1 << 20, &error));
  EXPECT_THAT(error, HasSubstr("truncated"));
}

}  // namespace
}  // namespace odocal::bag
