#include "odocal/files.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace odocal {

namespace {

// Creates a new file "<path>.tmp.XXXXXX" (6 random letters and digits)
// with O_EXCL and mode 0666, which the kernel reduces by the umask (mkstemp
// would give 0600). Returns the descriptor, or -1 with errno set.
int CreateTemporaryFile(const std::string& path, std::string* tmp_path) {
  static constexpr char kChars[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  thread_local std::mt19937_64 rng(std::random_device{}() ^
                                   static_cast<uint64_t>(::getpid()));
  std::uniform_int_distribution<int> pick(0, sizeof(kChars) - 2);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string candidate = path + ".tmp.";
    for (int i = 0; i < 6; ++i) candidate += kChars[pick(rng)];
    int fd = -1;
    // Registered (files.h) so that a stop signal removes it.
    if (CreateTemporary(candidate, [&candidate, &fd]() {
          fd = ::open(
              candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
          return fd >= 0;
        })) {
      *tmp_path = candidate;
      return fd;
    }
    if (errno != EEXIST) return -1;
  }
  return -1;
}

bool ErrnoFail(const std::string& path, std::string* error) {
  if (error != nullptr)
    *error = path + ": cannot write: " + std::strerror(errno);
  return false;
}

}  // namespace

bool IsStreamPath(const std::string& path) {
  if (path == "-") return true;
  // /dev/stdout, /dev/fd/N, /proc/self/fd/N name an open file that the
  // caller holds (often a regular file: a shell redirection); replacing it
  // would replace the link, not write into what it names.
  if (path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0) {
    return true;
  }
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 &&
         (S_ISCHR(info.st_mode) || S_ISFIFO(info.st_mode) ||
          S_ISSOCK(info.st_mode));
}

AtomicFileWriter::~AtomicFileWriter() { Abort(); }

bool AtomicFileWriter::Fail(std::string* error) {
  ErrnoFail(path_, error);
  Abort();
  return false;
}

bool AtomicFileWriter::Open(const std::string& path, std::string* error) {
  Abort();
  path_ = path;
  finished_ = false;
  streams_ = IsStreamPath(path);
  if (path == "-") {
    file_ = stdout;
    return true;
  }
  if (streams_) {
    file_ = std::fopen(path.c_str(), "wb");
    return file_ != nullptr || Fail(error);
  }
  // A symbolic link is followed: its target is replaced, not the link.
  char resolved[PATH_MAX];
  struct stat link_info;
  if (::lstat(path.c_str(), &link_info) == 0 && S_ISLNK(link_info.st_mode) &&
      ::realpath(path.c_str(), resolved) != nullptr) {
    path_ = resolved;
  }
  const int fd = CreateTemporaryFile(path_, &tmp_path_);
  if (fd < 0) return Fail(error);
  if ((file_ = ::fdopen(fd, "wb")) == nullptr) {
    ::close(fd);
    return Fail(error);
  }
  // glibc's default buffer is the file system's block (4 KiB): a write per
  // 4 KiB, 2000 for the 8 MB of a 1500-dataset batch.
  constexpr size_t kBufferBytes = size_t{1} << 18;
  if (buffer_ == nullptr) buffer_.reset(new char[kBufferBytes]);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
  return true;
}

bool AtomicFileWriter::Append(std::string_view data, std::string* error) {
  if (file_ == nullptr) {
    errno = EBADF;
    return Fail(error);
  }
  if (std::fwrite(data.data(), 1, data.size(), file_) != data.size()) {
    return Fail(error);
  }
  return true;
}

bool AtomicFileWriter::Finish(std::string* error) {
  if (finished_) return true;
  if (file_ == nullptr) {
    errno = EBADF;
    return Fail(error);
  }
  if (file_ == stdout) {
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) return Fail(error);
    file_ = nullptr;
    finished_ = true;
    return true;
  }
  bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  if (ok && !streams_) ok = ::fsync(::fileno(file_)) == 0;
  const int saved = errno;
  ok = std::fclose(file_) == 0 && ok;
  if (!ok && errno == 0) errno = saved;
  file_ = nullptr;
  if (!ok) return Fail(error);
  finished_ = true;
  return true;
}

