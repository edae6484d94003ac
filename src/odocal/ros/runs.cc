#include "odocal/ros/runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/pose2.h"
#include "odocal/io/csv.h"
#include "odocal/odometry.h"
#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

// A run's start and end pose are taken from the ground-truth sample nearest
// to the run's first and last wheel sample; both lie in a rest, so any
// sample of that rest is the same pose, but one further than this from the
// wheel sample means the truth stream has a gap there.
constexpr double kMaxTruthGap_s = 0.5;

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// 'yaw_rad' plus the multiple of 2 pi that brings it nearest to 'near_rad'.
double UnwrapNear(double yaw_rad, double near_rad) {
  return yaw_rad + 2.0 * M_PI * std::round((near_rad - yaw_rad) / (2.0 * M_PI));
}

// The truth sample nearest to t_s, or nullptr (with 'error') when none is
// within kMaxTruthGap_s.
const TrajectorySample* NearestTruth(const std::vector<TrajectorySample>& truth,
                                     double t_s,
                                     const std::string& what,
                                     std::string* error) {
  const auto it = std::lower_bound(
      truth.begin(), truth.end(), t_s, [](const TrajectorySample& s, double t) {
        return s.t_s < t;
      });
  const TrajectorySample* best = nullptr;
  if (it != truth.end()) best = &*it;
  if (it != truth.begin() &&
      (best == nullptr || t_s - (it - 1)->t_s < best->t_s - t_s)) {
    best = &*(it - 1);
  }
  if (best == nullptr || std::abs(best->t_s - t_s) > kMaxTruthGap_s) {
    Fail(error,
         "no ground-truth pose within " + Format("%.1f", kMaxTruthGap_s) +
             " s of the " + what + " (t = " + Format("%.2f", t_s) +
             " s; the truth covers " +
             (truth.empty() ? std::string("nothing")
                            : Format("%.2f", truth.front().t_s) + ".." +
                                  Format("%.2f", truth.back().t_s) + " s") +
             ")");
    return nullptr;
  }
  return best;
}

// The truth within [start, end] of 'counts', in the run frame, yaw unwrapped
// along the path.
bool TruthInRun(const std::vector<TrajectorySample>& truth_w,
                const Pose2& T_w_b0,
                double start_s,
                double end_s,
                std::vector<TrajectorySample>* truth_run) {
  double previous_yaw = 0.0;
  for (const TrajectorySample& sample : truth_w) {
    if (sample.t_s < start_s || sample.t_s > end_s) continue;
    Pose2 T_b0_b = RelativePose(T_w_b0, sample.T_w_b);
    T_b0_b.yaw_rad = UnwrapNear(T_b0_b.yaw_rad, previous_yaw);
    previous_yaw = T_b0_b.yaw_rad;
    truth_run->push_back({sample.t_s, T_b0_b});
  }
  return truth_run->size() >= 2;
}

std::string RunLabel(size_t index, const ImportedRun& run) {
  return "run " + std::to_string(index + 1) + " (" +
         Format("%.2f", run.start_s) + ".." + Format("%.2f", run.end_s) + " s)";
}

// Direction, end and ground truth of one run.
bool CompleteRun(const ImportConfig& config,
                 const std::vector<TrajectorySample>& truth_w,
                 const std::vector<MeasuredEnd>* ends,
                 size_t index,
                 DatasetRun* run,
                 ImportedRun* row,
                 std::string* error) {
  const std::string label = RunLabel(index, *row);
  if (config.type == ExperimentType::kUmbmark) {
    if (std::abs(row->turn_rad) < M_PI || std::abs(row->turn_rad) > 3 * M_PI) {
      return Fail(error,
                  label + ": turns " +
                      Format("%.0f", row->turn_rad * 180 / M_PI) +
                      " deg by the nominal odometry; a UMBmark square turns "
                      "+-360 (check the wheel joints and runs.rest_s)");
    }
    run->direction = row->turn_rad < 0.0 ? Direction::kCw : Direction::kCcw;
    row->direction = run->direction;
  }
  const bool umbmark = config.type == ExperimentType::kUmbmark;
  if (ends != nullptr) {
    const MeasuredEnd& end = (*ends)[index];
    run->has_end = true;
    run->has_end_yaw = end.has_yaw;
    run->end = end.end;
    row->end_from = config.runs.ends_file + ":" + std::to_string(end.line);
  } else {
    const TrajectorySample* start =
        NearestTruth(truth_w, row->start_s, label + " start", error);
    const TrajectorySample* stop =
        start == nullptr
            ? nullptr
            : NearestTruth(truth_w, row->end_s, label + " end", error);
    if (stop == nullptr) return false;
    if (umbmark) {
      run->has_end = run->has_end_yaw = true;
      run->end = RelativePose(start->T_w_b, stop->T_w_b);
      run->end.yaw_rad = UnwrapNear(run->end.yaw_rad, row->turn_rad);
      row->end_from = "ground truth";
    } else if (!TruthInRun(truth_w,
                           start->T_w_b,
                           row->start_s,
                           row->end_s,
                           &run->ground_truth)) {
      return Fail(error, label + ": fewer than two ground-truth poses");
    }
  }
  row->has_end = run->has_end;
  row->end = run->end;
  return true;
}

}  // namespace

