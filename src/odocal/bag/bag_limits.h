// The limits every bag reader checks a length read from a file against
// before it allocates: a chunk, a message or a definition larger than these
// is refused as corrupt (or as a decompression bomb) with one line, so that
// reading any file takes bounded memory.
//
// Units & frames: bytes.
#ifndef ODOCAL_BAG_BAG_LIMITS_H_
#define ODOCAL_BAG_BAG_LIMITS_H_

#include <cstdint>

namespace odocal::bag {

// Largest chunk, compressed or uncompressed (MCAP Chunk records, ROS 1
// chunks). rosbag2 writes 768 KiB MCAP chunks and rosbag 768 KiB ROS 1
// chunks by default; 256 MiB leaves room for any recorder setting while a
// chunk and its decompressed copy stay well inside a laptop's memory.
constexpr uint64_t kMaxChunkBytes = uint64_t{256} << 20;
// Largest single message payload (also a decompressed rosbag2 message).
// Wheel and pose messages are below 1 KiB; 64 MiB admits camera images.
constexpr uint64_t kMaxMessageBytes = uint64_t{64} << 20;
// Largest record that is not a chunk or a message (schemas, channels,
// connection records, ROS 1 record headers): definitions are a few KiB.
constexpr uint64_t kMaxRecordBytes = uint64_t{16} << 20;
// A zstd-compressed rosbag2 file (compression_mode: file) is decompressed to
// a temporary file; it may grow to at most this many times its compressed
// size. Real bags compress 2-20x; a bomb expands by 1000x or more.
constexpr uint64_t kMaxFileExpansion = 250;
// Largest element count of an array whose elements take no bytes on the
// wire (ROS 1 arrays of empty messages): nothing bounds them by size.
constexpr uint64_t kMaxEmptyElements = uint64_t{1} << 20;
// Deepest nesting of message types (a recursive definition is refused).
constexpr int kMaxTypeDepth = 32;

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_BAG_LIMITS_H_
