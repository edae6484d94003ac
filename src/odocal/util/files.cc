#include "odocal/files.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iterator>

namespace odocal {

namespace {

// Fills 'error' (may be null) with "<path>: cannot write: <reason>".
bool FailToWrite(const std::string& path, std::string* error) {
  if (error != nullptr)
    *error = path + ": cannot write: " + std::strerror(errno);
  return false;
}

std::string TemporaryPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

// Writes 'content' to 'tmp_path'; on failure removes it and fills 'error'
// naming 'path'.
bool WriteTemporary(const std::string& path,
                    const std::string& tmp_path,
                    const std::string& content,
                    std::string* error) {
  std::FILE* file = std::fopen(tmp_path.c_str(), "wb");
  if (file == nullptr) return FailToWrite(path, error);
  const bool written =
      std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    const bool failed = FailToWrite(path, error);
    std::remove(tmp_path.c_str());
    return failed;
  }
  return true;
}

}  // namespace

bool WriteFileAtomically(const std::string& path,
                         const std::string& content,
                         std::string* error) {
  return WriteFilesAtomically({{path, content}}, error);
}

bool WriteFilesAtomically(const std::vector<FileContent>& files,
                          std::string* error) {
  std::vector<std::string> written;
  const auto remove_written = [&written]() {
    for (const std::string& tmp_path : written) std::remove(tmp_path.c_str());
  };
  for (const FileContent& file : files) {
    const std::string tmp_path = TemporaryPathFor(file.path);
    if (!WriteTemporary(file.path, tmp_path, file.content, error)) {
      remove_written();
      return false;
    }
    written.push_back(tmp_path);
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename(written[i].c_str(), files[i].path.c_str()) != 0) {
      FailToWrite(files[i].path, error);
      written.erase(written.begin(), written.begin() + long(i));
      remove_written();
      return false;
    }
  }
  return true;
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
