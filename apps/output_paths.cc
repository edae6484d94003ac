#include "apps/output_paths.h"

#include <sys/stat.h>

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
