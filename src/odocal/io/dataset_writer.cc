// WriteDataset: the odocal dataset format of CONTRACT (dataset.yaml + CSVs).
#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>

#include "odocal/dataset.h"
#include "odocal/files.h"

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
    csv << FormatDouble(sample.t_s) << ',' << FormatDouble(sample.T_o_b.x_m)
        << ',' << FormatDouble(sample.T_o_b.y_m) << ','
        << FormatDouble(sample.T_o_b.yaw_rad) << '\n';
  }
  return csv.str();
}

// A YAML double-quoted scalar: backslash, quote and control characters
// escaped, so that any name or id reads back as written.
std::string YamlQuoted(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char escape[8];
      std::snprintf(escape,
                    sizeof(escape),
                    "\\x%02x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      quoted += escape;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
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

}  // namespace

const char* ExperimentTypeName(ExperimentType type) {
  return type == ExperimentType::kUmbmark ? "umbmark" : "trajectories";
}

bool WriteDataset(const Dataset& dataset,
                  const std::string& dir,
                  std::string* error) {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) {
    *error = dir + ": cannot create directory: " + std::strerror(errno);
    return false;
  }
  const RobotParams& robot = dataset.robot;
  std::ostringstream yaml;
  yaml << "format: odocal/1\n";
  yaml << "name: " << YamlQuoted(dataset.name) << "\n";
  yaml << "robot:\n";
  yaml << "  counts_per_rev: " << FormatDouble(robot.counts_per_rev) << "\n";
  if (robot.wheel_diameter_left_m == robot.wheel_diameter_right_m) {
    yaml << "  wheel_diameter_m: " << FormatDouble(robot.wheel_diameter_left_m)
         << "\n";
  } else {
    yaml << "  wheel_diameter_left_m: "
         << FormatDouble(robot.wheel_diameter_left_m) << "\n";
    yaml << "  wheel_diameter_right_m: "
         << FormatDouble(robot.wheel_diameter_right_m) << "\n";
  }
  yaml << "  wheelbase_m: " << FormatDouble(robot.wheelbase_m) << "\n";
  if (dataset.counter_bits > 0) {
    yaml << "  counter_bits: " << dataset.counter_bits << "\n";
  }
  yaml << "experiment:\n";
  yaml << "  type: " << ExperimentTypeName(dataset.type) << "\n";
  if (dataset.type == ExperimentType::kUmbmark) {
    yaml << "  side_m: " << FormatDouble(dataset.side_m) << "\n";
    yaml << "  speed_mps: " << FormatDouble(dataset.speed_mps) << "\n";
    yaml << "  dt_s: " << FormatDouble(dataset.dt_s) << "\n";
  }
  if (dataset.has_measurement) {
    yaml << "measurement:\n";
    if (dataset.measurement.position_std_m > 0.0) {
      yaml << "  position_std_m: "
           << FormatDouble(dataset.measurement.position_std_m) << "\n";
    }
    if (dataset.measurement.yaw_std_rad > 0.0) {
      yaml << "  yaw_std_rad: " << FormatDouble(dataset.measurement.yaw_std_rad)
           << "\n";
    }
  }
  yaml << "runs:\n";
  std::set<std::string> used_stems;
  for (size_t index = 0; index < dataset.runs.size(); ++index) {
    const DatasetRun& run = dataset.runs[index];
    const std::string stem = FileStem(run.id, index, &used_stems);
    yaml << "  - id: " << YamlQuoted(run.id) << "\n";
    if (run.direction != Direction::kNone) {
      yaml << "    direction: " << DirectionName(run.direction) << "\n";
    }
    if (!run.encoders_commanded && !run.encoders.empty()) {
      const std::string file = stem + ".csv";
      yaml << "    encoders: " << YamlQuoted(file) << "\n";
      if (!WriteFileAtomically(
              dir + "/" + file, EncoderCsv(run.encoders), error)) {
        return false;
      }
    }
    if (!run.ground_truth.empty()) {
      const std::string file = stem + "-gt.csv";
      yaml << "    ground_truth: " << YamlQuoted(file) << "\n";
      if (!WriteFileAtomically(
              dir + "/" + file, TrajectoryCsv(run.ground_truth), error)) {
        return false;
      }
    }
    if (run.has_end) {
      yaml << "    end: {x_m: " << FormatDouble(run.end.x_m)
           << ", y_m: " << FormatDouble(run.end.y_m);
      if (run.has_end_yaw) {
        yaml << ", yaw_rad: " << FormatDouble(run.end.yaw_rad);
      }
      yaml << "}\n";
    }
  }
  if (dataset.has_truth) {
    yaml << "truth: {E_b: " << FormatDouble(dataset.truth.e_b)
         << ", E_d: " << FormatDouble(dataset.truth.e_d);
    if (dataset.truth.e_s != 1.0) {
      yaml << ", E_s: " << FormatDouble(dataset.truth.e_s);
    }
    yaml << ", diameter_model: " << DiameterModelName(dataset.truth_model)
         << "}\n";
  }
  return WriteFileAtomically(
      dir + "/dataset.yaml", yaml.str(), error);
}

}  // namespace odocal
