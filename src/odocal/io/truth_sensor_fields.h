// The ground-truth sensor's mount and clock offset as YAML keys, read the
// same way from an import config (ground_truth: {mount, clock_offset_s},
// docs/ros.md) and from dataset.yaml (ground_truth_sensor: {mount,
// clock_offset_s}, docs/datasets.md), and written to dataset.yaml.
//
// Units & frames: the mount S = T_b_s of the sensor s in the base frame b
// (x_m, y_m in metres in b, yaw_rad the yaw of s relative to b, CCW
// positive); clock_offset_s = the truth's stamp minus the wheels' stamp of
// the same instant, seconds (CONTRACT).
#ifndef ODOCAL_IO_TRUTH_SENSOR_FIELDS_H_
#define ODOCAL_IO_TRUTH_SENSOR_FIELDS_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/io/yaml_fields.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

// The bounds a fixed value must lie within: a lever arm beyond 10 m is no
// sensor on a wheeled robot, a yaw is given within one turn either way and
// stored in [-pi, pi), and a clock offset beyond a day is a unit mistake.
constexpr double kMaxMountLeverArm_m = 10.0;
constexpr double kMaxClockOffset_s = 86400.0;

// Reads the keys 'mount' (absent or "estimate": estimated; a map {x_m, y_m,
// yaw_rad}, all three required: fixed) and 'clock_offset_s' (absent or
// "estimate": estimated; a number: fixed) of 'map' (at 'path') into
// '*sensor'. Other keys of 'map' are the caller's. False with the reader's
// one-line error naming the key on a bad value.
bool ParseGroundTruthSensorKeys(const YamlFieldReader& reader,
                                const YAML::Node& map,
                                const std::string& path,
                                GroundTruthSensor* sensor);

// True when 'sensor' fixes anything (dataset.yaml then carries it).
bool HasFixedGroundTruthSensor(const GroundTruthSensor& sensor);

// Emits "ground_truth_sensor: {mount: {...}, clock_offset_s: N}" with the
// fixed values only; nothing when nothing is fixed.
void EmitGroundTruthSensor(const GroundTruthSensor& sensor,
                           YAML::Emitter* yaml);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_TRUTH_SENSOR_FIELDS_H_
