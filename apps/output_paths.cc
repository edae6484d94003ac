#include "apps/output_paths.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>

#include "odocal/files.h"

namespace odocal::apps {
namespace {

namespace fs = std::filesystem;

// weakly_canonical(absolute(path)), or empty when that fails.
fs::path CanonicalOrEmpty(const fs::path& path) {
  std::error_code code;
  fs::path canonical = fs::weakly_canonical(fs::absolute(path), code);
  return code ? fs::path() : canonical;
}

// An input file and, when it came cheaply, the path SamePath would compare
// (empty: made when a comparison needs it).
struct InputFile {
  std::string path;
  fs::path canonical;
};

// An entry of a listed directory: its path (the directory's / its name),
// and whether it is no symbolic link (from the listing's file type; an
// lstat only where the file system gives none).
struct ListedFile {
  fs::path path;
  bool plain = false;
};

// The type (DT_DIR, DT_LNK, ...) of the entry 'entry' of the open directory
// 'dir', from the listing or, when it gives none, an lstat; DT_UNKNOWN when
// that fails.
unsigned char EntryType(DIR* dir, const struct dirent& entry) {
  if (entry.d_type != DT_UNKNOWN) return entry.d_type;
  struct stat info;
  if (::fstatat(::dirfd(dir), entry.d_name, &info, AT_SYMLINK_NOFOLLOW) != 0) {
    return DT_UNKNOWN;
  }
  return S_ISDIR(info.st_mode)   ? DT_DIR
         : S_ISLNK(info.st_mode) ? DT_LNK
                                 : DT_REG;
}

// Lists the open directory 'dir' (named 'dir_path', at 'depth' below the
// input) and the directories in it (real ones, not links to one), depth
// first in directory order, as std::filesystem's
// recursive_directory_iterator did here before: entries to depth 2 go to
// 'files', deeper ones are skipped (their directory is read), and a
// directory that cannot be opened or read ends the listing (returns false;
// what was listed stays). At depth 0, '*manifest' becomes dataset.yaml's
// entry, if any.
bool ListDirectory(DIR* dir,
                   const fs::path& dir_path,
                   int depth,
                   std::vector<ListedFile>* files,
                   ListedFile* manifest) {
  for (;;) {
    errno = 0;
    const struct dirent* entry = ::readdir(dir);
    if (entry == nullptr) return errno == 0;
    const std::string_view name = entry->d_name;
    if (name == "." || name == ".." || depth > 2) continue;
    const unsigned char type = EntryType(dir, *entry);
    // Plain: known to be no symbolic link.
    ListedFile file{dir_path / entry->d_name,
                    type != DT_LNK && type != DT_UNKNOWN};
    if (depth == 0 && name == "dataset.yaml") *manifest = file;
    if (type == DT_DIR) {
      files->push_back(file);
      DIR* const child = ::opendir(file.path.c_str());
      if (child == nullptr) return false;
      const bool listed =
          ListDirectory(child, file.path, depth + 1, files, manifest);
      ::closedir(child);
      if (!listed) return false;
    } else {
      files->push_back(std::move(file));
    }
  }
}

// The files a dataset input stands for: the path itself and, for a
// directory, its dataset.yaml and every .csv file under it (at most a few
// levels: run logs sit beside dataset.yaml or in a subdirectory). The
// directory is resolved once; a file under it that is no symbolic link
// resolves to that / its relative path (the listing does not follow
// directory links), which saves a walk over every component per file: a
// fleet of 1500 datasets has 12 000 such files (docs/performance.md).
// The directory is opened first (a file is told by the open failing), and
// whether dataset.yaml is a link comes from its listing. Without 'resolve'
// no path is resolved (the canonical paths stay empty): every output exists,
// so OutputMatcher compares the inputs by their inode, and resolves the
// path of one only where its stat fails.
void ExpandInput(const std::string& input,
                 bool resolve,
                 std::vector<InputFile>* files) {
  files->push_back({input, fs::path()});
  std::error_code code;
  DIR* const dir = ::opendir(input.c_str());
  if (dir == nullptr && !fs::is_directory(input, code)) return;
  fs::path dir_canonical;
  if (resolve) {
    // A directory: weakly_canonical is canonical for a path that exists.
    dir_canonical = fs::canonical(fs::absolute(input), code);
    if (code) dir_canonical.clear();
  }
  files->back().canonical = dir_canonical;
  const fs::path manifest = fs::path(input) / "dataset.yaml";
  std::vector<ListedFile> listed;
  ListedFile manifest_entry;
  const bool complete =
      dir != nullptr &&
      ListDirectory(dir, fs::path(input), 0, &listed, &manifest_entry);
  if (dir != nullptr) ::closedir(dir);
  bool manifest_plain = true;  // Also when it is missing.
  if (!manifest_entry.path.empty()) {
    manifest_plain = manifest_entry.plain;
  } else if (!complete && !dir_canonical.empty()) {
    const fs::file_status status = fs::symlink_status(manifest, code);
    manifest_plain = status.type() == fs::file_type::not_found ||
                     (!code && status.type() != fs::file_type::symlink);
  }
  files->push_back({manifest.string(),
                    manifest_plain && !dir_canonical.empty()
                        ? dir_canonical / "dataset.yaml"
                        : fs::path()});
  for (const ListedFile& file : listed) {
    if (file.path.extension() != ".csv") continue;
    files->push_back({file.path.string(),
                      file.plain && !dir_canonical.empty()
                          ? dir_canonical / file.path.lexically_relative(input)
                          : fs::path()});
  }
}

// The absolute, normalised 'path' without a trailing separator, symbolic
// links of its existing part resolved.
fs::path Normalised(const std::string& path) {
  std::error_code code;
  fs::path result = fs::weakly_canonical(fs::absolute(path), code);
  if (code) result = fs::absolute(path).lexically_normal();
  if (result.filename().empty()) result = result.parent_path();
  return result;
}

// True when 'dir' may be replaced by a dataset: it holds nothing but what
// WriteDataset writes (dataset.yaml, *.csv), or nothing.
bool HoldsOnlyADataset(const fs::path& dir) {
  std::error_code code;
  for (fs::directory_iterator it(dir, code), end; !code && it != end;
       it.increment(code)) {
    const fs::path& name = it->path();
    if (!it->is_regular_file(code) ||
        (name.filename() != "dataset.yaml" && name.extension() != ".csv")) {
      return false;
    }
  }
  return !code;
}

// Removes the temporary directory 'tmp' and fails with 'what'.
bool Discard(const std::string& tmp,
             const std::string& what,
             std::string* error) {
  std::error_code ignored;
  fs::remove_all(tmp, ignored);
  ForgetTemporary(tmp);
  *error = what;
  return false;
}

// WriteDatasetDirectory without the messages.
bool WriteDirectoryWhole(const Dataset& dataset,
                         const std::string& out,
                         std::string* error) {
  const fs::path target = Normalised(out);
  std::error_code code;
  if (!fs::create_directories(target.parent_path(), code) && code) {
    *error =
        target.parent_path().string() + ": cannot create: " + code.message();
    return false;
  }
  const std::string not_dataset =
      out +
      ": exists and holds more than an odocal dataset (dataset.yaml, "
      "*.csv); give a new directory";
  if (fs::exists(target, code) && !HoldsOnlyADataset(target)) {
    *error = not_dataset;
    return false;
  }
  std::string tmp = target.string() + ".tmp.XXXXXX";
  if (!CreateTemporary(tmp,
                       [&tmp]() { return ::mkdtemp(tmp.data()) != nullptr; })) {
    *error =
        out + ": cannot create a directory beside it: " + std::strerror(errno);
    return false;
  }
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(tmp.c_str(), 0777 & ~mask);  // mkdtemp makes it 0700.
  std::string written_error;
  if (!WriteDataset(dataset, tmp, &written_error)) {
    for (size_t at; (at = written_error.find(tmp)) != std::string::npos;) {
      written_error.replace(at, tmp.size(), out);
    }
    return Discard(tmp, written_error, error);
  }
  if (std::rename(tmp.c_str(), target.c_str()) == 0) {
    ForgetTemporary(tmp);
    return true;
  }
  if (errno != EEXIST && errno != ENOTEMPTY) {
    return Discard(tmp, out + ": cannot write: " + std::strerror(errno), error);
  }
  // 'out' exists (from before, or from another writer meanwhile): exchange
  // it with the new directory in one step, then remove the old content.
  if (!HoldsOnlyADataset(target)) return Discard(tmp, not_dataset, error);
  if (::renameat2(
          AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) !=
      0) {
    return Discard(
        tmp, out + ": cannot replace: " + std::strerror(errno), error);
  }
  fs::remove_all(tmp, code);
  ForgetTemporary(tmp);
  return true;
}

// /dev/null may take several outputs.
bool IsCharDevice(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISCHR(info.st_mode);
}

// SamePath(output, input.path) for many inputs, with the output's stat and
// canonical path made once and each input's at most once.
class OutputMatcher {
 public:
  explicit OutputMatcher(const std::string& output)
      : output_(output),
        output_exists_(::stat(output.c_str(), &output_info_) == 0),
        output_canonical_(CanonicalOrEmpty(output)) {}

