// LoadDataset: finds what a path holds and hands it to its reader: an odocal
// dataset (dataset.yaml, io/manifest_parser.h) or, detected automatically, an
// OptiOdom recording directory (io/optiodom_reader.h).
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "glog/logging.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/io/csv.h"
#include "odocal/io/manifest_parser.h"
#include "odocal/io/optiodom_reader.h"

namespace odocal {
namespace internal {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The dataset directory 'path' names: the path itself or, for the path of a
// dataset.yaml or an OptiOdom <id>_metadata.csv, its directory. Trailing
// slashes are dropped. Fails when that is no directory.
bool FindDatasetDirectory(const std::string& path,
                          std::string* dir,
                          std::string* error) {
  *dir = path;
  while (dir->size() > 1 && dir->back() == '/') dir->pop_back();
  if (dir->empty()) {
    *error = "(empty path): not a dataset directory";
    return false;
  }
  // One stat answers both questions of the path (file? directory?).
  std::error_code ignored;
  fs::file_status status = fs::status(*dir, ignored);
  const std::string name = fs::path(*dir).filename().string();
  if (fs::is_regular_file(status) &&
      (name == "dataset.yaml" || EndsWith(name, "_metadata.csv"))) {
    *dir = fs::path(*dir).parent_path().string();
    if (dir->empty()) *dir = ".";
    status = fs::status(*dir, ignored);
  }
  if (!fs::is_directory(status)) {
    *error = *dir + ": " +
             (fs::is_regular_file(status) ? "not a dataset directory"
                                          : "no such directory");
    return false;
  }
  return true;
}

// Loads 'dir' holding no readable dataset.yaml: an OptiOdom recording, or
// an error naming the missing 'manifest'.
bool LoadWithoutManifest(const std::string& dir,
                         const std::string& manifest,
                         Dataset* dataset,
                         std::string* error) {
  std::string metadata;
  if (FindOptiOdomMetadata(dir, &metadata)) {
    return LoadOptiOdom(dir, dataset, error);
  }
  *error = manifest +
           ": missing (the directory holds neither dataset.yaml nor an "
           "OptiOdom <id>_metadata.csv)";
  return false;
}

}  // namespace
}  // namespace internal

bool internal::LoadManifestIfItOpens(const std::string& path,
                                     const LoadOptions& options,
                                     Dataset* dataset,
                                     bool* loaded,
                                     std::string* error,
                                     std::string* open_error) {
  std::string dir = path;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const std::string manifest =
      (std::filesystem::path(dir) / "dataset.yaml").string();
  InputFile file;
  if (!OpenInputFile(manifest,
                     kMaxManifestBytes,
                     /*directory_allowed=*/false,
                     &file,
                     open_error)) {
    return false;
  }
  std::string text;
  *loaded = ReadAndClose(manifest, file, kMaxManifestBytes, &text, error) &&
            ParseManifest(text, dir, manifest, options, dataset, error);
  return true;
}

bool internal::LoadDatasetDirectory(const std::string& path,
                                    const LoadOptions& options,
                                    Dataset* dataset,
                                    std::string* error) {
  // Opened first: a dataset.yaml that is there but unreadable is reported
  // as such, not as missing; only when the open fails does an lstat tell a
  // missing one (no dataset.yaml: OptiOdom or the error naming it) from one
  // that is there (a dangling link included).
  bool loaded = false;
  std::string open_error;
  if (LoadManifestIfItOpens(
          path, options, dataset, &loaded, error, &open_error)) {
    return loaded;
  }
  std::string dir = path;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const std::string manifest =
      (std::filesystem::path(dir) / "dataset.yaml").string();
  std::error_code ignored;
  if (!std::filesystem::exists(
          std::filesystem::symlink_status(manifest, ignored))) {
    return LoadWithoutManifest(dir, manifest, dataset, error);
  }
  *error = open_error;
  return false;
}

bool LoadDataset(const std::string& path,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error) {
  CHECK(dataset != nullptr) << "LoadDataset(" << path << "): null dataset";
  std::string ignored_error;
  if (error == nullptr) error = &ignored_error;
  std::string dir;
  if (!internal::FindDatasetDirectory(path, &dir, error)) return false;
  return internal::LoadDatasetDirectory(dir, options, dataset, error);
}

bool LoadDataset(const std::string& path,
                 Dataset* dataset,
                 std::string* error) {
  return LoadDataset(path, LoadOptions{}, dataset, error);
}

}  // namespace odocal
