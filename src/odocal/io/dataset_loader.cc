// LoadDataset: the odocal dataset format of CONTRACT (dataset.yaml + CSVs)
// and, detected automatically, OptiOdom recording directories. Every field is
// validated; every failure is one line naming the file, the line or key, and
// what is wrong. No yaml-cpp exception leaves this file.
#include "odocal/io/dataset_loader.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/io/csv.h"
#include "odocal/io/optiodom_reader.h"
#include "odocal/odometry.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace internal {
namespace {

bool IsDirectory(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

bool IsRegularFile(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string DirName(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The validating walk over a parsed dataset.yaml.
class ManifestParser {
 public:
  ManifestParser(std::string dir,
                 std::string manifest_name,
                 Dataset* dataset,
                 std::string* error)
      : dir_(std::move(dir)),
        file_(std::move(manifest_name)),
        dataset_(dataset),
        error_(error) {}

  bool Parse(const YAML::Node& root);

 private:
  // Sets the error "<file>: <key>: <what> (line N)" and returns false.
  bool Fail(const std::string& key,
            const std::string& what,
            const YAML::Node& node) {
    *error_ = file_ + ": " + key + ": " + what;
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0)
      *error_ += " (line " + std::to_string(mark.line + 1) + ")";
    return false;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  static std::string Describe(const YAML::Node& node) {
    if (node.IsMap()) return "a map";
    if (node.IsSequence()) return "a list";
    if (node.IsNull()) return "nothing";
    return QuoteForMessage(node.Scalar());
  }

  // Checks that 'map' is a map with scalar, unique keys out of 'allowed'.
  // Unknown keys are errors, or warnings when 'warn_unknown'.
  bool CheckKeys(const YAML::Node& map,
                 const std::string& path,
                 const std::set<std::string>& allowed,
                 bool warn_unknown) {
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) {
        return Fail(path.empty() ? "(top level)" : path,
                    "keys must be plain names",
                    it->first);
      }
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second) {
        return Fail(Join(path, key), "duplicate key", it->first);
      }
      if (allowed.count(key) == 0) {
        std::string known;
        for (const std::string& name : allowed) {
          known += (known.empty() ? "" : ", ") + name;
        }
        if (!warn_unknown) {
          return Fail(Join(path, key),
                      "unknown key (expected one of: " + known + ")",
                      it->first);
        }
        dataset_->warnings.push_back(file_ + ": " + Join(path, key) +
                                     ": unknown key, ignored");
      }
    }
    return true;
  }

  // 'map[key]' as a map; 'present' false when absent (then an error only if
  // 'required').
  bool GetMap(const YAML::Node& map,
              const std::string& path,
              const std::string& key,
              bool required,
              YAML::Node* out,
              bool* present) {
    const YAML::Node node = map[key];
    *present = node.IsDefined() && !node.IsNull();
    if (!*present) {
      if (required) return Fail(Join(path, key), "missing", map);
      return true;
    }
    if (!node.IsMap()) {
      return Fail(
          Join(path, key), "expected a map, got " + Describe(node), node);
    }
    *out = node;
    return true;
  }

  bool GetString(const YAML::Node& map,
                 const std::string& path,
                 const std::string& key,
                 bool required,
                 std::string* value,
                 bool* present) {
    const YAML::Node node = map[key];
    *present = node.IsDefined() && !node.IsNull();
    if (!*present) {
      if (required) return Fail(Join(path, key), "missing", map);
      return true;
    }
    if (!node.IsScalar()) {
      return Fail(
          Join(path, key), "expected a text, got " + Describe(node), node);
    }
    *value = node.Scalar();
    if (value->empty()) return Fail(Join(path, key), "empty", node);
    return true;
  }

  // A finite number; 'positive' also requires > 0.
  bool GetNumber(const YAML::Node& map,
                 const std::string& path,
                 const std::string& key,
                 bool required,
                 bool positive,
                 double* value,
                 bool* present) {
    const YAML::Node node = map[key];
    *present = node.IsDefined() && !node.IsNull();
    if (!*present) {
      if (required) return Fail(Join(path, key), "missing", map);
      return true;
    }
    if (!node.IsScalar()) {
      return Fail(
          Join(path, key), "expected a number, got " + Describe(node), node);
    }
    std::string text = node.Scalar();
    // YAML 1.2 spellings of the special values (refused below as not finite).
    if (text == ".nan" || text == ".NaN" || text == ".NAN") text = "nan";
    if (text == ".inf" || text == ".Inf" || text == ".INF") text = "inf";
    if (text == "-.inf" || text == "-.Inf" || text == "-.INF") text = "-inf";
    if (!ParseDouble(text, value)) {
      return Fail(Join(path, key),
                  "expected a number, got " + QuoteForMessage(node.Scalar()),
                  node);
    }
    if (!std::isfinite(*value)) {
      return Fail(
          Join(path, key),
          "expected a finite number, got " + QuoteForMessage(node.Scalar()),
          node);
    }
    if (positive && !(*value > 0.0)) {
      return Fail(Join(path, key),
                  "must be positive, got " + QuoteForMessage(node.Scalar()),
                  node);
    }
    return true;
  }

  bool ParseRobot(const YAML::Node& root);
  bool ParseExperiment(const YAML::Node& root);
  bool ParseMeasurement(const YAML::Node& root);
  bool ParseTruth(const YAML::Node& root);
  bool ParseRuns(const YAML::Node& root);
  bool ParseRun(const YAML::Node& node,
                const std::string& path,
                DatasetRun* run);
  std::string Resolve(const std::string& file) const {
    return !file.empty() && file[0] == '/' ? file : dir_ + "/" + file;
  }

  const std::string dir_;
  const std::string file_;
  Dataset* dataset_;
  std::string* error_;
  double commanded_samples_ = 0.0;
};

bool ManifestParser::Parse(const YAML::Node& root) {
  if (!root.IsMap()) {
    return Fail(
        "(top level)", "expected a map of keys, got " + Describe(root), root);
  }
  if (!CheckKeys(root,
                 "",
                 {"format",
                  "name",
                  "robot",
                  "experiment",
                  "measurement",
                  "runs",
                  "truth"},
                 /*warn_unknown=*/true)) {
    return false;
  }
  bool present = false;
  std::string format;
  if (!GetString(root, "", "format", true, &format, &present)) return false;
  if (format != "odocal/1") {
    return Fail("format",
                "unknown format " + QuoteForMessage(format) +
                    " (this odocal reads odocal/1)",
                root["format"]);
  }
  dataset_->format = format;
  dataset_->name = BaseName(dir_);
  if (!GetString(root, "", "name", false, &dataset_->name, &present)) {
    return false;
  }
  return ParseRobot(root) && ParseExperiment(root) && ParseMeasurement(root) &&
         ParseTruth(root) && ParseRuns(root);
}

bool ManifestParser::ParseRobot(const YAML::Node& root) {
  YAML::Node robot;
  bool present = false;
  if (!GetMap(root, "", "robot", true, &robot, &present)) return false;
  if (!CheckKeys(robot,
                 "robot",
                 {"counts_per_rev",
                  "wheel_diameter_m",
                  "wheel_diameter_left_m",
                  "wheel_diameter_right_m",
                  "wheelbase_m",
                  "counter_bits"},
                 false)) {
    return false;
  }
  RobotParams& params = dataset_->robot;
  if (!GetNumber(robot,
                 "robot",
                 "counts_per_rev",
                 true,
                 true,
                 &params.counts_per_rev,
                 &present)) {
    return false;
  }
  const bool has_single = robot["wheel_diameter_m"].IsDefined();
  const bool has_left = robot["wheel_diameter_left_m"].IsDefined();
  const bool has_right = robot["wheel_diameter_right_m"].IsDefined();
  if (has_single && (has_left || has_right)) {
    return Fail("robot.wheel_diameter_m",
                "give either wheel_diameter_m or wheel_diameter_left_m + "
                "wheel_diameter_right_m, not both",
                robot["wheel_diameter_m"]);
  }
  if (has_left || has_right) {
    if (!GetNumber(robot,
                   "robot",
                   "wheel_diameter_left_m",
                   true,
                   true,
                   &params.wheel_diameter_left_m,
                   &present) ||
        !GetNumber(robot,
                   "robot",
                   "wheel_diameter_right_m",
                   true,
                   true,
                   &params.wheel_diameter_right_m,
                   &present)) {
      return false;
    }
  } else {
    double diameter_m = 0.0;
    if (!GetNumber(robot,
                   "robot",
                   "wheel_diameter_m",
                   true,
                   true,
                   &diameter_m,
                   &present)) {
      return false;
    }
    params.wheel_diameter_left_m = diameter_m;
    params.wheel_diameter_right_m = diameter_m;
  }
  if (!GetNumber(robot,
                 "robot",
                 "wheelbase_m",
                 true,
                 true,
                 &params.wheelbase_m,
                 &present)) {
    return false;
  }
  const YAML::Node bits = robot["counter_bits"];
  dataset_->counter_bits = 0;
  if (bits.IsDefined() && !bits.IsNull()) {
    int64_t value = 0;
    if (!bits.IsScalar() || !ParseInt64(bits.Scalar(), &value)) {
      return Fail("robot.counter_bits",
                  "expected an integer, got " + Describe(bits),
                  bits);
    }
    if (value < 2 || value > 64) {
      return Fail(
          "robot.counter_bits",
          "must be between 2 and 64, got " + QuoteForMessage(bits.Scalar()),
          bits);
    }
    dataset_->counter_bits = static_cast<int>(value);
  }
  return true;
}

bool ManifestParser::ParseExperiment(const YAML::Node& root) {
  YAML::Node experiment;
  bool present = false;
  if (!GetMap(root, "", "experiment", true, &experiment, &present)) {
    return false;
  }
  if (!CheckKeys(experiment,
                 "experiment",
                 {"type", "side_m", "speed_mps", "dt_s"},
                 false)) {
    return false;
  }
  std::string type;
  if (!GetString(experiment, "experiment", "type", true, &type, &present)) {
    return false;
  }
  if (type == "umbmark") {
    dataset_->type = ExperimentType::kUmbmark;
  } else if (type == "trajectories") {
    dataset_->type = ExperimentType::kTrajectories;
  } else {
    return Fail(
        "experiment.type",
        "expected umbmark or trajectories, got " + QuoteForMessage(type),
        experiment["type"]);
  }
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  if (!umbmark) {
    for (const char* key : {"side_m", "speed_mps", "dt_s"}) {
      if (experiment[key].IsDefined()) {
        return Fail(std::string("experiment.") + key,
                    "only valid for type umbmark",
                    experiment[key]);
      }
    }
    return true;
  }
  return GetNumber(experiment,
                   "experiment",
                   "side_m",
                   true,
                   true,
                   &dataset_->side_m,
                   &present) &&
         GetNumber(experiment,
                   "experiment",
                   "speed_mps",
                   false,
                   true,
                   &dataset_->speed_mps,
                   &present) &&
         GetNumber(experiment,
                   "experiment",
                   "dt_s",
                   false,
                   true,
                   &dataset_->dt_s,
                   &present);
}

bool ManifestParser::ParseMeasurement(const YAML::Node& root) {
  const YAML::Node measurement = root["measurement"];
  dataset_->has_measurement = measurement.IsDefined();
  if (!dataset_->has_measurement || measurement.IsNull()) return true;
  if (!measurement.IsMap()) {
    return Fail("measurement",
                "expected a map, got " + Describe(measurement),
                measurement);
  }
  if (!CheckKeys(measurement,
                 "measurement",
                 {"position_std_m", "yaw_std_rad"},
                 false)) {
    return false;
  }
  bool present = false;
  return GetNumber(measurement,
                   "measurement",
                   "position_std_m",
                   false,
                   true,
                   &dataset_->measurement.position_std_m,
                   &present) &&
         GetNumber(measurement,
                   "measurement",
                   "yaw_std_rad",
                   false,
                   true,
                   &dataset_->measurement.yaw_std_rad,
                   &present);
}

bool ManifestParser::ParseTruth(const YAML::Node& root) {
  YAML::Node truth;
  bool present = false;
  if (!GetMap(root, "", "truth", false, &truth, &present)) return false;
  dataset_->has_truth = present;
  if (!present) return true;
  if (!CheckKeys(
          truth, "truth", {"E_b", "E_d", "E_s", "diameter_model"}, false)) {
    return false;
  }
  if (!GetNumber(
          truth, "truth", "E_b", true, true, &dataset_->truth.e_b, &present) ||
      !GetNumber(
          truth, "truth", "E_d", true, true, &dataset_->truth.e_d, &present) ||
      !GetNumber(
          truth, "truth", "E_s", false, true, &dataset_->truth.e_s, &present)) {
    return false;
  }
  std::string model;
  if (!GetString(truth, "truth", "diameter_model", false, &model, &present)) {
    return false;
  }
  if (present && !ParseDiameterModel(model, &dataset_->truth_model)) {
    return Fail("truth.diameter_model",
                "expected avg, left or right, got " + QuoteForMessage(model),
                truth["diameter_model"]);
  }
  return true;
}

bool ManifestParser::ParseRuns(const YAML::Node& root) {
  const YAML::Node runs = root["runs"];
  if (!runs.IsDefined() || runs.IsNull()) return Fail("runs", "missing", root);
  if (!runs.IsSequence()) {
    return Fail("runs", "expected a list of runs, got " + Describe(runs), runs);
  }
  if (runs.size() == 0)
    return Fail("runs", "empty; need at least one run", runs);
  std::map<std::string, size_t> ids;
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string path = "runs[" + std::to_string(i) + "]";
    DatasetRun run;
    if (!ParseRun(runs[i], path, &run)) return false;
    const auto [it, inserted] = ids.emplace(run.id, i);
    if (!inserted) {
      return Fail(path + ".id",
                  "duplicate id " + QuoteForMessage(run.id) + " (also runs[" +
                      std::to_string(it->second) + "])",
                  runs[i]["id"]);
    }
    dataset_->runs.push_back(std::move(run));
  }
  return true;
}

