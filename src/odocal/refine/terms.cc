#include "odocal/refine/terms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "glog/logging.h"
#include "odocal/core/count_increments.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/core/odometry_arcs.h"
#include "odocal/core/pose2.h"
#include "odocal/refine/segmentation.h"
#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

using internal::Fail;

// A trajectory data set must turn at least this much in total to observe E_b.
constexpr double kMinTotalTurn_rad = 0.5 * M_PI;

constexpr const char* kNoiseGroupNames[kNumNoiseGroups] = {
    "end position", "end yaw", "segment position", "segment yaw"};

int AddLog(std::vector<CountIncrement> increments, Terms* terms) {
  for (size_t i = 0; i < terms->logs.size(); ++i) {
    const auto& other = *terms->logs[i];
    if (other.size() == increments.size() &&
        std::equal(other.begin(),
                   other.end(),
                   increments.begin(),
                   [](const CountIncrement& a, const CountIncrement& b) {
                     return a.left == b.left && a.right == b.right;
                   })) {
      return int(i);
    }
  }
  terms->logs.push_back(std::make_shared<const std::vector<CountIncrement>>(
      std::move(increments)));
  return int(terms->logs.size()) - 1;
}

bool SameCounts(const std::vector<EncoderSample>& a,
                const std::vector<EncoderSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].left_ticks != b[i].left_ticks ||
        a[i].right_ticks != b[i].right_ticks) {
      return false;
    }
  }
  return true;
}

bool IsSorted(const std::vector<EncoderSample>& log) {
  for (size_t i = 1; i < log.size(); ++i) {
    if (!(log[i].t_s > log[i - 1].t_s)) return false;
  }
  return true;
}

// The samples of 'gt' whose wheel time (stamp - clock_offset_s) lies inside
// 'counts': all of them at a zero offset.
std::vector<TrajectorySample> InsideWheelLog(
    const std::vector<TrajectorySample>& gt,
    const std::vector<EncoderSample>& counts,
    double clock_offset_s) {
  if (clock_offset_s == 0.0) return gt;
  std::vector<TrajectorySample> inside;
  for (const TrajectorySample& sample : gt) {
    const double t_s = sample.t_s - clock_offset_s;
    if (t_s >= counts.front().t_s && t_s <= counts.back().t_s) {
      inside.push_back(sample);
    }
  }
  return inside;
}

// Cuts one ground-truth trajectory into segments (SegmentBounds).
void AddSegments(const DatasetRun& run,
                 const std::vector<EncoderSample>& counts,
                 const SegmentationOptions& segmentation,
                 const GroundTruthAlignment& alignment,
                 Terms* terms) {
  const double offset_s = alignment.clock_offset_s;
  const std::vector<TrajectorySample> gt =
      InsideWheelLog(run.ground_truth, counts, offset_s);
  if (gt.size() < 2) return;
  bool continues_previous = false;
  for (const auto& [first, last] : SegmentBounds(gt, segmentation)) {
    std::vector<CountIncrement> increments =
        MergeProportionalIncrements(IncrementsBetween(
            counts, gt[first].t_s - offset_s, gt[last].t_s - offset_s));
    if (increments.empty()) continue;
    double distance_m = 0.0, turn_rad = 0.0;
    for (size_t i = first + 1; i <= last; ++i) {
      distance_m += std::hypot(gt[i].T_w_b.x_m - gt[i - 1].T_w_b.x_m,
                               gt[i].T_w_b.y_m - gt[i - 1].T_w_b.y_m);
      turn_rad += std::abs(
          NormalizeAngle(gt[i].T_w_b.yaw_rad - gt[i - 1].T_w_b.yaw_rad));
    }
    SegmentTerm segment;
    segment.measured_T_b0_b1 = BaseMotionFromSensorMotion(
        alignment.T_b_s, RelativePose(gt[first].T_w_b, gt[last].T_w_b));
    terms->logs.push_back(std::make_shared<const std::vector<CountIncrement>>(
        std::move(increments)));
    segment.log = int(terms->logs.size()) - 1;
    segment.continues_previous = continues_previous;
    continues_previous = true;
    terms->segments.push_back(segment);
    terms->total_turn_rad += turn_rad;
    terms->total_distance_m += distance_m;
  }
}

// The log index of a UMBmark run's counts: an identical raw log already
// converted, or a new (compressed) one.
int EndTermLog(
    const DatasetRun& run,
    const std::vector<EncoderSample>& log,
    std::vector<std::pair<const std::vector<EncoderSample>*, int>>* raw_logs,
    Terms* terms) {
  for (const auto& [raw, index] : *raw_logs) {
    if (SameCounts(*raw, log)) return index;
  }
  // The merged increments in one pass over the samples, exact in integers.
  const int index = AddLog(OdometryArcs(log), terms);
  if (&log == &run.encoders) raw_logs->push_back({&log, index});
  return index;
}

}  // namespace

