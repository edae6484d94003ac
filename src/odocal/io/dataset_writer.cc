// WriteDataset: the odocal dataset format of CONTRACT (dataset.yaml + CSVs),
// the YAML written by yaml-cpp's emitter with its numbers as FormatDouble
// text, every file all or nothing (odocal/files.h).
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/io/motion_log.h"
#include "odocal/io/truth_sensor_fields.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

std::string EncoderCsv(const std::vector<EncoderSample>& log) {
  std::ostringstream csv;
  csv << "t_s,left_ticks,right_ticks\n";
  for (const EncoderSample& sample : log) {
    csv << FormatDouble(sample.t_s) << ',' << sample.left_ticks << ','
        << sample.right_ticks << '\n';
  }
  return csv.str();
}

std::string TrajectoryCsv(const std::vector<TrajectorySample>& trajectory) {
  std::ostringstream csv;
  csv << "t_s,x_m,y_m,yaw_rad\n";
  for (const TrajectorySample& sample : trajectory) {
    csv << FormatDouble(sample.t_s) << ',' << FormatDouble(sample.T_w_b.x_m)
        << ',' << FormatDouble(sample.T_w_b.y_m) << ','
        << FormatDouble(sample.T_w_b.yaw_rad) << '\n';
  }
  return csv.str();
}

// The file name stem of a run's CSVs: its id when that is a plain file name
// ([A-Za-z0-9._-], not starting with '.'), else "run-<index>"; made unique
// among 'used'.
std::string FileStem(const std::string& id,
                     size_t index,
                     std::set<std::string>* used) {
  bool plain = !id.empty() && id[0] != '.';
  for (const char c : id) {
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
                      c == '_' || c == '-');
  }
  std::string stem = plain ? id : "run-" + std::to_string(index + 1);
  while (!used->insert(stem).second) stem += "_";
  return stem;
}

// Emits "key: value".
template <typename T>
void Emit(const char* key, const T& value, YAML::Emitter* yaml) {
  *yaml << YAML::Key << key << YAML::Value << value;
}

// A finite double as the shortest text that reads back to it (FormatDouble:
// 0.15 -> "0.15", not the emitter's "0.14999999999999999"), with ".0" before
// an exponent that has no point ("1e-07" -> "1.0e-07"): YAML 1.1 readers
// (PyYAML, libyaml) take a float only with a point. Infinities and NaN go
// through the emitter (".inf", ".nan").
void Emit(const char* key, double value, YAML::Emitter* yaml) {
  if (!std::isfinite(value)) {
    *yaml << YAML::Key << key << YAML::Value << value;
    return;
  }
  std::string text = FormatDouble(value);
  const size_t exponent = text.find('e');
  if (exponent != std::string::npos && text.find('.') == std::string::npos) {
    text.insert(exponent, ".0");
  }
  *yaml << YAML::Key << key << YAML::Value << text;
}

// Emits "key: "text"": names, ids and file names are always quoted, so that
// any text (e.g. "null", "123") reads back as the same text.
void EmitText(const char* key, const std::string& text, YAML::Emitter* yaml) {
  *yaml << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << text;
}

void EmitRobot(const Dataset& dataset, YAML::Emitter* yaml) {
  const RobotParams& robot = dataset.robot;
  *yaml << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  // Relative motions count wheel rotation in radians: no counts_per_rev.
  const bool radians = dataset.type == ExperimentType::kRelativeMotions;
  if (!radians) Emit("counts_per_rev", robot.counts_per_rev, yaml);
  if (robot.wheel_diameter_left_m == robot.wheel_diameter_right_m) {
    Emit("wheel_diameter_m", robot.wheel_diameter_left_m, yaml);
  } else {
    Emit("wheel_diameter_left_m", robot.wheel_diameter_left_m, yaml);
    Emit("wheel_diameter_right_m", robot.wheel_diameter_right_m, yaml);
  }
  Emit("wheelbase_m", robot.wheelbase_m, yaml);
  if (dataset.counter_bits > 0 && !radians) {
    Emit("counter_bits", dataset.counter_bits, yaml);
  }
  if (dataset.skid_steer) Emit("skid_steer", true, yaml);
  *yaml << YAML::EndMap;
}

void EmitExperiment(const Dataset& dataset, YAML::Emitter* yaml) {
  *yaml << YAML::Key << "experiment" << YAML::Value << YAML::BeginMap;
  Emit("type", ExperimentTypeName(dataset.type), yaml);
  if (dataset.type == ExperimentType::kUmbmark) {
    Emit("side_m", dataset.side_m, yaml);
    Emit("speed_mps", dataset.speed_mps, yaml);
    Emit("dt_s", dataset.dt_s, yaml);
  }
  *yaml << YAML::EndMap;
}

// Only the positive (known) standard deviations are written.
void EmitMeasurement(const Dataset& dataset, YAML::Emitter* yaml) {
  if (!dataset.has_measurement) return;
  const MeasurementNoise& noise = dataset.measurement;
  *yaml << YAML::Key << "measurement" << YAML::Value;
  if (!(noise.position_std_m > 0.0) && !(noise.yaw_std_rad > 0.0)) {
    *yaml << YAML::Null;  // "measurement:" with nothing known.
    return;
  }
  *yaml << YAML::BeginMap;
  if (noise.position_std_m > 0.0) {
    Emit("position_std_m", noise.position_std_m, yaml);
  }
  if (noise.yaw_std_rad > 0.0) Emit("yaw_std_rad", noise.yaw_std_rad, yaml);
  *yaml << YAML::EndMap;
}