bool ManifestParser::ParseRun(const YAML::Node& node,
                              const std::string& path,
                              DatasetRun* run) {
  if (!node.IsMap()) {
    return Fail(path, "expected a map, got " + Describe(node), node);
  }
  if (!CheckKeys(node,
                 path,
                 {"id", "direction", "encoders", "ground_truth", "end"},
                 false)) {
    return false;
  }
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  bool present = false;
  if (!GetString(node, path, "id", true, &run->id, &present)) return false;

  std::string direction;
  if (!GetString(node, path, "direction", umbmark, &direction, &present)) {
    return false;
  }
  if (present) {
    if (direction == "cw") {
      run->direction = Direction::kCw;
    } else if (direction == "ccw") {
      run->direction = Direction::kCcw;
    } else {
      return Fail(path + ".direction",
                  "expected cw or ccw, got " + QuoteForMessage(direction),
                  node["direction"]);
    }
  }

  std::string encoders;
  if (!GetString(node, path, "encoders", !umbmark, &encoders, &present)) {
    return false;
  }
  if (present) {
    if (!ReadEncoderLog(Resolve(encoders),
                        dataset_->counter_bits,
                        &run->encoders,
                        error_)) {
      *error_ += " (" + path + ".encoders in " + file_ + ")";
      return false;
    }
  } else {
    // CONVENTIONS §6/§7: the run executed the commanded square exactly.
    const RobotParams& robot = dataset_->robot;
    const double samples =
        4.0 * (dataset_->side_m + 0.25 * M_PI * robot.wheelbase_m) /
            (dataset_->speed_mps * dataset_->dt_s) +
        8.0;
    commanded_samples_ += samples;
    if (!(samples <= kMaxCommandedSamplesPerRun) ||
        !(commanded_samples_ <= kMaxCommandedSamplesTotal)) {
      return Fail(path + ".encoders",
                  "missing, and the commanded square (side_m / (speed_mps * "
                  "dt_s)) would need too many samples",
                  node);
    }
    run->encoders = CommandedSquareCounts(robot,
                                          dataset_->side_m,
                                          run->direction,
                                          dataset_->speed_mps,
                                          dataset_->dt_s);
    run->encoders_commanded = true;
  }

  std::string ground_truth;
  if (!GetString(
          node, path, "ground_truth", !umbmark, &ground_truth, &present)) {
    return false;
  }
  if (present &&
      !ReadTrajectoryLog(Resolve(ground_truth), &run->ground_truth, error_)) {
    *error_ += " (" + path + ".ground_truth in " + file_ + ")";
    return false;
  }

  YAML::Node end;
  if (!GetMap(node, path, "end", umbmark, &end, &run->has_end)) return false;
  if (run->has_end) {
    const std::string end_path = path + ".end";
    if (!CheckKeys(end, end_path, {"x_m", "y_m", "yaw_rad"}, false) ||
        !GetNumber(
            end, end_path, "x_m", true, false, &run->end.x_m, &present) ||
        !GetNumber(
            end, end_path, "y_m", true, false, &run->end.y_m, &present) ||
        !GetNumber(end,
                   end_path,
                   "yaw_rad",
                   false,
                   false,
                   &run->end.yaw_rad,
                   &run->has_end_yaw)) {
      return false;
    }
  }
  return true;
}

