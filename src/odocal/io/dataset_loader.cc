// LoadDataset: finds what a path holds and hands it to its reader: an odocal
// dataset (dataset.yaml, io/manifest_parser.h) or, detected automatically, an
// OptiOdom recording directory (io/optiodom_reader.h).
#include <filesystem>
#include <system_error>

#include "glog/logging.h"
#include "odocal/dataset.h"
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
  std::error_code ignored;
  const std::string name = fs::path(*dir).filename().string();
  if (fs::is_regular_file(*dir, ignored) &&
      (name == "dataset.yaml" || EndsWith(name, "_metadata.csv"))) {
    *dir = fs::path(*dir).parent_path().string();
    if (dir->empty()) *dir = ".";
  }
  if (!fs::is_directory(*dir, ignored)) {
    *error = *dir + ": " +
             (fs::is_regular_file(*dir, ignored) ? "not a dataset directory"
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

bool LoadDataset(const std::string& path,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error) {
  CHECK(dataset != nullptr) << "LoadDataset(" << path << "): null dataset";
  std::string ignored_error;
  if (error == nullptr) error = &ignored_error;
  std::string dir;
  if (!internal::FindDatasetDirectory(path, &dir, error)) return false;
  const std::string manifest =
      (std::filesystem::path(dir) / "dataset.yaml").string();
  std::error_code ignored;
  // A dataset.yaml that is there but unreadable is reported as such by
  // ReadBoundedFile, not as missing.
  if (!std::filesystem::exists(
          std::filesystem::symlink_status(manifest, ignored))) {
    return internal::LoadWithoutManifest(dir, manifest, dataset, error);
  }
  std::string text;
  if (!internal::ReadBoundedFile(
          manifest, internal::kMaxManifestBytes, &text, error)) {
    return false;
  }
  return internal::ParseManifest(text, dir, manifest, options, dataset, error);
}

bool LoadDataset(const std::string& path,
                 Dataset* dataset,
                 std::string* error) {
  return LoadDataset(path, LoadOptions{}, dataset, error);
}

}  // namespace odocal