bool BuildTerms(const Dataset& dataset,
                const SegmentationOptions& segmentation,
                const GroundTruthAlignment& alignment,
                Terms* terms,
                std::string* error) {
  // Logs already converted, to skip converting identical ones again.
  std::vector<std::pair<const std::vector<EncoderSample>*, int>> raw_logs;
  for (const DatasetRun& run : dataset.runs) {
    const bool trajectory = dataset.type == ExperimentType::kTrajectories &&
                            run.ground_truth.size() >= 2;
    if (!trajectory && !run.has_end) {
      if (dataset.type == ExperimentType::kTrajectories) continue;
      return Fail(error, "run " + run.id + ": no measured end pose");
    }
    // A run without a log drove the commanded square (CONVENTIONS §6/§7).
    std::vector<EncoderSample> commanded;
    const std::vector<EncoderSample>* log =
        RunCounts(dataset, run, &commanded, error);
    if (log == nullptr) return false;
    if (log->size() < 2) {
      return Fail(
          error, "run " + run.id + ": an encoder log needs at least 2 samples");
    }
    if (!IsSorted(*log)) {
      return Fail(error,
                  "run " + run.id + ": encoder times are not increasing");
    }
    if (trajectory) {
      AddSegments(run, *log, segmentation, alignment, terms);
      continue;
    }
    EndTerm term;
    term.log = EndTermLog(run, *log, &raw_logs, terms);
    term.measured_T_o_b = run.end;
    term.use_yaw = run.has_end_yaw;
    terms->end_terms.push_back(term);
    if (run.direction == Direction::kCw) ++terms->num_cw;
    if (run.direction == Direction::kCcw) ++terms->num_ccw;
  }
  if (terms->end_terms.empty() && terms->segments.empty()) {
    return Fail(error,
                dataset.type == ExperimentType::kTrajectories
                    ? "no run with a ground-truth trajectory or a measured end"
                    : "no run with a measured end pose");
  }
  const bool rest_to_rest = !std::isfinite(segmentation.max_distance_m) &&
                            !std::isfinite(segmentation.max_turn_rad);
  if (rest_to_rest && !terms->segments.empty() &&
      int(terms->segments.size()) < segmentation.min_segments &&
      terms->total_distance_m > 0.0) {
    // Too few rests: windows of 1 / rest_free_windows of the travel.
    SegmentationOptions windows = segmentation;
    windows.max_distance_m =
        terms->total_distance_m / double(segmentation.rest_free_windows);
    *terms = Terms();
    return BuildTerms(dataset, windows, alignment, terms, error);
  }
  return true;
}

std::string StructuralDeficiency(const Dataset& dataset, const Terms& terms) {
  if (dataset.type == ExperimentType::kUmbmark) {
    if (terms.num_cw == 0 || terms.num_ccw == 0) {
      return std::string("only ") + (terms.num_cw == 0 ? "CCW" : "CW") +
             " runs: a one-directional square sees E_b and E_d only through "
             "alpha + beta (CONVENTIONS §4); drive both directions";
    }
    return "";
  }
  if (!terms.segments.empty()) {
    if (terms.total_turn_rad < kMinTotalTurn_rad) {
      char buffer[160];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the trajectories turn only %.3g rad in total: E_b needs "
                    "turning (at least %.3g rad)",
                    terms.total_turn_rad,
                    kMinTotalTurn_rad);
      return buffer;
    }
    if (terms.total_distance_m <= 0.0) {
      return "the trajectories do not move: E_s needs measured distances";
    }
  }
  return "";
}

int NumResiduals(const Terms& terms) {
  int m = 3 * int(terms.segments.size());
  for (const EndTerm& term : terms.end_terms) m += term.use_yaw ? 3 : 2;
  return m;
}

const char* NoiseGroupName(int group) {
  CHECK_GE(group, 0);
  CHECK_LT(group, kNumNoiseGroups);
  return kNoiseGroupNames[group];
}

double* Weights::Std(int group) {
  switch (group) {
    case kEndPosition:
      return &end_position_std_m;
    case kEndYaw:
      return &end_yaw_std_rad;
    case kSegmentPosition:
      return &segment_position_std_m;
    default:
      return &segment_yaw_std_rad;
  }
}

double Weights::Std(int group) const {
  return *const_cast<Weights*>(this)->Std(group);
}

bool Weights::AnyUnknown() const {
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    if (present[g] && !known[g]) return true;
  }
  return false;
}

bool Weights::AllUnknown() const {
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    if (present[g] && known[g]) return false;
  }
  return true;
}

int Weights::NumPresent() const {
  int n = 0;
  for (int g = 0; g < kNumNoiseGroups; ++g) n += present[g] ? 1 : 0;
  return n;
}

Weights InitialWeights(const Dataset& dataset, const Terms& terms) {
  Weights weights;
  const bool position_known =
      dataset.has_measurement && dataset.measurement.position_std_m > 0.0;
  const bool yaw_known =
      dataset.has_measurement && dataset.measurement.yaw_std_rad > 0.0;
  if (position_known) {
    weights.end_position_std_m = dataset.measurement.position_std_m;
  }
  if (yaw_known) weights.end_yaw_std_rad = dataset.measurement.yaw_std_rad;
  bool uses_yaw = false;
  for (const EndTerm& term : terms.end_terms) uses_yaw |= term.use_yaw;
  weights.present[kEndPosition] = !terms.end_terms.empty();
  weights.present[kEndYaw] = uses_yaw;
  weights.present[kSegmentPosition] = !terms.segments.empty();
  weights.present[kSegmentYaw] = !terms.segments.empty();
  weights.known[kEndPosition] = position_known;
  weights.known[kEndYaw] = yaw_known;
  // The segment noise is the robot's own slip: never given.
  weights.noise_known = !weights.AnyUnknown();
  return weights;
}

std::vector<int> RowGroups(const Terms& terms) {
  std::vector<int> groups;
  for (const EndTerm& term : terms.end_terms) {
    groups.push_back(kEndPosition);
    groups.push_back(kEndPosition);
    if (term.use_yaw) groups.push_back(kEndYaw);
  }
  for (size_t i = 0; i < terms.segments.size(); ++i) {
    groups.push_back(kSegmentPosition);
    groups.push_back(kSegmentPosition);
    groups.push_back(kSegmentYaw);
  }
  return groups;
}

}  // namespace odocal::internal
