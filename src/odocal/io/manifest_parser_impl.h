// The ManifestParser of ParseManifest (manifest_parser.h), shared by its two
// source files: manifest_parser.cc (robot, experiment, measurement, truth)
// and manifest_runs.cc (runs, their files and logs). Internal to io.
#ifndef ODOCAL_IO_MANIFEST_PARSER_IMPL_H_
#define ODOCAL_IO_MANIFEST_PARSER_IMPL_H_

#include <filesystem>
#include <map>
#include <string>

#include "odocal/dataset.h"
#include "odocal/io/yaml_fields.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

namespace fs = std::filesystem;

// A run file named in dataset.yaml, resolved.
struct RunFile {
  std::string path;       // As messages name it: <dir>/<file>, or absolute.
  std::string canonical;  // Symbolic links and ".." resolved: the cache key.
  bool inside = true;     // Whether it lies inside the dataset directory.
};

// 'path' with symbolic links and ".." resolved as far as it exists.
inline fs::path Canonical(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  if (error) canonical = fs::absolute(path, error).lexically_normal();
  return canonical;
}

// Canonical(full) for full = dir / named, with 'canonical_dir' =
// Canonical(dir) made once per dataset: a plain file name (one component, not
// "." or "..") that is no symbolic link (or does not exist) resolves to
// canonical_dir / named, found with one lstat instead of a walk over every
// component of 'full'; anything else goes to Canonical(full).
inline fs::path CanonicalInDir(const fs::path& canonical_dir,
                               const fs::path& full,
                               const fs::path& named) {
  if (!named.has_parent_path() && !named.has_root_path() &&
      named.has_filename() && named != "." && named != "..") {
    std::error_code error;
    const fs::file_status status = fs::symlink_status(full, error);
    if (status.type() == fs::file_type::not_found ||
        (!error && status.type() != fs::file_type::symlink)) {
      return canonical_dir / named;
    }
  }
  return Canonical(full);
}

// Whether 'path' lies inside 'dir' (both canonical), 'dir' itself excluded.
inline bool IsInside(const fs::path& path, const fs::path& dir) {
  const fs::path relative = path.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

class ManifestParser {
 public:
  ManifestParser(std::string dir,
                 std::string manifest_name,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error)
      : dir_(std::move(dir)),
        canonical_dir_(Canonical(dir_)),
        options_(options),
        fields_(std::move(manifest_name), error, &dataset->warnings),
        dataset_(dataset),
        error_(error) {}

  bool Parse(const YAML::Node& root);

 private:
  bool ParseRobot(const YAML::Node& root);
  bool ParseWheelDiameters(const YAML::Node& robot);
  bool ParseCounterBits(const YAML::Node& robot);
  bool ParseExperiment(const YAML::Node& root);
  bool ParseMeasurement(const YAML::Node& root);
  bool ParseTruth(const YAML::Node& root);
  bool ParseRuns(const YAML::Node& root);
  bool ParseRun(const YAML::Node& node,
                const std::string& path,
                DatasetRun* run);
  bool ParseRunDirection(const YAML::Node& node,
                         const std::string& path,
                         DatasetRun* run);
  bool LoadRunLogs(const YAML::Node& node,
                   const std::string& path,
                   DatasetRun* run);
  bool GenerateCommandedCounts(const YAML::Node& node,
                               const std::string& path,
                               DatasetRun* run);
  bool ParseRunEnd(const YAML::Node& node,
                   const std::string& path,
                   DatasetRun* run);

  bool Resolve(const YAML::Node& node,
               const std::string& key,
               const std::string& file,
               RunFile* run_file) const;
  bool LoadEncoders(const YAML::Node& node,
                    const std::string& key,
                    const std::string& file,
                    DatasetRun* run);
  bool LoadGroundTruth(const YAML::Node& node,
                       const std::string& key,
                       const std::string& file,
                       DatasetRun* run);

  const std::string dir_;
  const fs::path canonical_dir_;  // Canonical(dir_), made once.
  const LoadOptions options_;
  const YamlFieldReader fields_;
  Dataset* dataset_;
  std::string* error_;
  double commanded_samples_ = 0.0;
  // The index in dataset_->runs of the run whose log was read from a file,
  // by canonical path: a CSV named by several runs is read once.
  std::map<std::string, size_t> encoder_logs_;
  std::map<std::string, size_t> trajectories_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_IO_MANIFEST_PARSER_IMPL_H_
