// The input detector and loader (input.h): one function per format behind
// DetectInputFormat.
#include "odocal/input.h"

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "glog/logging.h"
#include "odocal/bag/bag_reader.h"
#include "odocal/files.h"
#include "odocal/io/manifest_parser.h"
#include "odocal/io/optiodom_reader.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

namespace fs = std::filesystem;
using internal::Fail;

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

InputFormat DetectDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "dataset.yaml", ec)) return InputFormat::kDataset;
  if (fs::exists(dir / "metadata.yaml", ec)) return InputFormat::kRosbag2;
  std::string metadata;
  if (internal::FindOptiOdomMetadata(dir.string(), &metadata)) {
    return InputFormat::kOptiOdom;
  }
  return InputFormat::kNone;
}

// A regular file by its first bytes (a FIFO or a device is not read: util's
// open refuses it), or by its name where the name is the format's own
// (dataset.yaml, <id>_metadata.csv: their directory is the input).
InputFormat DetectFile(const std::string& path, std::string* problem) {
  const std::string name = fs::path(path).filename().string();
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    if (name == "dataset.yaml") return InputFormat::kDataset;
    if (EndsWith(name, "_metadata.csv")) return InputFormat::kOptiOdom;
  }
  InputFile file;
  if (!OpenInputFile(path,
                     std::numeric_limits<uint64_t>::max(),
                     /*directory_allowed=*/false,
                     &file,
                     nullptr)) {
    return InputFormat::kNone;
  }
  uint8_t magic[16] = {};
  const ssize_t got = ::pread(file.fd, magic, sizeof(magic), 0);
  ::close(file.fd);
  const bag::BagMagic kind =
      bag::DetectBagMagic(magic, got > 0 ? size_t(got) : 0);
  switch (kind) {
    case bag::BagMagic::kMcap:
      return InputFormat::kMcap;
    case bag::BagMagic::kRos1:
      return InputFormat::kRos1Bag;
    case bag::BagMagic::kSqlite3:
      return InputFormat::kSqlite3;
    case bag::BagMagic::kRos1OtherVersion:
      Fail(problem, path + ": " + bag::BagMagicProblem(kind));
      return InputFormat::kRos1Bag;
    case bag::BagMagic::kZstd:
      Fail(problem, path + ": " + bag::BagMagicProblem(kind));
      return InputFormat::kNone;
    case bag::BagMagic::kNone:
      break;
  }
  return InputFormat::kNone;
}

// The formats' loaders.
bool LoadConfigBags(const InputOptions& options,
                    Dataset* dataset,
                    ImportReport* report,
                    std::string* error) {
  const ImportConfig& config = *options.config;
  if (config.bags.empty()) {
    return Fail(error,
                config.path + ": bags: missing: " + options.bags_hint +
                    " or list the recordings in the config (bags: [PATH, "
                    "...], docs/ros.md)");
  }
  return ImportBags(config.bags, config, dataset, report, error);
}

bool LoadBag(const std::string& path,
             const InputOptions& options,
             Dataset* dataset,
             ImportReport* report,
             std::string* error) {
  if (options.config == nullptr) {
    return Fail(error,
                path + ": a ROS bag; " + options.config_hint +
                    " to say which topics are the wheels and the ground "
                    "truth (docs/ros.md; 'odocal bag-info " +
                    path + "' lists them)");
  }
  return ImportBag(path, *options.config, dataset, report, error);
}

bool LoadDatasetInput(const std::string& path,
                      const InputOptions& options,
                      Dataset* dataset,
                      std::string* error) {
  if (options.config != nullptr) {
    return Fail(error,
                path +
                    ": not a ROS bag (.mcap, rosbag2 directory or .db3, "
                    "ROS 1 .bag), and --config applies to bags only");
  }
  // LoadDataset tells dataset.yaml from OptiOdom itself, and names what is
  // missing where the path is neither.
  return LoadDataset(path, options.load, dataset, error);
}

}  // namespace

const char* InputFormatName(InputFormat format) {
  switch (format) {
    case InputFormat::kNone:
      return "none";
    case InputFormat::kDataset:
      return "dataset";
    case InputFormat::kOptiOdom:
      return "optiodom";
    case InputFormat::kMcap:
      return "mcap";
    case InputFormat::kRosbag2:
      return "rosbag2";
    case InputFormat::kSqlite3:
      return "sqlite3";
    case InputFormat::kRos1Bag:
      return "ros1";
  }
  return "none";
}

bool IsBagFormat(InputFormat format) {
  return format == InputFormat::kMcap || format == InputFormat::kRosbag2 ||
         format == InputFormat::kSqlite3 || format == InputFormat::kRos1Bag;
}

InputFormat DetectInputFormat(const std::string& path, std::string* problem) {
  if (problem != nullptr) problem->clear();
  std::error_code ec;
  if (fs::is_directory(path, ec)) return DetectDirectory(path);
  return DetectFile(path, problem);
}

bool LoadInput(const std::string& path,
               const InputOptions& options,
               Dataset* dataset,
               ImportReport* report,
               std::string* error) {
  CHECK(dataset != nullptr) << "LoadInput(" << path << "): null dataset";
  if (options.config != nullptr && path == options.config->path) {
    return LoadConfigBags(options, dataset, report, error);
  }
  std::string ignored_error;
  if (error == nullptr) error = &ignored_error;
  // A dataset directory (the common input) is told by its dataset.yaml
  // opening: no stat of the path or of dataset.yaml first. Anything else
  // (no dataset.yaml, one that does not open, a file) goes to the detector.
  if (options.config == nullptr && !path.empty()) {
    bool loaded = false;
    std::string open_error;
    if (internal::LoadManifestIfItOpens(
            path, options.load, dataset, &loaded, error, &open_error)) {
      return loaded;
    }
  }
  // DetectInputFormat, keeping what its stat of the path found: a
  // directory holding dataset.yaml goes to the dataset reader without
  // LoadDataset's own stat of it.
  std::string problem;
  std::error_code ec;
  const bool directory = fs::is_directory(path, ec);
  const InputFormat format =
      directory ? DetectDirectory(path) : DetectFile(path, &problem);
  if (!problem.empty()) return Fail(error, problem);
  if (IsBagFormat(format)) {
    return LoadBag(path, options, dataset, report, error);
  }
  if (directory && format == InputFormat::kDataset &&
      options.config == nullptr) {
    return internal::LoadDatasetDirectory(path, options.load, dataset, error);
  }
  return LoadDatasetInput(path, options, dataset, error);
}

}  // namespace odocal
