#include "odocal/bag/bag_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "odocal/files.h"

namespace odocal::bag {

BagFile::~BagFile() {
  if (fd_ >= 0) close(fd_);
}

bool BagFile::Open(const std::filesystem::path& path, std::string* error) {
  name_ = path.string();
  // util's open: a FIFO, a device or a directory is refused before a read
  // could block or never end. Bags may be any size: the readers bound what
  // they allocate (bag_limits.h), not the file.
  InputFile file;
  if (!OpenInputFile(name_,
                     std::numeric_limits<uint64_t>::max(),
                     /*directory_allowed=*/false,
                     &file,
                     error)) {
    return false;
  }
  fd_ = file.fd;
  size_ = file.size_bytes;
  return true;
}

bool BagFile::ReadAt(uint64_t offset, uint64_t n, uint8_t* out) const {
  if (offset > size_ || n > size_ - offset) return false;
  while (n > 0) {
    const ssize_t got = pread(fd_, out, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    out += got;
    offset += static_cast<uint64_t>(got);
    n -= static_cast<uint64_t>(got);
  }
  return true;
}

bool BagFile::ReadAt(uint64_t offset,
                     uint64_t n,
                     std::vector<uint8_t>* out) const {
  if (offset > size_ || n > size_ - offset) return false;
  out->resize(static_cast<size_t>(n));
  return ReadAt(offset, n, out->data());
}

}  // namespace odocal::bag
