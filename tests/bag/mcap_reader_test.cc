#include "odocal/bag/mcap_reader.h"

#include <sys/resource.h>

#include <fstream>
#include <string>
#include <vector>

#include "bag/bag_fixtures.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

using ::testing::HasSubstr;

using Bytes = std::vector<uint8_t>;

Bytes ReadBytes(const std::filesystem::path& path) {
  const std::string bytes = testing::ReadFileBytes(path);
  return Bytes(bytes.begin(), bytes.end());
}

void WriteBytes(const std::filesystem::path& path, const Bytes& bytes) {
  testing::WriteFileBytes(path, std::string(bytes.begin(), bytes.end()));
}

uint64_t U64At(const std::vector<uint8_t>& bytes, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | bytes[at + i];
  return v;
}

void SetU64At(std::vector<uint8_t>* bytes, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i)
    (*bytes)[at + i] = static_cast<uint8_t>(v >> 8 * i);
}

// Offset of the first top-level Chunk record (opcode 0x06), found by
// walking the records as the MCAP specification lays them out: magic (8),
// then opcode (1), length (8), content.
size_t FirstChunk(const std::vector<uint8_t>& bytes) {
  size_t at = 8;
  while (at + 9 <= bytes.size()) {
    if (bytes[at] == 0x06) return at;
    at += 9 + U64At(bytes, at + 1);
  }
  return 0;
}

// Chunk content: start, end, uncompressed_size (u64) at content + 16,
// uncompressed_crc (u32) at + 24, compression (u32 length + bytes), then
// records_length (u64) and the records.
constexpr size_t kChunkUncompressedSize = 9 + 16;
size_t ChunkRecords(const std::vector<uint8_t>& bytes, size_t chunk) {
  const size_t compression = chunk + 9 + 28;
  const uint32_t n = bytes[compression] | bytes[compression + 1] << 8 |
                     bytes[compression + 2] << 16 |
                     bytes[compression + 3] << 24;
  return compression + 4 + n + 8;
}

class McapFixture : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& options, int wheels = 40) {
    wheels_ = testing::MakeWheelSamples(wheels);
    poses_ = testing::MakePoseSamples(wheels / 2);
    const std::filesystem::path path = dir_.path() / "fixture.mcap";
    std::string log;
    EXPECT_TRUE(testing::WriteMcapFixture(
        testing::MakeSpec(wheels_, poses_, /*ros2=*/true), path, options, &log))
        << log;
    return path;
  }
  std::string OpenError(const std::filesystem::path& path) {
    std::string error;
    EXPECT_EQ(McapReader::Open(path, &error), nullptr);
    return error;
  }

  testing::ScratchDir dir_;
  std::vector<testing::WheelSample> wheels_;
  std::vector<testing::PoseSample> poses_;
};

TEST_F(McapFixture, ReadsEveryValueFromUncompressedLz4AndZstdChunks) {
  for (const std::string compression : {"none", "lz4", "zstd"}) {
    SCOPED_TRACE(compression);
    // Small chunks: the messages span many of them.
    const auto path =
        Write("--compression=" + compression + " --chunk-size=2000");
    std::vector<testing::DecodedMessage> messages;
    std::string error;
    ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
    testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
  }
}

TEST_F(McapFixture, ReadsMessagesOutsideChunks) {
  const auto path = Write("--no-chunks");
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
}

TEST_F(McapFixture, FindsChannelsInTheDataSectionWhenTheSummaryHasNone) {
  const auto path = Write("--compression=zstd --no-summary-channels");
  std::vector<testing::DecodedMessage> messages;
  std::string error;
  ASSERT_TRUE(testing::ReadAndDecode(path, &messages, &error)) << error;
  testing::ExpectSpecValues(messages, wheels_, poses_, /*ros2=*/true);
}

TEST_F(McapFixture, ListsChannelsWithTheirRos2SchemaAndEncoding) {
  const auto path = Write("--compression=lz4");
  std::string error;
  auto reader = McapReader::Open(path, &error);
  ASSERT_NE(reader, nullptr) << error;
  ASSERT_EQ(reader->connections().size(), 3u);
  const Connection& joints = reader->connections()[0];
  EXPECT_EQ(joints.topic, "/joint_states");
  EXPECT_EQ(joints.type, "sensor_msgs/msg/JointState");
  EXPECT_EQ(joints.message_encoding, "cdr");
  EXPECT_EQ(joints.schema_encoding, "ros2msg");
  EXPECT_THAT(joints.schema, HasSubstr("float64[] position"));
  EXPECT_EQ(reader->format(), BagFormat::kMcap);
}

