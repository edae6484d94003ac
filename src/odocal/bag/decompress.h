// Decompression of bag chunks and compressed rosbag2 messages and files
// (zstd, lz4 frame, bz2), into output whose size is bounded before anything
// is allocated: the caller checks a declared size against bag_limits.h, and
// these functions refuse data that expands beyond it. Errors are one line
// without the file name (the caller adds it).
//
// Units & frames: bytes.
#ifndef ODOCAL_BAG_DECOMPRESS_H_
#define ODOCAL_BAG_DECOMPRESS_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace odocal::bag {

enum class Codec { kNone, kZstd, kLz4Frame, kBz2 };

// "none", "zstd", "lz4", "bz2".
const char* CodecName(Codec codec);

// Decompresses 'input' into exactly 'expected_size' bytes in '*output'.
// False + error when the data is corrupt or truncated, or decompresses to
// more or fewer bytes than 'expected_size'.
bool DecompressExact(Codec codec,
                     const uint8_t* input,
                     size_t input_size,
                     uint64_t expected_size,
                     std::vector<uint8_t>* output,
                     std::string* error);

// Decompresses one zstd frame (or several) of unknown size (a rosbag2
// message): at most 'max_size' bytes, refused beyond that.
bool DecompressZstdBounded(const uint8_t* input,
                           size_t input_size,
                           uint64_t max_size,
                           std::vector<uint8_t>* output,
                           std::string* error);

// Streams the zstd file 'input' into the file 'output' (a rosbag2 file
// compressed with compression_mode: file), writing at most 'max_size' bytes.
bool DecompressZstdFile(const std::filesystem::path& input,
                        const std::filesystem::path& output,
                        uint64_t max_size,
                        std::string* error);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_DECOMPRESS_H_