// Checks t_s (finite, strictly increasing) and that there are >= 2 rows.
bool CheckTimes(const CsvTable& table,
                const std::vector<double>& times,
                std::string* error) {
  if (table.rows.size() < 2) {
    *error = table.file + ":" + std::to_string(table.rows.size() + 2) +
             ": t_s: " + std::to_string(table.rows.size()) +
             " samples, a log needs at least 2";
    return false;
  }
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      *error = CsvLocation(table, table.rows[i]) +
               "t_s: time does not increase (" + FormatDouble(times[i]) +
               " after " + FormatDouble(times[i - 1]) + ")";
      return false;
    }
  }
  return true;
}

}  // namespace

int64_t UnwrapCounterDelta(int64_t previous,
                           int64_t current,
                           int counter_bits) {
  const uint64_t raw =
      static_cast<uint64_t>(current) - static_cast<uint64_t>(previous);
  if (counter_bits >= 64) return static_cast<int64_t>(raw);
  const uint64_t mask = (uint64_t{1} << counter_bits) - 1;
  const int64_t half = int64_t{1} << (counter_bits - 1);
  const int64_t delta = static_cast<int64_t>(raw & mask);  // [0, 2^bits).
  return delta >= half ? (delta - half) - half : delta;
}

bool ReadEncoderLog(const std::string& path,
                    int counter_bits,
                    std::vector<EncoderSample>* log,
                    std::string* error) {
  CsvTable table;
  if (!ReadCsvFile(path, CsvOptions{}, &table, error) ||
      !CheckCsvHeader(table, {"t_s", "left_ticks", "right_ticks"}, error)) {
    return false;
  }
  log->clear();
  log->reserve(table.rows.size());
  std::vector<double> times;
  times.reserve(table.rows.size());
  int64_t raw_left = 0;
  int64_t raw_right = 0;
  for (const CsvRow& row : table.rows) {
    EncoderSample sample;
    int64_t left = 0;
    int64_t right = 0;
    if (!CsvFiniteDouble(table, row, 0, "t_s", &sample.t_s, error) ||
        !CsvInt64(table, row, 1, "left_ticks", &left, error) ||
        !CsvInt64(table, row, 2, "right_ticks", &right, error)) {
      return false;
    }
    if (log->empty()) {
      sample.left_ticks = left;
      sample.right_ticks = right;
    } else {
      const EncoderSample& last = log->back();
      int64_t delta_left = 0;
      int64_t delta_right = 0;
      if (counter_bits > 0) {
        delta_left = UnwrapCounterDelta(raw_left, left, counter_bits);
        delta_right = UnwrapCounterDelta(raw_right, right, counter_bits);
      } else if (__builtin_sub_overflow(left, raw_left, &delta_left) ||
                 __builtin_sub_overflow(right, raw_right, &delta_right)) {
        *error = CsvLocation(table, row) +
                 "left_ticks/right_ticks: count jumps beyond the int64 range";
        return false;
      }
      if (__builtin_add_overflow(
              last.left_ticks, delta_left, &sample.left_ticks) ||
          __builtin_add_overflow(
              last.right_ticks, delta_right, &sample.right_ticks)) {
        *error = CsvLocation(table, row) +
                 "left_ticks/right_ticks: unwrapped count overflows int64";
        return false;
      }
    }
    raw_left = left;
    raw_right = right;
    times.push_back(sample.t_s);
    log->push_back(sample);
  }
  return CheckTimes(table, times, error);
}

