#include "odocal/bag/bag_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "odocal/util/fail.h"

namespace odocal::bag {

using internal::Fail;

BagFile::~BagFile() {
  if (fd_ >= 0) close(fd_);
}

bool BagFile::Open(const std::filesystem::path& path, std::string* error) {
  name_ = path.string();
  fd_ = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    return Fail(error, name_ + ": cannot open: " + std::strerror(errno));
  }
  struct stat info {};
  if (fstat(fd_, &info) != 0) {
    return Fail(error, name_ + ": cannot stat: " + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) return Fail(error, name_ + ": is a directory");
  size_ = static_cast<uint64_t>(info.st_size);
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