// Emits the run entry and queues its CSV files (inside 'dir') into 'files'.
void EmitRun(const Dataset& dataset,
             const DatasetRun& run,
             const std::string& stem,
             const std::string& dir,
             YAML::Emitter* yaml,
             std::vector<FileContent>* files) {
  *yaml << YAML::BeginMap;
  EmitText("id", run.id, yaml);
  if (dataset.type == ExperimentType::kRelativeMotions) {
    const std::string file = stem + ".csv";
    EmitText("motions", file, yaml);
    files->push_back(
        {(std::filesystem::path(dir) / file).string(),
         internal::MotionLogCsv(run.motions, dataset.motions_yaw_only)});
    *yaml << YAML::EndMap;
    return;
  }
  if (run.direction != Direction::kNone) {
    Emit("direction", DirectionName(run.direction), yaml);
  }
  if (!run.encoders_commanded && !run.encoders.empty()) {
    const std::string file = stem + ".csv";
    EmitText("encoders", file, yaml);
    files->push_back({(std::filesystem::path(dir) / file).string(),
                      EncoderCsv(run.encoders)});
  }
  if (!run.ground_truth.empty()) {
    const std::string file = stem + "-gt.csv";
    EmitText("ground_truth", file, yaml);
    files->push_back({(std::filesystem::path(dir) / file).string(),
                      TrajectoryCsv(run.ground_truth)});
  }
  if (run.has_end) {
    *yaml << YAML::Key << "end" << YAML::Value << YAML::Flow << YAML::BeginMap;
    Emit("x_m", run.end.x_m, yaml);
    Emit("y_m", run.end.y_m, yaml);
    if (run.has_end_yaw) Emit("yaw_rad", run.end.yaw_rad, yaml);
    *yaml << YAML::EndMap;
  }
  *yaml << YAML::EndMap;
}

void EmitTruth(const Dataset& dataset, YAML::Emitter* yaml) {
  if (!dataset.has_truth) return;
  *yaml << YAML::Key << "truth" << YAML::Value << YAML::Flow << YAML::BeginMap;
  Emit("E_b", dataset.truth.e_b, yaml);
  Emit("E_d", dataset.truth.e_d, yaml);
  if (dataset.truth.e_s != 1.0) Emit("E_s", dataset.truth.e_s, yaml);
  Emit("diameter_model", DiameterModelName(dataset.truth_model), yaml);
  if (dataset.has_truth_sensor_mount) {
    const Pose2& mount = dataset.truth_sensor_mount;
    *yaml << YAML::Key << "sensor_mount" << YAML::Value << YAML::BeginMap;
    Emit("x_m", mount.x_m, yaml);
    Emit("y_m", mount.y_m, yaml);
    Emit("yaw_rad", mount.yaw_rad, yaml);
    *yaml << YAML::EndMap;
  }
  if (dataset.has_truth_gyro_bias) {
    Emit("gyro_bias_rad_s", dataset.truth_gyro_bias_rad_s, yaml);
  }
  *yaml << YAML::EndMap;
}

}  // namespace

const char* ExperimentTypeName(ExperimentType type) {
  switch (type) {
    case ExperimentType::kUmbmark:
      return "umbmark";
    case ExperimentType::kTrajectories:
      return "trajectories";
    case ExperimentType::kRelativeMotions:
      return "relative_motions";
  }
  return "umbmark";
}

namespace {

bool HasControlCharacter(const std::string& text) {
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  }
  return false;
}

// "name" or "run <index> id" when that text holds a control character, else
// empty.
std::string ControlCharacterIn(const Dataset& dataset) {
  if (HasControlCharacter(dataset.name)) return "name";
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    if (HasControlCharacter(dataset.runs[i].id)) {
      return "run " + std::to_string(i) + " id";
    }
  }
  return "";
}

}  // namespace

bool WriteDataset(const Dataset& dataset,
                  const std::string& dir,
                  std::string* error) {
  std::string ignored_error;
  if (error == nullptr) error = &ignored_error;
  // LoadDataset refuses control characters in names (they would forge lines
  // in outputs): what is written must load.
  if (const std::string where = ControlCharacterIn(dataset); !where.empty()) {
    *error = dir + ": " + where +
             " contains a control character; names must be printable";
    return false;
  }
  std::error_code mkdir_error;
  // An existing 'dir' is fine (what is in it is then overwritten run by run).
  if (!std::filesystem::create_directory(dir, mkdir_error) && mkdir_error &&
      mkdir_error != std::errc::file_exists) {
    *error = dir + ": cannot create directory: " + mkdir_error.message();
    return false;
  }
  YAML::Emitter yaml;
  yaml << YAML::BeginMap;
  Emit("format", "odocal/1", &yaml);
  EmitText("name", dataset.name, &yaml);
  EmitRobot(dataset, &yaml);
  EmitExperiment(dataset, &yaml);
  EmitMeasurement(dataset, &yaml);
  internal::EmitGroundTruthSensor(dataset.ground_truth_sensor, &yaml);
  std::vector<FileContent> files;
  yaml << YAML::Key << "runs" << YAML::Value << YAML::BeginSeq;
  std::set<std::string> used_stems;
  for (size_t index = 0; index < dataset.runs.size(); ++index) {
    const DatasetRun& run = dataset.runs[index];
    EmitRun(
        dataset, run, FileStem(run.id, index, &used_stems), dir, &yaml, &files);
  }
  yaml << YAML::EndSeq;
  EmitTruth(dataset, &yaml);
  yaml << YAML::EndMap;
  const std::string manifest =
      (std::filesystem::path(dir) / "dataset.yaml").string();
  if (!yaml.good()) {
    *error = manifest + ": cannot write: " + yaml.GetLastError();
    return false;
  }
  // The manifest last, so that it is renamed into place after its CSVs.
  files.push_back({manifest, std::string(yaml.c_str()) + "\n"});
  return WriteFilesAtomically(files, error);
}

}  // namespace odocal