bool ReadTrajectoryLog(const std::string& path,
                       std::vector<TrajectorySample>* trajectory,
                       std::string* error) {
  CsvTable table;
  if (!ReadCsvFile(path, CsvOptions{}, &table, error) ||
      !CheckCsvHeader(table, {"t_s", "x_m", "y_m", "yaw_rad"}, error)) {
    return false;
  }
  trajectory->clear();
  trajectory->reserve(table.rows.size());
  std::vector<double> times;
  times.reserve(table.rows.size());
  for (const CsvRow& row : table.rows) {
    TrajectorySample sample;
    if (!CsvFiniteDouble(table, row, 0, "t_s", &sample.t_s, error) ||
        !CsvFiniteDouble(table, row, 1, "x_m", &sample.T_o_b.x_m, error) ||
        !CsvFiniteDouble(table, row, 2, "y_m", &sample.T_o_b.y_m, error) ||
        !CsvFiniteDouble(
            table, row, 3, "yaw_rad", &sample.T_o_b.yaw_rad, error)) {
      return false;
    }
    times.push_back(sample.t_s);
    trajectory->push_back(sample);
  }
  return CheckTimes(table, times, error);
}

bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   Dataset* dataset,
                   std::string* error) {
  *dataset = Dataset{};
  dataset->source_path = dir;
  if (yaml_text.size() > kMaxManifestBytes) {
    *error = manifest_name + ": file larger than " +
             std::to_string(kMaxManifestBytes) + " bytes";
    return false;
  }
  if (yaml_text.find('\0') != std::string::npos) {
    *error = manifest_name + ": binary data (NUL byte), expected YAML text";
    return false;
  }
  // Deep nesting needs no guard here: yaml-cpp 0.7 limits its recursion
  // (DepthGuard) and throws a ParserException, reported below.
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    ManifestParser parser(dir, manifest_name, dataset, error);
    return parser.Parse(root);
  } catch (const YAML::ParserException& e) {
    *error = manifest_name + ":" + std::to_string(e.mark.line + 1) +
             ": YAML syntax error: " + e.msg;
  } catch (const YAML::Exception& e) {
    *error = manifest_name + ": YAML error: " + e.msg;
  } catch (const std::exception& e) {
    *error = manifest_name + ": " + e.what();
  }
  return false;
}

}  // namespace internal

