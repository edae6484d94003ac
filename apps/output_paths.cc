#include "apps/output_paths.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "odocal/files.h"

namespace odocal::apps {
namespace {

namespace fs = std::filesystem;

// The files a dataset input stands for: the path itself and, for a
// directory, its dataset.yaml and every .csv file under it (at most a few
// levels: run logs sit beside dataset.yaml or in a subdirectory).
std::vector<std::string> ExpandInput(const std::string& input) {
  std::vector<std::string> files = {input};
  std::error_code code;
  if (!fs::is_directory(input, code)) return files;
  files.push_back((fs::path(input) / "dataset.yaml").string());
  fs::recursive_directory_iterator it(input, code), end;
  for (; !code && it != end; it.increment(code)) {
    if (it.depth() > 2) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->path().extension() == ".csv") files.push_back(it->path().string());
  }
  return files;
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

}  // namespace

bool SamePath(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return a == b;
  struct stat info_a, info_b;
  if (::stat(a.c_str(), &info_a) == 0 && ::stat(b.c_str(), &info_b) == 0) {
    return info_a.st_dev == info_b.st_dev && info_a.st_ino == info_b.st_ino;
  }
  std::error_code code_a, code_b;
  const fs::path canonical_a = fs::weakly_canonical(fs::absolute(a), code_a);
  const fs::path canonical_b = fs::weakly_canonical(fs::absolute(b), code_b);
  return !code_a && !code_b && canonical_a == canonical_b;
}

bool CheckOutputPaths(const std::vector<OutputPath>& outputs,
                      const std::vector<std::string>& inputs,
                      std::string* error) {
  std::vector<std::string> input_files;
  for (const std::string& input : inputs) {
    for (std::string& file : ExpandInput(input)) {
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
    for (const std::string& input : input_files) {
      if (output.path != "-" && SamePath(output.path, input)) {
        *error = "--" + output.flag + " would overwrite the input " + input;
        return false;
      }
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
    std::cerr << "odocal: " << error << "\n";
    return false;
  }
  std::cerr << "odocal: wrote " << dataset.runs.size() << " runs to " << out
            << "\n";
  return true;
}

}  // namespace odocal::apps
