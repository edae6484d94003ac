// A bag file opened for bounded random-access reads: every read names its
// offset and size and fails, instead of reading short, past the end.
//
// Units & frames: bytes, offsets from the start of the file.
#ifndef ODOCAL_BAG_BAG_FILE_H_
#define ODOCAL_BAG_BAG_FILE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace odocal::bag {

class BagFile {
 public:
  BagFile() = default;
  ~BagFile();
  BagFile(const BagFile&) = delete;
  BagFile& operator=(const BagFile&) = delete;

  // False + one line (OpenInputFile in odocal/files.h): missing,
  // unreadable, or not a regular file (a FIFO, a device, a directory).
  bool Open(const std::filesystem::path& path, std::string* error);
  uint64_t size() const { return size_; }
  // The name used in error messages.
  const std::string& name() const { return name_; }
  // Reads 'n' bytes at 'offset'; false when they are not all in the file.
  bool ReadAt(uint64_t offset, uint64_t n, uint8_t* out) const;
  bool ReadAt(uint64_t offset, uint64_t n, std::vector<uint8_t>* out) const;

 private:
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string name_;
};

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_BAG_FILE_H_