bool AtomicFileWriter::Commit(std::string* error) {
  if (!Finish(error)) return false;
  if (!streams_ && std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    return Fail(error);
  }
  if (!tmp_path_.empty()) ForgetTemporary(tmp_path_);
  tmp_path_.clear();
  return true;
}

void AtomicFileWriter::Abort() {
  if (file_ != nullptr && file_ != stdout) std::fclose(file_);
  if (file_ == stdout) std::fflush(stdout);
  file_ = nullptr;
  if (!tmp_path_.empty()) {
    std::remove(tmp_path_.c_str());
    ForgetTemporary(tmp_path_);
  }
  tmp_path_.clear();
}

bool WriteFileAtomically(const std::string& path,
                         const std::string& content,
                         std::string* error) {
  return WriteFilesAtomically({{path, content}}, error);
}

namespace {

// Renames the finished temporaries over their targets; when one fails,
// restores the targets renamed before it from their hard-link backups (or
// removes them when they are new).
bool RenameAll(std::vector<AtomicFileWriter*>& files, std::string* error) {
  std::vector<std::string> backups(files.size());
  const auto drop_backups = [&backups]() {
    for (const std::string& backup : backups) {
      if (backup.empty()) continue;
      std::remove(backup.c_str());
      ForgetTemporary(backup);
    }
  };
  for (size_t i = 0; i < files.size(); ++i) {
    struct stat info;
    if (::lstat(files[i]->path().c_str(), &info) != 0) continue;
    if (!S_ISREG(info.st_mode)) continue;  // A rename onto it fails anyway.
    backups[i] = files[i]->temporary_path() + ".orig";
    const std::string& target = files[i]->path();
    const std::string& backup = backups[i];
    if (!CreateTemporary(backup, [&target, &backup]() {
          return ::link(target.c_str(), backup.c_str()) == 0;
        })) {
      backups[i].clear();
      drop_backups();
      return ErrnoFail(files[i]->path(), error);
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (files[i]->Commit(error)) continue;
    for (size_t j = 0; j < i; ++j) {
      if (backups[j].empty()) {
        std::remove(files[j]->path().c_str());
      } else if (std::rename(backups[j].c_str(), files[j]->path().c_str()) ==
                 0) {
        ForgetTemporary(backups[j]);
        backups[j].clear();
      }
    }
    drop_backups();
    return false;
  }
  drop_backups();
  return true;
}

}  // namespace

bool WriteFilesAtomically(const std::vector<FileContent>& files,
                          std::string* error) {
  std::vector<AtomicFileWriter> writers(files.size());
  std::vector<AtomicFileWriter*> regular;
  for (size_t i = 0; i < files.size(); ++i) {
    if (IsStreamPath(files[i].path)) continue;
    if (!writers[i].Open(files[i].path, error) ||
        !writers[i].Append(files[i].content, error) ||
        !writers[i].Finish(error)) {
      return false;  // The destructors remove every temporary.
    }
    regular.push_back(&writers[i]);
  }
  if (!RenameAll(regular, error)) return false;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!IsStreamPath(files[i].path)) continue;
    if (!writers[i].Open(files[i].path, error) ||
        !writers[i].Append(files[i].content, error) ||
        !writers[i].Commit(error)) {
      return false;
    }
  }
  return true;
}

std::string FormatByteSize(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 30) && bytes % (uint64_t{1} << 30) == 0) {
    return std::to_string(bytes >> 30) + " GiB";
  }
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0) {
    return std::to_string(bytes >> 20) + " MiB";
  }
  return std::to_string(bytes) + " bytes";
}

namespace {

const char* FileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

}  // namespace