TEST_F(McapFixture, StopsWhenTheVisitorSaysSo) {
  const auto path = Write("--compression=zstd --chunk-size=2000");
  std::string error;
  auto reader = McapReader::Open(path, &error);
  ASSERT_NE(reader, nullptr) << error;
  int seen = 0;
  EXPECT_TRUE(
      reader->ReadMessages([&](const Message&) { return ++seen < 5; }, &error))
      << error;
  EXPECT_EQ(seen, 5);
}

TEST_F(McapFixture, RefusesATruncatedFile) {
  const auto path = Write("--compression=zstd");
  std::vector<uint8_t> bytes = ReadBytes(path);
  bytes.resize(bytes.size() / 2);
  WriteBytes(path, bytes);
  EXPECT_THAT(OpenError(path), HasSubstr("truncated"));
}

TEST_F(McapFixture, RefusesAChunkWhoseRecordsRunPastItsEnd) {
  const auto path = Write("--compression=none");
  std::vector<uint8_t> bytes = ReadBytes(path);
  const size_t chunk = FirstChunk(bytes);
  ASSERT_GT(chunk, 0u);
  const size_t records = ChunkRecords(bytes, chunk);
  SetU64At(&bytes, records - 8, U64At(bytes, records - 8) + 100);
  WriteBytes(path, bytes);
  const std::string error = testing::ReadError(path);
  EXPECT_THAT(error, HasSubstr("truncated chunk"));
  EXPECT_THAT(error, HasSubstr(path.string()));
}

// A record header that starts less than its 9 bytes before the end of the
// data section (found by mcap_fuzzer): the bound on its length,
// data_end - offset - 9, wrapped around and let a length beyond the file
// through, and skipping it never ended. The DataEnd record just before the
// summary is cut to 8 bytes, an unknown opcode and 7 bytes of 0xFF, so the
// length's last byte is the summary's first; the Footer's summary start
// moves with it.
TEST_F(McapFixture, RefusesARecordHeaderCutByTheEndOfTheDataSection) {
  const auto path = Write("--compression=none");
  std::vector<uint8_t> bytes = ReadBytes(path);
  const size_t footer = bytes.size() - 8 - (9 + 20);
  const size_t summary = U64At(bytes, footer + 9);
  ASSERT_GT(summary, 13u);
  const size_t data_end = summary - 13;  // Opcode, length, the CRC (u32).
  ASSERT_EQ(bytes[data_end], 0x0F) << "no DataEnd record before the summary";
  Bytes cut(bytes.begin(), bytes.begin() + data_end);
  cut.push_back(0x91);
  cut.insert(cut.end(), 7, 0xFF);
  cut.insert(cut.end(), bytes.begin() + summary, bytes.end());
  SetU64At(&cut, footer - 5 + 9, summary - 5);
  const uint64_t summary_offsets = U64At(cut, footer - 5 + 17);
  if (summary_offsets != 0)
    SetU64At(&cut, footer - 5 + 17, summary_offsets - 5);
  WriteBytes(path, cut);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("truncated record"));
}

TEST_F(McapFixture, RefusesAChunkWithAWrongCrc) {
  const auto path = Write("--compression=none");
  std::vector<uint8_t> bytes = ReadBytes(path);
  const size_t chunk = FirstChunk(bytes);
  ASSERT_GT(chunk, 0u);
  // A byte inside the last record of the chunk (a message payload).
  const size_t end = chunk + 9 + U64At(bytes, chunk + 1);
  bytes[end - 3] ^= 0x5A;
  WriteBytes(path, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("chunk CRC mismatch"));
}

TEST_F(McapFixture, RefusesAWrongDataSectionCrc) {
  const auto path = Write("--compression=zstd");
  std::vector<uint8_t> bytes = ReadBytes(path);
  // The Header record's library string, covered only by the data section
  // CRC (the writer sets it, per the specification).
  const size_t library = 8 + 9 + 4 + 4 + 4;  // Magic, record, "ros2", length.
  bytes[library] ^= 0x01;
  WriteBytes(path, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("data section CRC mismatch"));
}

TEST_F(McapFixture, RefusesADecompressionBombBeforeAllocating) {
  const auto path = Write("--compression=zstd");
  std::vector<uint8_t> bytes = ReadBytes(path);
  const size_t chunk = FirstChunk(bytes);
  ASSERT_GT(chunk, 0u);
  SetU64At(&bytes, chunk + kChunkUncompressedSize, uint64_t{1} << 40);
  WriteBytes(path, bytes);
  const std::string error = testing::ReadError(path);
  EXPECT_THAT(error, HasSubstr("decompression bomb"));
  EXPECT_THAT(error, HasSubstr("1099511627776"));
}

