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
#include "odocal/util/paths.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

namespace fs = std::filesystem;

// A run file named in dataset.yaml, resolved (util/paths.h, the path guard
// the bag readers share).
using RunFile = NamedFile;

class ManifestParser {
 public:
  ManifestParser(std::string dir,
                 std::string manifest_name,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error)
      : dir_(std::move(dir)),
        options_(options),
        fields_(std::move(manifest_name), error, &dataset->warnings),
        dataset_(dataset),
        error_(error) {}

  bool Parse(const YAML::Node& root);

 private:
  bool ParseRobot(const YAML::Node& root);
  bool ParseRelativeMotionsRobot(const YAML::Node& robot);
  bool ParseWheelDiameters(const YAML::Node& robot);
  bool ParseCounterBits(const YAML::Node& robot);
  bool ParseSkidSteer(const YAML::Node& robot);
  bool ParseGroundTruthSensor(const YAML::Node& root);
  bool ParseExperiment(const YAML::Node& root);
  bool ParseMeasurement(const YAML::Node& root);
  bool ParseTruth(const YAML::Node& root);
  bool ParseTruthOfMotions(const YAML::Node& truth);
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
               RunFile* run_file);
  // Makes canonical_dir_ (once) and gives the run files read so far, keyed
  // by their plain name, their canonical key.
  void ResolveDirectory();
  bool LoadEncoders(const YAML::Node& node,
                    const std::string& key,
                    const std::string& file,
                    DatasetRun* run);
  bool LoadMotions(const YAML::Node& node,
                   const std::string& key,
                   const std::string& file,
                   DatasetRun* run);
  bool LoadGroundTruth(const YAML::Node& node,
                       const std::string& key,
                       const std::string& file,
                       DatasetRun* run);

  const std::string dir_;
  // Canonical(dir_), made when a run file's name is not plain (util/
  // paths.h, IsPlainNameInDir): until then the run files are plain names
  // in dir_, keyed "\0<name>" in the maps below (no canonical path starts
  // with NUL), which ResolveDirectory turns into Canonical(dir_) / <name>.
  fs::path canonical_dir_;
  bool directory_resolved_ = false;
  const LoadOptions options_;
  const YamlFieldReader fields_;
  Dataset* dataset_;
  std::string* error_;
  double commanded_samples_ = 0.0;
  // The index in dataset_->runs of the run whose log was read from a file,
  // by canonical path: a CSV named by several runs is read once.
  std::map<std::string, size_t> encoder_logs_;
  std::map<std::string, size_t> trajectories_;
  std::map<std::string, size_t> motion_logs_;
  // The run whose motions log was read first (relative motions): all runs
  // must be of one sensor kind, with position or yaw-only.
  std::string first_motions_key_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_IO_MANIFEST_PARSER_IMPL_H_