bool OpenInputFile(const std::string& path,
                   uint64_t max_bytes,
                   bool directory_allowed,
                   InputFile* file,
                   std::string* error) {
  *file = InputFile();
  // O_NONBLOCK: opening a FIFO that has no writer returns at once (it
  // would block until one came); O_NOCTTY: a terminal never becomes ours.
  const int fd =
      ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int open_errno = errno;
    if (error != nullptr) {
      *error = path + ": cannot open file: " +
               (open_errno == ENOENT ? std::string("no such file")
                                     : std::string(std::strerror(open_errno)));
      if (open_errno == EACCES)
        *error += " (the file exists but is not readable)";
    }
    return false;
  }
  struct stat info {};
  std::string problem;
  if (::fstat(fd, &info) != 0) {
    problem = path + ": cannot open file: " + std::strerror(errno);
  } else if (S_ISDIR(info.st_mode) && directory_allowed) {
    file->is_directory = true;
  } else if (!S_ISREG(info.st_mode)) {
    problem = path + ": cannot open file: not a regular file (" +
              FileKind(info.st_mode) + ")";
  } else if (static_cast<uint64_t>(info.st_size) > max_bytes) {
    problem = path + ": file too large (" + std::to_string(info.st_size) +
              " bytes; the limit is " + FormatByteSize(max_bytes) + ")";
  }
  // O_NONBLOCK stays set: it has no effect on reading a regular file or a
  // directory (POSIX: it applies to FIFOs, sockets and devices, which are
  // refused above), so clearing it would cost two fcntl calls per file.
  if (!problem.empty()) {
    ::close(fd);
    if (error != nullptr) *error = problem;
    return false;
  }
  file->fd = fd;
  file->size_bytes =
      file->is_directory ? 0 : static_cast<uint64_t>(info.st_size);
  return true;
}

bool ReadInputFile(const std::string& path,
                   uint64_t max_bytes,
                   std::string* content,
                   std::string* error) {
  content->clear();
  InputFile file;
  if (!OpenInputFile(
          path, max_bytes, /*directory_allowed=*/false, &file, error)) {
    return false;
  }
  content->reserve(static_cast<size_t>(file.size_bytes));
  // Reads until the end, at most one block past the limit (the file may
  // have grown since fstat).
  char buffer[1 << 16];
  std::string problem;
  for (;;) {
    const ssize_t got = ::read(file.fd, buffer, sizeof(buffer));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      problem = path + ": cannot read file: " + std::strerror(errno);
      break;
    }
    if (got == 0) break;
    content->append(buffer, static_cast<size_t>(got));
    if (content->size() > max_bytes) {
      problem = path + ": file too large (more than " +
                FormatByteSize(max_bytes) + ")";
      break;
    }
  }
  ::close(file.fd);
  if (problem.empty()) return true;
  content->clear();
  if (error != nullptr) *error = problem;
  return false;
}

std::string FormatDouble(double value) {
  // The shortest digits that read back to 'value' (std::to_chars without a
  // precision), then laid out as printf's %g with that many significant
  // digits, but never fewer than 15: fixed notation up to 1e15, so that
  // counts and lengths read as plain numbers.
  char buffer[64];
  const std::to_chars_result shortest = std::to_chars(
      buffer, std::end(buffer), value, std::chars_format::scientific);
  char* const exponent = std::find(buffer, shortest.ptr, 'e');
  if (exponent == shortest.ptr)
    return std::string(buffer, shortest.ptr);  // inf, nan.
  const int digits = static_cast<int>(std::count_if(
      buffer, exponent, [](char c) { return c >= '0' && c <= '9'; }));
  const std::to_chars_result general = std::to_chars(buffer,
                                                     std::end(buffer),
                                                     value,
                                                     std::chars_format::general,
                                                     std::max(digits, 15));
  return std::string(buffer, general.ptr);
}

}  // namespace odocal
