// Pieces of the import config's parser (config.cc) that stand alone: a
// choice among fixed texts, the refusal of a key the chosen source does not
// use, and the keys of a relative-motions session (experiment.interval_s,
// ground_truth.drifts, gyro; docs/ros.md, "Relative motions").
//
// Units & frames: interval_s and clock_offset_s in seconds.
#ifndef ODOCAL_ROS_CONFIG_FIELDS_H_
#define ODOCAL_ROS_CONFIG_FIELDS_H_

#include <string>
#include <vector>

#include "odocal/io/yaml_fields.h"
#include "odocal/ros_import.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

// Relative motions: an interval longer than this is refused (a drifting
// sensor's motion is trusted over short intervals only).
constexpr double kMaxMotionInterval_s = 10.0;

// A text out of 'choices' (the first is the default when absent) into
// '*index'; anything else is refused, listing the choices.
bool GetChoice(const YamlFieldReader& reader,
               const YAML::Node& map,
               const std::string& path,
               const std::string& key,
               const std::vector<std::string>& choices,
               int* index);

// Refuses 'key' in 'map' unless 'used' ("... only with source ticks").
bool RefuseUnused(const YamlFieldReader& reader,
                  const YAML::Node& map,
                  const std::string& path,
                  const std::string& key,
                  bool used,
                  const std::string& why);

// experiment.interval_s: only for type relative_motions, positive, at most
// kMaxMotionInterval_s.
bool ParseMotionInterval(const YamlFieldReader& reader,
                         const YAML::Node& experiment,
                         ImportConfig* config);

// ground_truth.drifts: true exactly when the type is relative_motions.
bool ParseDrifts(const YamlFieldReader& reader,
                 const YAML::Node& truth,
                 ImportConfig* config);

// gyro: {topic, stamp, clock_offset_s}: only for type relative_motions and
// never together with ground_truth.
bool ParseGyro(const YamlFieldReader& reader,
               const YAML::Node& root,
               ImportConfig* config);

// A relative-motions config: no runs section (no rests) and one motion
// sensor, ground_truth with drifts or gyro.
bool CheckMotionSensor(const YamlFieldReader& reader,
                       const YAML::Node& root,
                       const ImportConfig& config);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_CONFIG_FIELDS_H_
