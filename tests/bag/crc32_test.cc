#include "odocal/bag/crc32.h"

#include <cstring>
#include <string>

#include "gtest/gtest.h"

namespace odocal::bag {
namespace {

// The published check value of CRC-32/ISO-HDLC (zlib's crc32): the CRC of
// "123456789" is 0xCBF43926.
TEST(Crc32, GivesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc32(0, reinterpret_cast<const uint8_t*>(text), 9), 0xCBF43926u);
  EXPECT_EQ(Crc32(0, nullptr, 0), 0u);
}

TEST(Crc32, ContinuesAcrossPieces) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += static_cast<char>(i * 7);
  const auto* bytes = reinterpret_cast<const uint8_t*>(text.data());
  const uint32_t whole = Crc32(0, bytes, text.size());
  for (size_t split : {1, 7, 8, 9, 500, 999}) {
    EXPECT_EQ(Crc32(Crc32(0, bytes, split), bytes + split, text.size() - split),
              whole)
        << split;
  }
}

}  // namespace
}  // namespace odocal::bag