std::vector<Motion> FindMotions(const std::vector<EncoderSample>& log,
                                const RobotParams& robot,
                                const RunRules& rules) {
  const WheelScales<double> scales = WheelScalesOf<double>(robot);
  const double still_left = rules.still_m / scales.left_m_per_count;
  const double still_right = rules.still_m / scales.right_m_per_count;
  std::vector<Motion> motions;
  size_t start = 0;
  for (size_t i = 0; i < log.size();) {
    int64_t lo_l = log[i].left_ticks, hi_l = lo_l;
    int64_t lo_r = log[i].right_ticks, hi_r = lo_r;
    size_t j = i;
    while (j + 1 < log.size()) {
      const EncoderSample& next = log[j + 1];
      const int64_t l0 = std::min(lo_l, next.left_ticks);
      const int64_t l1 = std::max(hi_l, next.left_ticks);
      const int64_t r0 = std::min(lo_r, next.right_ticks);
      const int64_t r1 = std::max(hi_r, next.right_ticks);
      if (double(l1 - l0) > still_left || double(r1 - r0) > still_right) break;
      lo_l = l0, hi_l = l1, lo_r = r0, hi_r = r1;
      ++j;
    }
    if (log[j].t_s - log[i].t_s < rules.rest_s) {
      ++i;
      continue;
    }
    if (i > start) motions.push_back({start, i});
    start = j;
    i = j + 1;
  }
  if (!log.empty() && start < log.size() - 1) {
    motions.push_back({start, log.size() - 1});
  }
  return motions;
}

bool ReadMeasuredEnds(const std::string& path,
                      std::vector<MeasuredEnd>* ends,
                      std::string* error) {
  CsvTable table;
  CsvOptions options;
  options.skip_comments_and_blank_lines = true;
  std::vector<int> columns;
  std::vector<std::string> unknown;
  std::string message;
  std::string* out = error != nullptr ? error : &message;
  const std::vector<std::string> known = {"run", "x_m", "y_m", "yaw_rad"};
  if (!ReadCsvFile(path, options, &table, out) ||
      !FindCsvColumns(table, known, &columns, &unknown, out)) {
    return false;
  }
  if (columns[0] < 0 || columns[1] < 0 || columns[2] < 0 || !unknown.empty()) {
    return Fail(error,
                CsvHeaderMismatch(table, {"run", "x_m", "y_m"}) +
                    " (columns in any order; optional yaw_rad)");
  }
  ends->clear();
  for (const CsvRow& row : table.rows) {
    int64_t run = 0;
    MeasuredEnd end;
    end.line = row.line;
    end.has_yaw = columns[3] >= 0;
    if (!CsvInt64(table, row, columns[0], "run", &run, out) ||
        !CsvFiniteDouble(table, row, columns[1], "x_m", &end.end.x_m, out) ||
        !CsvFiniteDouble(table, row, columns[2], "y_m", &end.end.y_m, out) ||
        (end.has_yaw &&
         !CsvFiniteDouble(
             table, row, columns[3], "yaw_rad", &end.end.yaw_rad, out))) {
      return false;
    }
    if (run != int64_t(ends->size()) + 1) {
      return Fail(
          error,
          CsvLocation(table, row) + "run: expected " +
              std::to_string(ends->size() + 1) +
              " (runs are numbered 1, 2, ... in recording order), got " +
              std::to_string(run));
    }
    ends->push_back(end);
  }
  if (ends->empty()) return Fail(error, path + ": no rows");
  return true;
}

bool AssembleDataset(const ImportConfig& config,
                     const std::vector<EncoderSample>& log,
                     const std::vector<TrajectorySample>& truth_w,
                     const std::vector<MeasuredEnd>* ends,
                     Dataset* dataset,
                     ImportReport* report,
                     std::string* error) {
  Dataset out;
  out.name = config.name;
  out.format = "odocal/1";
  out.robot = config.robot;
  out.type = config.type;
  out.side_m = config.side_m;
  out.has_measurement = config.has_measurement;
  out.measurement = config.measurement;
  ImportReport rows;
  for (const Motion& motion : FindMotions(log, config.robot, config.runs)) {
    DatasetRun run;
    const EncoderSample& first = log[motion.begin];
    for (size_t i = motion.begin; i <= motion.end; ++i) {
      run.encoders.push_back({log[i].t_s,
                              log[i].left_ticks - first.left_ticks,
                              log[i].right_ticks - first.right_ticks});
    }
    ImportedRun row;
    row.distance_m = OdometryPathLengthM(config.robot, run.encoders);
    if (row.distance_m < config.runs.min_distance_m) {
      ++rows.dropped_motions;
      continue;
    }
    row.start_s = first.t_s;
    row.end_s = log[motion.end].t_s;
    row.samples = int(run.encoders.size());
    row.turn_rad = IntegrateOdometry(config.robot, run.encoders).yaw_rad;
    char id[32];
    std::snprintf(id, sizeof(id), "run-%02zu", rows.runs.size() + 1);
    row.id = run.id = id;
    out.runs.push_back(std::move(run));
    rows.runs.push_back(row);
  }
  if (out.runs.empty()) {
    return Fail(
        error,
        "no run found: " + std::to_string(log.size()) + " wheel samples over " +
            Format("%.1f", log.empty() ? 0.0 : log.back().t_s - log[0].t_s) +
            " s, no motion between rests of at least " +
            Format("%g", config.runs.min_distance_m) +
            " m (runs.min_distance_m)");
  }
  if (ends != nullptr && ends->size() != out.runs.size()) {
    return Fail(error,
                config.runs.ends_file + ": " + std::to_string(ends->size()) +
                    " measured ends for " + std::to_string(out.runs.size()) +
                    " runs found in the recording (odocal import --dry_run "
                    "shows them)");
  }
  for (size_t i = 0; i < out.runs.size(); ++i) {
    if (!CompleteRun(
            config, truth_w, ends, i, &out.runs[i], &rows.runs[i], error)) {
      return false;
    }
  }
  *dataset = std::move(out);
  if (report != nullptr) {
    report->runs = std::move(rows.runs);
    report->dropped_motions = rows.dropped_motions;
  }
  return true;
}

}  // namespace odocal::internal
