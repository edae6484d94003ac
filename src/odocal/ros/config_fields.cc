#include "odocal/ros/config_fields.h"

#include "odocal/io/csv.h"
#include "odocal/io/truth_sensor_fields.h"

namespace odocal::internal {

bool GetChoice(const YamlFieldReader& reader,
               const YAML::Node& map,
               const std::string& path,
               const std::string& key,
               const std::vector<std::string>& choices,
               int* index) {
  std::string text = choices[0];
  if (!reader.GetString(map, path, key, false, &text)) return false;
  for (size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == text) {
      *index = int(i);
      return true;
    }
  }
  std::string list;
  for (const std::string& choice : choices) {
    list += (list.empty() ? "" : " | ") + choice;
  }
  return reader.Fail(YamlFieldReader::Join(path, key),
                     "expected " + list + ", got " + QuoteForMessage(text),
                     map[key]);
}

bool RefuseUnused(const YamlFieldReader& reader,
                  const YAML::Node& map,
                  const std::string& path,
                  const std::string& key,
                  bool used,
                  const std::string& why) {
  if (used || !map[key].IsDefined()) return true;
  return reader.Fail(YamlFieldReader::Join(path, key), why, map[key]);
}

bool ParseMotionInterval(const YamlFieldReader& reader,
                         const YAML::Node& experiment,
                         ImportConfig* config) {
  const bool motions = config->type == ExperimentType::kRelativeMotions;
  if (!RefuseUnused(reader,
                    experiment,
                    "experiment",
                    "interval_s",
                    motions,
                    "only for type relative_motions") ||
      !reader.GetNumber(experiment,
                        "experiment",
                        "interval_s",
                        false,
                        true,
                        &config->interval_s)) {
    return false;
  }
  if (config->interval_s > kMaxMotionInterval_s) {
    return reader.Fail("experiment.interval_s",
                       "at most 10 s: a drifting sensor's motions are "
                       "trusted over short intervals only",
                       experiment["interval_s"]);
  }
  return true;
}

bool ParseDrifts(const YamlFieldReader& reader,
                 const YAML::Node& truth,
                 ImportConfig* config) {
  int drifts = 0;
  if (!GetChoice(reader,
                 truth,
                 "ground_truth",
                 "drifts",
                 {"false", "true"},
                 &drifts)) {
    return false;
  }
  config->truth.drifts = drifts == 1;
  const bool motions = config->type == ExperimentType::kRelativeMotions;
  if (config->truth.drifts && !motions) {
    return reader.Fail("ground_truth.drifts",
                       "only with experiment type relative_motions (a "
                       "drifting odometry gives short-interval motions, not "
                       "poses to end runs with)",
                       truth["drifts"]);
  }
  if (motions && !config->truth.drifts) {
    return reader.Fail("ground_truth.drifts",
                       "missing: type relative_motions trusts only the "
                       "sensor's short-interval motions (drifts: true)",
                       truth);
  }
  return true;
}

bool ParseGyro(const YamlFieldReader& reader,
               const YAML::Node& root,
               ImportConfig* config) {
  YAML::Node map;
  GyroConfig& gyro = config->gyro;
  bool present = false;
  int stamp = 0;
  GroundTruthSensor clock;
  if (!reader.GetMap(root, "", "gyro", false, &map, &present)) return false;
  if (!present) return true;
  if (config->type != ExperimentType::kRelativeMotions) {
    return reader.Fail(
        "gyro", "only with experiment type relative_motions", map);
  }
  if (config->truth.source != TruthSource::kNone) {
    return reader.Fail("gyro",
                       "give ground_truth (drifts: true) or gyro, not both: "
                       "a relative_motions dataset holds one sensor",
                       map);
  }
  if (!reader.CheckKeys(
          map, "gyro", {"topic", "stamp", "clock_offset_s"}, false) ||
      !reader.GetString(map, "gyro", "topic", true, &gyro.topic) ||
      !GetChoice(reader, map, "gyro", "stamp", {"header", "log"}, &stamp) ||
      !ParseGroundTruthSensorKeys(reader, map, "gyro", &clock)) {
    return false;
  }
  gyro.stamp = static_cast<StampSource>(stamp);
  gyro.clock_offset_fixed = clock.clock_offset_fixed;
  gyro.clock_offset_s = clock.clock_offset_s;
  return true;
}

bool CheckMotionSensor(const YamlFieldReader& reader,
                       const YAML::Node& root,
                       const ImportConfig& config) {
  if (root["runs"].IsDefined()) {
    return reader.Fail("runs",
                       "not used by type relative_motions (no rests: "
                       "experiment.interval_s cuts the intervals)",
                       root["runs"]);
  }
  if (config.truth.source == TruthSource::kNone && config.gyro.topic.empty()) {
    return reader.Fail("experiment.type",
                       "relative_motions needs ground_truth with drifts: "
                       "true (a lidar or visual odometry) or gyro: {topic}",
                       root["experiment"]);
  }
  return true;
}

}  // namespace odocal::internal
