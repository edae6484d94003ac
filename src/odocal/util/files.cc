#include "odocal/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace odocal {

namespace {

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
  if (file == nullptr) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  const bool written =
      std::fwrite(content.data(), 1, content.size(), file) == content.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    *error = path + ": cannot write: " + std::strerror(errno);
    std::remove(tmp_path.c_str());
    return false;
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
      *error = files[i].path + ": cannot write: " + std::strerror(errno);
      written.erase(written.begin(), written.begin() + long(i));
      remove_written();
      return false;
    }
  }
  return true;
}

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace odocal
