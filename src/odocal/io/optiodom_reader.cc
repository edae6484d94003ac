// The OptiOdom recording reader. See io/optiodom_reader.h and
// docs/datasets.md.
#include "odocal/io/optiodom_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <vector>

#include "odocal/core/pose2.h"
#include "odocal/files.h"
#include "odocal/io/csv.h"

namespace odocal::internal {
namespace {

constexpr char kMetadataSuffix[] = "_metadata.csv";
// A metadata file is a dozen short rows; run files take kMaxCsvBytes.
constexpr uint64_t kMaxOptiOdomMetadataBytes = uint64_t{1} << 20;

namespace fs = std::filesystem;

// The names of the entries of 'dir', sorted; none when it cannot be read.
std::vector<std::string> ListDirectory(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end;
       it.increment(error)) {
    names.push_back(it->path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// 'name' inside 'dir'.
std::string InDir(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The names out of 'names' of the form <id>_metadata.csv (non-empty id).
std::vector<std::string> MetadataFiles(const std::vector<std::string>& names) {
  std::vector<std::string> metadata_files;
  for (const std::string& name : names) {
    if (name.size() > sizeof(kMetadataSuffix) - 1 &&
        EndsWith(name, kMetadataSuffix)) {
      metadata_files.push_back(name);
    }
  }
  return metadata_files;
}

// The parsed <id>_metadata.csv.
struct Metadata {
  std::string file;
  double ngear = 0.0;
  double enc_res = 0.0;
  double wheelbase_m = 0.0;
  double diameter_right_m = 0.0;
  double diameter_left_m = 0.0;
  int num_runs = 0;
  int num_runs_line = 0;
  bool has_side = false;
  double side_m = 0.0;  // Square side or circle radius.
};

// The rows of a metadata file by their first field, and typed reads of them.
class MetadataRows {
 public:
  MetadataRows(const CsvTable* table, std::string* error)
      : table_(*table), error_(error) {}

  // Indexes the rows; refuses a key given twice.
  bool Index() {
    for (const CsvRow& row : table_.rows) {
      const std::string& key = row.fields[0];
      if (key.empty()) continue;
      if (!rows_.emplace(key, &row).second) {
        *error_ = CsvLocation(table_, row) + key + ": duplicate row";
        return false;
      }
    }
    return true;
  }

  // The row 'key', which must have 'values' non-empty values after the key.
  bool Find(const std::string& key, int values, const CsvRow** row) const {
    const auto it = rows_.find(key);
    if (it == rows_.end()) {
      *error_ = table_.file + ": " + key + ": missing row";
      return false;
    }
    *row = it->second;
    for (int i = 1; i <= values; ++i) {
      if (static_cast<int>((*row)->fields.size()) <= i ||
          (*row)->fields[static_cast<size_t>(i)].empty()) {
        *error_ = CsvLocation(table_, **row) + key + ": expected " +
                  std::to_string(values) + (values == 1 ? " value" : " values");
        return false;
      }
    }
    return true;
  }

  // The row 'key' when it is given with a non-empty value, else null.
  const CsvRow* FindOptional(const std::string& key) const {
    const auto it = rows_.find(key);
    if (it == rows_.end() || it->second->fields.size() < 2 ||
        it->second->fields[1].empty()) {
      return nullptr;
    }
    return it->second;
  }

  // Field 'column' of 'row' as a positive finite number.
  bool Positive(const CsvRow& row,
                int column,
                const std::string& name,
                double* value) const {
    if (!CsvFiniteDouble(table_, row, column, name, value, error_)) {
      return false;
    }
    if (!(*value > 0.0)) {
      *error_ = CsvLocation(table_, row) + name + ": must be positive, got " +
                QuoteForMessage(row.fields[static_cast<size_t>(column)]);
      return false;
    }
    return true;
  }

 private:
  const CsvTable& table_;
  std::string* error_;
  std::map<std::string, const CsvRow*> rows_;
};

// Reads N, the number of runs (1 to 999).
bool ReadNumRuns(const CsvTable& table,
                 const MetadataRows& rows,
                 Metadata* metadata,
                 std::string* error) {
  const CsvRow* row = nullptr;
  if (!rows.Find("N", 1, &row)) return false;
  int64_t num_runs = 0;
  if (!CsvInt64(table, *row, 1, "N", &num_runs, error)) return false;
  constexpr int64_t kMaxRuns = 999;
  if (num_runs < 1 || num_runs > kMaxRuns) {
    *error = CsvLocation(table, *row) + "N: expected 1 to " +
             std::to_string(kMaxRuns) + " runs, got " +
             QuoteForMessage(row->fields[1]);
    return false;
  }
  metadata->num_runs = static_cast<int>(num_runs);
  metadata->num_runs_line = row->line;
  return true;
}

bool ReadMetadata(const std::string& path,
                  Metadata* metadata,
                  std::string* error) {
  CsvOptions options;
  options.has_header = false;
  options.max_bytes = kMaxOptiOdomMetadataBytes;
  CsvTable table;
  if (!ReadCsvFile(path, options, &table, error)) return false;
  metadata->file = path;
  MetadataRows rows(&table, error);
  if (!rows.Index()) return false;
  const CsvRow* row = nullptr;
  if (!rows.Find("type", 1, &row)) return false;
  if (row->fields[1] != "diff") {
    *error = CsvLocation(table, *row) +
             "type: expected \"diff\" (differential drive), got " +
             QuoteForMessage(row->fields[1]);
    return false;
  }
  if (!rows.Find("ngear", 1, &row) ||
      !rows.Positive(*row, 1, "ngear", &metadata->ngear) ||
      !rows.Find("encRes", 1, &row) ||
      !rows.Positive(*row, 1, "encRes", &metadata->enc_res) ||
      !rows.Find("Li", 1, &row) ||
      !rows.Positive(*row, 1, "Li", &metadata->wheelbase_m) ||
      !rows.Find("Di", 2, &row) ||
      !rows.Positive(*row, 1, "Di (D_R)", &metadata->diameter_right_m) ||
      !rows.Positive(*row, 2, "Di (D_L)", &metadata->diameter_left_m) ||
      !ReadNumRuns(table, rows, metadata, error)) {
    return false;
  }
  if (const CsvRow* side = rows.FindOptional("L")) {
    if (!rows.Positive(*side, 1, "L", &metadata->side_m)) return false;
    metadata->has_side = true;
  }
  if (!std::isfinite(metadata->ngear * metadata->enc_res)) {
    *error = path + ": ngear * encRes: not a finite number";
    return false;
  }
  return true;
}

// Reads one run file: cumulative counts (right-first increments summed) and
// the ground truth.
bool ReadRun(const std::string& path, DatasetRun* run, std::string* error) {
  CsvOptions options;
  options.has_header = false;
  options.expected_columns = 6;
  options.column_names = {"t_s",
                          "x_gt_m",
                          "y_gt_m",
                          "yaw_gt_rad",
                          "right_counts_per_cycle",
                          "left_counts_per_cycle"};
  CsvTable table;
  if (!ReadCsvFile(path, options, &table, error)) return false;
  if (table.rows.size() < 2) {
    *error = path + ":" + std::to_string(table.rows.size() + 1) +
             ": t_s: " + std::to_string(table.rows.size()) +
             " rows, a run needs at least 2";
    return false;
  }
  run->encoders.reserve(table.rows.size());
  run->ground_truth.reserve(table.rows.size());
  int64_t left = 0;
  int64_t right = 0;
  for (const CsvRow& row : table.rows) {
    TrajectorySample pose;
    int64_t right_increment = 0;
    int64_t left_increment = 0;
    if (!CsvFiniteDouble(table, row, 0, "t_s", &pose.t_s, error) ||
        !CsvFiniteDouble(table, row, 1, "x_gt_m", &pose.T_w_b.x_m, error) ||
        !CsvFiniteDouble(table, row, 2, "y_gt_m", &pose.T_w_b.y_m, error) ||
        !CsvFiniteDouble(
            table, row, 3, "yaw_gt_rad", &pose.T_w_b.yaw_rad, error) ||
        !CsvInt64(
            table, row, 4, "right_counts_per_cycle", &right_increment, error) ||
        !CsvInt64(
            table, row, 5, "left_counts_per_cycle", &left_increment, error)) {
      return false;
    }
    if (!run->ground_truth.empty() &&
        !(pose.t_s > run->ground_truth.back().t_s)) {
      *error = CsvLocation(table, row) + "t_s: time does not increase (" +
               FormatDouble(pose.t_s) + " after " +
               FormatDouble(run->ground_truth.back().t_s) + ")";
      return false;
    }
    if (__builtin_add_overflow(left, left_increment, &left) ||
        __builtin_add_overflow(right, right_increment, &right)) {
      *error = CsvLocation(table, row) +
               "counts_per_cycle: cumulative count overflows int64";
      return false;
    }
    run->encoders.push_back({pose.t_s, left, right});
    run->ground_truth.push_back(pose);
  }
  return true;
}

// Twice the signed area enclosed by the ground-truth path (closed back to its
// start): negative for a clockwise square, positive for a counter-clockwise
// one. Insensitive to how the recorded yaw is wrapped.
double SignedAreaTimesTwo(const std::vector<TrajectorySample>& path) {
  double area = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    const Pose2& a = path[i].T_w_b;
    const Pose2& b = path[(i + 1) % path.size()].T_w_b;
    area += a.x_m * b.y_m - b.x_m * a.y_m;
  }
  return area;
}

// Finds the run files <id>_run-<number>.csv among 'names': numbers 1..N,
// each exactly once (missing ones are found by the caller).
bool FindRunFiles(const std::string& dir,
                  const std::vector<std::string>& names,
                  const std::string& prefix,
                  const Metadata& metadata,
                  const std::string& n_location,
                  std::map<int, std::string>* run_files,
                  std::string* error) {
  for (const std::string& name : names) {
    if (name.compare(0, prefix.size(), prefix) != 0 ||
        !EndsWith(name, ".csv")) {
      continue;
    }
    const std::string number =
        name.substr(prefix.size(), name.size() - prefix.size() - 4);
    int64_t run_number = 0;
    if (number.empty() || number.size() > 4 ||
        number.find_first_not_of("0123456789") != std::string::npos ||
        !ParseInt64(number, &run_number)) {
      *error = InDir(dir, name) + ": not a run file name (expected " + prefix +
               "NN.csv)";
      return false;
    }
    if (run_number < 1 || run_number > metadata.num_runs) {
      *error = InDir(dir, name) + ": run " + std::to_string(run_number) +
               " beyond the recording's runs (" + n_location + ")";
      return false;
    }
    const auto [it, inserted] =
        run_files->emplace(static_cast<int>(run_number), name);
    if (!inserted) {
      *error = InDir(dir, name) + ": run " + std::to_string(run_number) +
               " given twice (also " + it->second + ")";
      return false;
    }
  }
  return true;
}

// Square recordings: under a directory named "square"; elsewhere (except
// under "circular" or "free"), when L is given and N is even.
bool IsSquareRecording(const std::string& dir,
                       const Metadata& metadata,
                       const std::string& n_location,
                       bool* umbmark,
                       std::string* error) {
  const std::string parent = fs::path(dir).parent_path().filename().string();
  *umbmark = false;
  if (parent == "square") {
    *umbmark = true;
  } else if (parent != "circular" && parent != "free") {
    *umbmark = metadata.has_side && metadata.num_runs % 2 == 0;
  }
  if (*umbmark && !metadata.has_side) {
    *error = metadata.file + ": L: missing; a square recording needs its side";
    return false;
  }
  if (*umbmark && metadata.num_runs % 2 != 0) {
    *error = n_location +
             ": a square recording needs an even number of runs "
             "(first half CW, second half CCW)";
    return false;
  }
  return true;
}

// Run 'number' of a square recording: its direction (first half CW), its
// end pose in the run frame, and a check that the ground truth goes round
// that way.
bool SetSquareRun(const std::string& path,
                  int number,
                  int num_runs,
                  DatasetRun* run,
                  std::string* error) {
  run->direction = number <= num_runs / 2 ? Direction::kCw : Direction::kCcw;
  run->has_end = true;
  run->has_end_yaw = true;
  // The end in the run frame (the first ground-truth pose; OptiOdom
  // recordings start at the origin, so this is the last pose itself).
  // The yaw is not normalised: a square's end turns by about 0 either way.
  run->end = ToPose2(Between(ToPose2T(run->ground_truth.front().T_w_b),
                             ToPose2T(run->ground_truth.back().T_w_b)));
  const double area = SignedAreaTimesTwo(run->ground_truth);
  if ((run->direction == Direction::kCw) != (area < 0.0)) {
    *error = path + ": x_gt_m/y_gt_m: the ground truth goes round " +
             (area < 0.0 ? "clockwise" : "counter-clockwise") + ", but run " +
             std::to_string(number) + " of " + std::to_string(num_runs) +
             " is in the " +
             (run->direction == Direction::kCw ? "CW (first" : "CCW (second") +
             " half) of the square recording";
    return false;
  }
  return true;
}

}  // namespace

bool FindOptiOdomMetadata(const std::string& dir, std::string* metadata_path) {
  const std::vector<std::string> metadata_files =
      MetadataFiles(ListDirectory(dir));
  if (metadata_files.empty()) return false;
  *metadata_path = InDir(dir, metadata_files[0]);
  return true;
}

bool LoadOptiOdom(const std::string& dir,
                  Dataset* dataset,
                  std::string* error) {
  *dataset = Dataset{};
  const std::vector<std::string> names = ListDirectory(dir);
  const std::vector<std::string> metadata_files = MetadataFiles(names);
  if (metadata_files.empty()) {
    *error = dir + ": no <id>_metadata.csv (not an OptiOdom recording)";
    return false;
  }
  if (metadata_files.size() > 1) {
    *error = InDir(dir, metadata_files[1]) + ": a second metadata file (also " +
             metadata_files[0] + "); one recording per directory";
    return false;
  }
  const std::string id = metadata_files[0].substr(
      0, metadata_files[0].size() - (sizeof(kMetadataSuffix) - 1));
  Metadata metadata;
  if (!ReadMetadata(InDir(dir, metadata_files[0]), &metadata, error)) {
    return false;
  }
  const std::string n_location = metadata.file + ":" +
                                 std::to_string(metadata.num_runs_line) +
                                 ": N = " + std::to_string(metadata.num_runs);
  const std::string prefix = id + "_run-";
  std::map<int, std::string> run_files;
  bool umbmark = false;
  if (!FindRunFiles(
          dir, names, prefix, metadata, n_location, &run_files, error) ||
      !IsSquareRecording(dir, metadata, n_location, &umbmark, error)) {
    return false;
  }

  dataset->name = id;
  dataset->source_path = dir;
  dataset->format = "optiodom";
  dataset->robot.wheel_diameter_left_m = metadata.diameter_left_m;
  dataset->robot.wheel_diameter_right_m = metadata.diameter_right_m;
  dataset->robot.wheelbase_m = metadata.wheelbase_m;
  dataset->robot.counts_per_rev = metadata.ngear * metadata.enc_res;
  dataset->type =
      umbmark ? ExperimentType::kUmbmark : ExperimentType::kTrajectories;
  dataset->side_m = umbmark ? metadata.side_m : 0.0;

  char run_id[16];
  for (int number = 1; number <= metadata.num_runs; ++number) {
    const auto file = run_files.find(number);
    std::snprintf(run_id, sizeof(run_id), "run-%02d", number);
    if (file == run_files.end()) {
      *error = InDir(dir, prefix + std::string(run_id + 4) + ".csv") +
               ": missing (" + n_location + ")";
      return false;
    }
    DatasetRun run;
    run.id = run_id;
    const std::string path = InDir(dir, file->second);
    if (!ReadRun(path, &run, error) ||
        (umbmark &&
         !SetSquareRun(path, number, metadata.num_runs, &run, error))) {
      return false;
    }
    dataset->runs.push_back(std::move(run));
  }
  return true;
}

}  // namespace odocal::internal
