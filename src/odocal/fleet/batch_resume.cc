// --resume of `odocal batch`: the fingerprints a batch line ends with, and
// the reader that decides which lines of a previous output a fresh run with
// the same options would write (beside the line writer, batch.cc).
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "nlohmann/json.hpp"
#include "odocal/batch.h"
#include "odocal/version.h"

namespace odocal {
namespace {

// FNV-1a, 64 bits: a fingerprint, not a defence against forgery.
class Fnv {
 public:
  void Add(const std::string& text) {
    for (const unsigned char c : text) hash_ = (hash_ ^ c) * 1099511628211ULL;
    hash_ = (hash_ ^ 0xffU) * 1099511628211ULL;  // Field separator.
  }
  std::string Hex() const {
    char buffer[17];
    std::snprintf(buffer, sizeof(buffer), "%016llx", (unsigned long long)hash_);
    return buffer;
  }

 private:
  uint64_t hash_ = 14695981039346656037ULL;
};

// "size mtime_ns" of 'info', or "" when it is no regular file.
std::string FileIdentity(const struct stat& info) {
  if (!S_ISREG(info.st_mode)) return "";
  return std::to_string(info.st_size) + " " +
         std::to_string(int64_t(info.st_mtim.tv_sec) * 1000000000 +
                        info.st_mtim.tv_nsec);
}

// Adds "<relative name> <identity>" of every regular file in the open
// directory 'dir' (whose entries are named 'prefix' + name) to 'entries',
// and of the directories in it (real ones, not links to one) to depth 3,
// depth first in directory order. The entries at depth 3 count for nothing,
// but their directory is read: what std::filesystem's
// recursive_directory_iterator did when the fingerprint was made with it,
// including that a directory that cannot be opened or read ends the walk
// (returns false; what was added stays). One stat per entry, relative to
// the directory (no walk of the path from the root), none for a directory.
bool AddDirectoryEntries(DIR* dir,
                         const std::string& path,
                         const std::string& prefix,
                         int depth,
                         std::vector<std::string>* entries) {
  for (;;) {
    errno = 0;
    const struct dirent* entry = ::readdir(dir);
    if (entry == nullptr) return errno == 0;
    const std::string name = entry->d_name;
    if (name == "." || name == "..") continue;
    if (depth >= 3) continue;
    bool is_directory = entry->d_type == DT_DIR;
    struct stat info;
    if (entry->d_type == DT_UNKNOWN) {
      is_directory =
          ::fstatat(::dirfd(dir), entry->d_name, &info, AT_SYMLINK_NOFOLLOW) ==
              0 &&
          S_ISDIR(info.st_mode);
    }
    if (!is_directory) {
      if (::fstatat(::dirfd(dir), entry->d_name, &info, 0) == 0) {
        const std::string identity = FileIdentity(info);
        if (!identity.empty())
          entries->push_back(prefix + name + " " + identity);
      }
      continue;
    }
    const std::string child_path = path + "/" + name;
    DIR* const child = ::opendir(child_path.c_str());
    if (child == nullptr) return false;
    const bool read = AddDirectoryEntries(
        child, child_path, prefix + name + "/", depth + 1, entries);
    ::closedir(child);
    if (!read) return false;
  }
}

bool IsString(const nlohmann::json& json, const char* key) {
  const auto it = json.find(key);
  return it != json.end() && it->is_string();
}

// A whole result line of this format and version for 'input', every
// estimate usable (what batch writes for a dataset that succeeded).
bool IsResultLine(const nlohmann::json& json, const std::string& input) {
  if (json.value("format", "") != "odocal-result/1" ||
      json.value("odocal_version", "") != std::string(kVersion) ||
      json.value("input", "") != input) {
    return false;
  }
  for (const char* key :
       {"dataset", "nominal", "experiment", "runs", "ros_method"}) {
    if (!json.contains(key)) return false;
  }
  const auto estimates = json.find("estimates");
  if (estimates == json.end() || !estimates->is_object() ||
      estimates->empty()) {
    return false;
  }
  for (const auto& [method, estimate] : estimates->items()) {
    if (!estimate.is_object() || estimate.value("usable", false) != true) {
      return false;
    }
  }
  return true;
}

// Whether 'line' is what this run writes for 'input'.
bool Resumable(const std::string& line,
               const std::string& input,
               const std::string& options) {
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
  if (!json.is_object()) return false;
  const auto resume = json.find("resume");
  if (resume == json.end() || !resume->is_object() || resume->size() != 2 ||
      resume->value("options", "") != options) {
    return false;
  }
  // A missing input ("") stays a match while it is missing: its error line
  // is what a fresh run writes.
  if (!IsString(*resume, "input") ||
      resume->value("input", "") != ResumeInputFingerprint(input)) {
    return false;
  }
  if (json.contains("error")) {
    return json.size() == 4 && IsString(json, "dataset") &&
           IsString(json, "error") && json.value("input", "") == input;
  }
  return IsResultLine(json, input);
}

}  // namespace

std::string ResumeOptionsFingerprint(const std::vector<std::string>& settings) {
  Fnv fnv;
  fnv.Add(std::string("odocal ") + kVersion);
  for (const std::string& setting : settings) fnv.Add(setting);
  return fnv.Hex();
}

std::string ResumeInputFingerprint(const std::string& path) {
  // The directory is opened first: for a dataset (the common input) that
  // is the one look at the path; a file is told by the open failing.
  DIR* const dir = ::opendir(path.c_str());
  if (dir == nullptr) {
    struct stat info;
    if (::stat(path.c_str(), &info) != 0) return "";
    Fnv fnv;
    if (S_ISDIR(info.st_mode)) {
      fnv.Add("directory");  // Unreadable: no entries.
      return fnv.Hex();
    }
    const std::string identity = FileIdentity(info);
    if (identity.empty()) return "";
    fnv.Add(identity);
    return fnv.Hex();
  }
  std::vector<std::string> entries;
  AddDirectoryEntries(dir, path, "", 0, &entries);
  ::closedir(dir);
  std::sort(entries.begin(), entries.end());  // Independent of dir order.
  Fnv fnv;
  fnv.Add("directory");
  for (const std::string& entry : entries) fnv.Add(entry);
  return fnv.Hex();
}

std::string WithResumeKey(const std::string& line,
                          const std::string& options,
                          const std::string& input) {
  const size_t close = line.rfind('}');
  if (close == std::string::npos) return line;
  return line.substr(0, close) + ",\"resume\":{\"options\":\"" + options +
         "\",\"input\":\"" + input + "\"}" + line.substr(close);
}

bool ReadResumableLines(const std::string& path,
                        const std::vector<std::string>& inputs,
                        const std::string& options,
                        std::vector<std::string>* kept,
                        std::string* error) {
  CHECK(kept != nullptr) << "ReadResumableLines: null kept";
  kept->clear();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (errno == ENOENT) return true;
    if (error != nullptr) {
      *error = path + ": cannot read: " + std::strerror(errno);
    }
    return false;
  }
  std::ostringstream content;
  content << in.rdbuf();
  const std::string text = content.str();
  size_t begin = 0;
  while (kept->size() < inputs.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // Cut short: recomputed.
    std::string line = text.substr(begin, end - begin);
    if (!Resumable(line, inputs[kept->size()], options)) break;
    kept->push_back(std::move(line));
    begin = end + 1;
  }
  return true;
}

bool IsBatchErrorLine(const std::string& line) {
  const nlohmann::json json = nlohmann::json::parse(line, nullptr, false);
  return json.is_object() && json.contains("error");
}

}  // namespace odocal