TEST_F(McapFixture, RefusesAChunkThatExpandsBeyondItsDeclaredSize) {
  for (const std::string compression : {"zstd", "lz4"}) {
    SCOPED_TRACE(compression);
    const auto path = Write("--compression=" + compression);
    std::vector<uint8_t> bytes = ReadBytes(path);
    const size_t chunk = FirstChunk(bytes);
    ASSERT_GT(chunk, 0u);
    const uint64_t declared = U64At(bytes, chunk + kChunkUncompressedSize);
    SetU64At(&bytes, chunk + kChunkUncompressedSize, declared / 2);
    WriteBytes(path, bytes);
    EXPECT_THAT(testing::ReadError(path), HasSubstr("more than the"));
  }
}

TEST_F(McapFixture, RefusesCorruptCompressedData) {
  const auto path = Write("--compression=lz4");
  std::vector<uint8_t> bytes = ReadBytes(path);
  const size_t chunk = FirstChunk(bytes);
  ASSERT_GT(chunk, 0u);
  const size_t records = ChunkRecords(bytes, chunk);
  for (size_t i = 8; i < 40; ++i) bytes[records + i] ^= 0xFF;
  WriteBytes(path, bytes);
  EXPECT_THAT(testing::ReadError(path), HasSubstr("chunk: lz4"));
}

// MCAP stores log times as u64; a time of 2^63 ns or more (2^64 - 1 from a
// writer's -1) is beyond int64 and beyond 2262: refused with the time, not
// read as a negative time.
TEST_F(McapFixture, RefusesALogTimeBeyondInt64) {
  for (const std::string time :
       {"9223372036854775808", "18446744073709551615"}) {
    SCOPED_TRACE(time);
    testing::json spec = testing::MakeSpec(testing::MakeWheelSamples(4),
                                           testing::MakePoseSamples(2),
                                           /*ros2=*/true);
    spec["messages"].back()["log_time_ns"] = time;
    const std::filesystem::path path = dir_.path() / "late.mcap";
    std::string log;
    ASSERT_TRUE(testing::WriteMcapFixture(spec, path, "", &log)) << log;
    EXPECT_THAT(
        testing::ReadError(path),
        HasSubstr("late.mcap: log time " + time + " ns is beyond 2262-04-11"));
  }
}

int64_t PeakRssBytes() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return int64_t{usage.ru_maxrss} * 1024;  // Linux reports KiB.
}

// Streaming: reading a 24 MB recording of 1 MiB chunks (written by
// @mcap/core, 64 KiB image payloads beside JointState) raises this
// process's peak memory by a few chunks, not by the file. The bound, 8 MiB,
// holds the compressed and decompressed chunk buffers (2 MiB) with room for
// allocator slack, and is a third of the file: a reader that loaded the
// file or kept its messages would exceed it.
TEST(McapReader, StreamsARecordingWithMemoryBoundedByTheChunkSize) {
  testing::ScratchDir dir;
  const auto path = dir.path() / "large.mcap";
  std::string log;
  ASSERT_TRUE(testing::RunWriter(
      std::string(ODOCAL_NODE) + " " +
          testing::Quote(testing::FixturesDir() / "write_large_mcap.js") + " " +
          testing::Quote(path) + " 24 --chunk-size=1048576",
      dir.path() / "log",
      &log))
      << log;
  constexpr int64_t kMaxRssGrowth_bytes = int64_t{8} << 20;
  const int64_t before = PeakRssBytes();
  std::string error;
  auto reader = McapReader::Open(path, &error);
  ASSERT_NE(reader, nullptr) << error;
  int64_t messages = 0;
  uint64_t bytes = 0;
  ASSERT_TRUE(reader->ReadMessages(
      [&](const Message& m) {
        ++messages;
        bytes += m.size;
        return true;
      },
      &error))
      << error;
  EXPECT_GT(bytes, uint64_t{24} << 20);
  EXPECT_LT(PeakRssBytes() - before, kMaxRssGrowth_bytes);
}

TEST(McapReader, RefusesAFileThatIsNotMcap) {
  testing::ScratchDir dir;
  const auto path = dir.path() / "x.mcap";
  WriteBytes(path, {'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', 0, 0, 0});
  std::string error;
  EXPECT_EQ(McapReader::Open(path, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("not an MCAP file"));
}

}  // namespace
}  // namespace odocal::bag
