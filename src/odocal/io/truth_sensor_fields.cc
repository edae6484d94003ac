#include "odocal/io/truth_sensor_fields.h"

#include <cmath>

#include "odocal/io/csv.h"

namespace odocal::internal {
namespace {

bool IsEstimate(const YAML::Node& node) {
  return node.IsScalar() && node.Scalar() == "estimate";
}

bool ParseMount(const YamlFieldReader& reader,
                const YAML::Node& map,
                const std::string& path,
                GroundTruthSensor* sensor) {
  const YAML::Node node = map["mount"];
  sensor->mount_fixed = false;
  sensor->mount = Pose2{};
  if (!node.IsDefined() || node.IsNull() || IsEstimate(node)) return true;
  const std::string key = YamlFieldReader::Join(path, "mount");
  if (!node.IsMap()) {
    return reader.Fail(key,
                       "expected estimate or a map {x_m, y_m, yaw_rad}, got " +
                           YamlFieldReader::Describe(node),
                       node);
  }
  Pose2 mount;
  if (!reader.CheckKeys(node, key, {"x_m", "y_m", "yaw_rad"}, false) ||
      !reader.GetNumber(node, key, "x_m", true, false, &mount.x_m) ||
      !reader.GetNumber(node, key, "y_m", true, false, &mount.y_m) ||
      !reader.GetNumber(node, key, "yaw_rad", true, false, &mount.yaw_rad)) {
    return false;
  }
  for (const auto& [name, value] :
       {std::pair{"x_m", mount.x_m}, std::pair{"y_m", mount.y_m}}) {
    if (std::abs(value) > kMaxMountLeverArm_m) {
      return reader.Fail(YamlFieldReader::Join(key, name),
                         "a lever arm beyond 10 m, got " +
                             QuoteForMessage(node[name].Scalar()),
                         node[name]);
    }
  }
  if (std::abs(mount.yaw_rad) > 2.0 * M_PI) {
    return reader.Fail(YamlFieldReader::Join(key, "yaw_rad"),
                       "expected radians within [-2 pi, 2 pi], got " +
                           QuoteForMessage(node["yaw_rad"].Scalar()),
                       node["yaw_rad"]);
  }
  // Into [-pi, pi): the yaw of one rigid mount, however it was written.
  mount.yaw_rad = std::remainder(mount.yaw_rad, 2.0 * M_PI);
  if (mount.yaw_rad >= M_PI) mount.yaw_rad -= 2.0 * M_PI;
  sensor->mount_fixed = true;
  sensor->mount = mount;
  return true;
}

bool ParseClockOffset(const YamlFieldReader& reader,
                      const YAML::Node& map,
                      const std::string& path,
                      GroundTruthSensor* sensor) {
  const YAML::Node node = map["clock_offset_s"];
  sensor->clock_offset_fixed = false;
  sensor->clock_offset_s = 0.0;
  if (!node.IsDefined() || node.IsNull() || IsEstimate(node)) return true;
  const std::string key = YamlFieldReader::Join(path, "clock_offset_s");
  double offset_s = 0.0;
  if (!node.IsScalar() || !ParseDouble(node.Scalar(), &offset_s) ||
      !std::isfinite(offset_s)) {
    return reader.Fail(key,
                       "expected estimate or a finite number of seconds, got " +
                           YamlFieldReader::Describe(node),
                       node);
  }
  if (std::abs(offset_s) > kMaxClockOffset_s) {
    return reader.Fail(
        key,
        "beyond a day (86400 s), got " + QuoteForMessage(node.Scalar()),
        node);
  }
  sensor->clock_offset_fixed = true;
  sensor->clock_offset_s = offset_s;
  return true;
}

}  // namespace

bool ParseGroundTruthSensorKeys(const YamlFieldReader& reader,
                                const YAML::Node& map,
                                const std::string& path,
                                GroundTruthSensor* sensor) {
  return ParseMount(reader, map, path, sensor) &&
         ParseClockOffset(reader, map, path, sensor);
}

bool HasFixedGroundTruthSensor(const GroundTruthSensor& sensor) {
  return sensor.mount_fixed || sensor.clock_offset_fixed;
}

void EmitGroundTruthSensor(const GroundTruthSensor& sensor,
                           YAML::Emitter* yaml) {
  if (!HasFixedGroundTruthSensor(sensor)) return;
  *yaml << YAML::Key << "ground_truth_sensor" << YAML::Value << YAML::BeginMap;
  if (sensor.mount_fixed) {
    *yaml << YAML::Key << "mount" << YAML::Value << YAML::Flow << YAML::BeginMap
          << YAML::Key << "x_m" << YAML::Value << sensor.mount.x_m << YAML::Key
          << "y_m" << YAML::Value << sensor.mount.y_m << YAML::Key << "yaw_rad"
          << YAML::Value << sensor.mount.yaw_rad << YAML::EndMap;
  }
  if (sensor.clock_offset_fixed) {
    *yaml << YAML::Key << "clock_offset_s" << YAML::Value
          << sensor.clock_offset_s;
  }
  *yaml << YAML::EndMap;
}

}  // namespace odocal::internal