  bool Matches(const InputFile& input) const {
    if (output_ == "-" || input.path == "-") return output_ == input.path;
    if (output_exists_) {
      struct stat info;
      if (::stat(input.path.c_str(), &info) == 0) {
        return info.st_dev == output_info_.st_dev &&
               info.st_ino == output_info_.st_ino;
      }
    }
    // As SamePath: the normalised absolute paths, when both resolve.
    if (output_canonical_.empty()) return false;
    const fs::path canonical = input.canonical.empty()
                                   ? CanonicalOrEmpty(input.path)
                                   : input.canonical;
    return !canonical.empty() && canonical == output_canonical_;
  }

 private:
  const std::string output_;
  struct stat output_info_ = {};
  const bool output_exists_;
  const fs::path output_canonical_;
};

// The number of parts CheckOutputPaths splits 'n' inputs into: one per
// thread, at least kMinInputsPerPart inputs each (a thread costs about as
// much as listing a few small directories).
size_t PartCount(size_t n, int threads) {
  constexpr size_t kMinInputsPerPart = 64;
  return std::max<size_t>(1,
                          std::min<size_t>(threads > 1 ? size_t(threads) : 1,
                                           n / kMinInputsPerPart));
}

// Calls work(part, begin, end) for 'parts' contiguous ranges of [0, n), the
// first on this thread and the others on threads of their own; returns when
// all are done, rethrowing the first part's exception, if any, here.
template <typename Work>
void InParts(size_t n, size_t parts, const Work& work) {
  std::vector<std::exception_ptr> failures(parts);
  const auto run = [&](size_t part) {
    try {
      work(part, n * part / parts, n * (part + 1) / parts);
    } catch (...) {
      failures[part] = std::current_exception();
    }
  };
  std::vector<std::thread> others;
  for (size_t part = 1; part < parts; ++part) others.emplace_back(run, part);
  run(0);
  for (std::thread& thread : others) thread.join();
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace

bool SamePath(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return a == b;
  struct stat info_a, info_b;
  if (::stat(a.c_str(), &info_a) == 0 && ::stat(b.c_str(), &info_b) == 0) {
    return info_a.st_dev == info_b.st_dev && info_a.st_ino == info_b.st_ino;
  }
  const fs::path canonical_a = CanonicalOrEmpty(a);
  const fs::path canonical_b = CanonicalOrEmpty(b);
  return !canonical_a.empty() && !canonical_b.empty() &&
         canonical_a == canonical_b;
}

bool CheckOutputPaths(const std::vector<OutputPath>& outputs,
                      const std::vector<std::string>& inputs,
                      std::string* error,
                      int threads) {
  // The inputs' canonical paths are compared only with an output that does
  // not exist (OutputMatcher); when every output exists they are not made.
  bool resolve = false;
  for (const OutputPath& output : outputs) {
    struct stat info;
    resolve = resolve || (!output.path.empty() && output.path != "-" &&
                          ::stat(output.path.c_str(), &info) != 0);
  }
  const size_t parts = PartCount(inputs.size(), threads);
  std::vector<std::vector<InputFile>> part_files(parts);
  InParts(inputs.size(), parts, [&](size_t part, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      ExpandInput(inputs[k], resolve, &part_files[part]);
    }
  });
  std::vector<InputFile> input_files = std::move(part_files[0]);
  for (size_t part = 1; part < parts; ++part) {
    for (InputFile& file : part_files[part]) {
      input_files.push_back(std::move(file));
    }
  }
  for (size_t i = 0; i < outputs.size(); ++i) {
    const OutputPath& output = outputs[i];
    if (output.path.empty()) continue;
    for (size_t j = 0; j < i; ++j) {
      if (!outputs[j].path.empty() && !IsCharDevice(output.path) &&
          SamePath(outputs[j].path, output.path)) {
        *error = "--" + outputs[j].flag + " and --" + output.flag +
                 " both write to " + output.path;
        return false;
      }
    }
    if (output.path == "-") continue;
    const OutputMatcher matcher(output.path);
    // Per part, the first of its files that matches (end: none).
    const size_t n = input_files.size();
    std::vector<size_t> first_match(parts, n);
    InParts(n, parts, [&](size_t part, size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) {
        if (matcher.Matches(input_files[k])) {
          first_match[part] = k;
          return;
        }
      }
    });
    const size_t match =
        *std::min_element(first_match.begin(), first_match.end());
    if (match < n) {
      *error = "--" + output.flag + " would overwrite the input " +
               input_files[match].path;
      return false;
    }
  }
  return true;
}

bool CheckDatasetOutput(const std::string& out,
                        const std::vector<std::string>& inputs,
                        std::string* error) {
  if (IsStreamPath(out)) {
    *error = "--out=" + out +
             ": a dataset is a directory (dataset.yaml and its CSV files), "
             "not a stream; give a directory";
    return false;
  }
  std::error_code code;
  if (fs::exists(out, code) && !fs::is_directory(out, code)) {
    *error = "--out=" + out + ": exists and is not a directory";
    return false;
  }
  const fs::path dir = Normalised(out);
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const fs::path file = Normalised(input);
    const auto [d, f] =
        std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
    if (d == dir.end()) {
      *error = "--out=" + out + " would overwrite the input " + input +
               " (the dataset directory holds it); give another directory";
      return false;
    }
  }
  return true;
}

bool WriteDatasetDirectory(const Dataset& dataset, const std::string& out) {
  std::string error;
  if (!WriteDirectoryWhole(dataset, out, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return false;
  }
  std::cerr << "odocal: wrote " << dataset.runs.size() << " runs to " << out
            << "\n";
  return true;
}

}  // namespace odocal::apps