bool LoadDataset(const std::string& path,
                 Dataset* dataset,
                 std::string* error) {
  using internal::BaseName;
  using internal::DirName;
  std::string dir = path;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (dir.empty()) {
    *error = "(empty path): not a dataset directory";
    return false;
  }
  if (internal::IsRegularFile(dir) &&
      (BaseName(dir) == "dataset.yaml" ||
       internal::EndsWith(BaseName(dir), "_metadata.csv"))) {
    dir = DirName(dir);
  }
  if (!internal::IsDirectory(dir)) {
    *error = dir + ": " +
             (internal::IsRegularFile(dir) ? "not a dataset directory"
                                           : "no such directory");
    return false;
  }
  const std::string manifest = dir + "/dataset.yaml";
  struct stat info;
  if (::stat(manifest.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    *error = manifest + ": not a regular file";
    return false;
  }
  std::ifstream in(manifest, std::ios::binary);
  if (!in) {
    std::string metadata;
    if (internal::FindOptiOdomMetadata(dir, &metadata)) {
      return internal::LoadOptiOdom(dir, dataset, error);
    }
    *error = manifest +
             ": missing (the directory holds neither dataset.yaml nor an "
             "OptiOdom <id>_metadata.csv)";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    *error = manifest + ": cannot read file";
    return false;
  }
  return internal::ParseManifest(text.str(), dir, manifest, dataset, error);
}

}  // namespace odocal
