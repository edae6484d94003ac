// A rosbag2 recording directory: metadata.yaml names the storage (sqlite3 or
// mcap), the files in order and the compression (compression_format: zstd;
// compression_mode: file, where each file is a .zstd of the whole storage
// file, or message, where each payload is a zstd frame). A directory without
// metadata.yaml is read from its .db3 or .mcap files in name order,
// uncompressed. The files are read one after the other as one bag: topics
// with the same name and type are one connection.
//
// Units & frames: as the storage readers.
#ifndef ODOCAL_BAG_ROSBAG2_DIRECTORY_H_
#define ODOCAL_BAG_ROSBAG2_DIRECTORY_H_

#include <filesystem>
#include <memory>
#include <string>

#include "odocal/bag/bag_reader.h"

namespace odocal::bag {

std::unique_ptr<BagReader> OpenRosbag2Directory(
    const std::filesystem::path& directory, std::string* error);

// A single .db3 file; compression as its directory's metadata.yaml says, if
// it has one.
std::unique_ptr<BagReader> OpenDb3File(const std::filesystem::path& path,
                                       std::string* error);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_ROSBAG2_DIRECTORY_H_
