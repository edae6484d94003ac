#include "apps/output_paths.h"

#include <sys/stat.h>

#include <filesystem>
#include <iostream>
#include <system_error>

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

// The files a dataset input stands for: the path itself and, for a
// directory, its dataset.yaml and every .csv file under it (at most a few
// levels: run logs sit beside dataset.yaml or in a subdirectory). The
// directory is resolved once; a file under it that is no symbolic link
// resolves to that / its relative path (the iterator does not follow
// directory links), which saves a walk over every component per file: a
// fleet of 1500 datasets has 12 000 such files (docs/performance.md).
void ExpandInput(const std::string& input, std::vector<InputFile>* files) {
  files->push_back({input, fs::path()});
  std::error_code code;
  if (!fs::is_directory(input, code)) return;
  const fs::path dir_canonical = CanonicalOrEmpty(input);
  files->back().canonical = dir_canonical;
  const fs::path manifest = fs::path(input) / "dataset.yaml";
  const fs::file_status manifest_status = fs::symlink_status(manifest, code);
  const bool manifest_plain =
      manifest_status.type() == fs::file_type::not_found ||
      (!code && manifest_status.type() != fs::file_type::symlink);
  files->push_back({manifest.string(),
                    manifest_plain && !dir_canonical.empty()
                        ? dir_canonical / "dataset.yaml"
                        : fs::path()});
  fs::recursive_directory_iterator it(input, code), end;
  for (; !code && it != end; it.increment(code)) {
    if (it.depth() > 2) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->path().extension() != ".csv") continue;
    std::error_code link_code;
    const bool plain = !it->is_symlink(link_code) && !link_code;
    files->push_back({it->path().string(),
                      plain && !dir_canonical.empty()
                          ? dir_canonical / it->path().lexically_relative(input)
                          : fs::path()});
  }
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
                      std::string* error) {
  std::vector<InputFile> input_files;
  for (const std::string& input : inputs) ExpandInput(input, &input_files);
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
    for (const InputFile& input : input_files) {
      if (matcher.Matches(input)) {
        *error =
            "--" + output.flag + " would overwrite the input " + input.path;
        return false;
      }
    }
  }
  return true;
}

bool WriteDatasetDirectory(const Dataset& dataset, const std::string& out) {
  const fs::path parent = fs::path(out).parent_path();
  std::error_code code;
  std::string error;
  if (!parent.empty() && !fs::create_directories(parent, code) && code) {
    error = parent.string() + ": cannot create: " + code.message();
  } else if (WriteDataset(dataset, out, &error)) {
    std::cerr << "odocal: wrote " << dataset.runs.size() << " runs to " << out
              << "\n";
    return true;
  }
  std::cerr << "odocal: " << PrintableText(error) << "\n";
  return false;
}

}  // namespace odocal::apps
