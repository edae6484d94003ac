// Plausibility checks on a loaded dataset; see methods/plausibility.h.
#include "odocal/methods/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/methods/plausibility_steps.h"
#include "odocal/odometry.h"

namespace odocal::internal {

std::string FindingNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string RunLabel(const DatasetRun& run) { return "run " + run.id; }

namespace {

constexpr double kPi = 3.14159265358979323846;
// Ground truth that stays within these of its first pose did not move.
constexpr double kStillGroundTruth_m = 0.05;
constexpr double kStillGroundTruth_rad = 0.1;

// Metres of wheel arc per count.
double MetresPerTick(const RobotParams& robot, double diameter_m) {
  return MetresPerCount(diameter_m, robot.counts_per_rev);
}

// A recorded log (not counts generated from the commanded square).
bool HasLog(const DatasetRun& run) {
  return !run.encoders_commanded && !run.encoders.empty();
}

bool IsSquareRun(const Dataset& dataset, const DatasetRun& run) {
  return dataset.type == ExperimentType::kUmbmark &&
         run.direction != Direction::kNone;
}

// The first raw count against the range of robot.counter_bits (the later
// rows are unwrapped on load, so only the first keeps its raw value).
void CheckRawRange(const Dataset& dataset,
                   const DatasetRun& run,
                   PlausibilityFindings* findings) {
  const int bits = dataset.counter_bits;
  if (bits <= 0 || bits >= 63) return;
  const int64_t low = -(int64_t{1} << (bits - 1));
  const int64_t high = (int64_t{1} << bits) - 1;
  for (int64_t raw :
       {run.encoders[0].left_ticks, run.encoders[0].right_ticks}) {
    if (raw < low || raw > high) {
      findings->warnings.push_back(
          RunLabel(run) + ": the first count " + std::to_string(raw) +
          " lies outside the range of a " + std::to_string(bits) +
          "-bit counter (robot.counter_bits): the counter is wider; the "
          "steps are unwrapped modulo 2^" +
          std::to_string(bits) +
          ", right only while every step stays below 2^" +
          std::to_string(bits - 1) + " counts; fix robot.counter_bits");
      return;
    }
  }
}

// How far the ground truth gets from its first pose.
bool GroundTruthMoves(const DatasetRun& run) {
  if (run.ground_truth.empty()) return false;
  const Pose2& first = run.ground_truth.front().T_w_b;
  for (const TrajectorySample& sample : run.ground_truth) {
    if (std::hypot(sample.T_w_b.x_m - first.x_m, sample.T_w_b.y_m - first.y_m) >
            kStillGroundTruth_m ||
        std::abs(NormalizeAngle(sample.T_w_b.yaw_rad - first.yaw_rad)) >
            kStillGroundTruth_rad) {
      return true;
    }
  }
  return false;
}

// The count range (largest minus smallest count) of each wheel of 'log'
// (not empty), in one pass.
struct CountRanges {
  int64_t left;
  int64_t right;
};

CountRanges CountRangesOf(const std::vector<EncoderSample>& log) {
  int64_t left_low = log[0].left_ticks, left_high = left_low;
  int64_t right_low = log[0].right_ticks, right_high = right_low;
  for (const EncoderSample& sample : log) {
    left_low = std::min(left_low, sample.left_ticks);
    left_high = std::max(left_high, sample.left_ticks);
    right_low = std::min(right_low, sample.right_ticks);
    right_high = std::max(right_high, sample.right_ticks);
  }
  return {left_high - left_low, right_high - right_low};
}

// Too few samples and frozen wheels. Returns false when the run is not
// worth checking further (fatal, or no motion at all).
bool CheckSamplesAndMotion(const Dataset& dataset,
                           const DatasetRun& run,
                           PlausibilityFindings* findings) {
  const bool square = IsSquareRun(dataset, run);
  const size_t n = run.encoders.size();
  // Spelled out only for a finding.
  const auto samples = [n] {
    return std::to_string(n) + " sample" + (n == 1 ? "" : "s");
  };
  if (square && n < size_t(kMinSquareSamples)) {
    findings->fatal.push_back(
        RunLabel(run) + ": its encoder log has " + samples() +
        "; a square (4 straights, 4 turns) needs at least " +
        std::to_string(kMinSquareSamples) +
        ": a truncated log or the wrong file");
    return false;
  }
  if (!square && n < 2) {
    findings->fatal.push_back(RunLabel(run) + ": its encoder log has " +
                              samples() + "; a run needs at least 2");
    return false;
  }
  if (!square && n == 2) {
    findings->warnings.push_back(
        RunLabel(run) +
        ": its encoder log has 2 samples, so the run is one arc; log the "
        "encoders at a higher rate");
  }
  const CountRanges ranges = CountRangesOf(run.encoders);
  const bool left_frozen = ranges.left <= kFrozen_ticks;
  const bool right_frozen = ranges.right <= kFrozen_ticks;
  if (left_frozen && right_frozen) {
    const std::string what =
        RunLabel(run) + ": neither encoder moves over " + samples();
    if (square || GroundTruthMoves(run)) {
      findings->fatal.push_back(
          what + (square ? "" : " while its ground truth moves") +
          ": a frozen log or the wrong file");
    } else {
      findings->warnings.push_back(what +
                                   " (nor its ground truth): the run "
                                   "adds nothing; drop it");
    }
    return false;
  }
  if (left_frozen || right_frozen) {
    const std::string what = RunLabel(run) + ": the " +
                             (left_frozen ? "left" : "right") +
                             " encoder does not move while the other counts";
    if (square) {
      findings->fatal.push_back(
          what +
          "; a square drives both wheels: a dead encoder or a "
          "wrong column");
      return false;
    }
    findings->warnings.push_back(what +
                                 ": a dead encoder, unless the "
                                 "robot pivoted on that wheel");
  }
  return true;
}

// 'per_run' into 'out', or the one line all(first) when every one of
// 'checked' (at least 2) runs is in it.
void AddPerRunOrAll(const std::vector<std::string>& per_run,
                    size_t checked,
                    const std::function<std::string(const std::string&)>& all,
                    std::vector<std::string>* out) {
  if (checked >= 2 && per_run.size() == checked) {
    out->push_back(all(per_run.front()));
  } else {
    out->insert(out->end(), per_run.begin(), per_run.end());
  }
}

// Direction labels, turning and path length of the square runs that passed
// the motion checks.
void CheckSquares(const Dataset& dataset,
                  const std::vector<const DatasetRun*>& runs,
                  PlausibilityFindings* findings) {
  const std::string fix =
      ": check side_m (metres), robot.counts_per_rev (x4 quadrature?) and "
      "the wheel diameters";
  std::vector<std::string> contradicting, short_paths, odd_paths;
  size_t labelled = 0, measured = 0;
  const bool has_side = std::isfinite(dataset.side_m) && dataset.side_m > 0.0;
  for (const DatasetRun* run : runs) {
    const double turn_rad =
        EncoderHeadingChangeRad(dataset.robot, run->encoders);
    const double turn_ratio = std::abs(turn_rad) / (2.0 * kPi);
    // The findings' texts, spelled out only for a finding.
    const auto turns = [&] {
      return RunLabel(*run) + " (" + DirectionName(run->direction) +
             "): its encoders turn " + FindingNumber(turn_rad) + " rad";
    };
    if (turn_ratio < kSquareTurnRatioFatalMin ||
        turn_ratio > kSquareTurnRatioFatalMax) {
      findings->fatal.push_back(
          turns() + ", " + FindingNumber(turn_ratio) +
          " x the 2 pi of a square: check robot.wheelbase_m, the wheel "
          "diameters and counts_per_rev, or the run is no square");
      continue;
    }
    if (turn_ratio < kSquareTurnRatioWarnMin ||
        turn_ratio > kSquareTurnRatioWarnMax) {
      findings->warnings.push_back(
          turns() + ", " + FindingNumber(turn_ratio) +
          " x the 2 pi of a square, outside the E_b box [0.8, 1.25]: check "
          "robot.wheelbase_m");
    }
    ++labelled;
    const bool ccw_turn = turn_rad > 0.0;
    if (ccw_turn != (run->direction == Direction::kCcw)) {
      contradicting.push_back(turns() + " (" + (ccw_turn ? "ccw" : "cw") + ")");
    }
    if (!has_side) continue;
    ++measured;
    const double path_m = OdometryPathLengthM(dataset.robot, run->encoders);
    const double ratio = path_m / (4.0 * dataset.side_m);
    const auto drives = [&] {
      return RunLabel(*run) + ": its encoders drive " + FindingNumber(path_m) +
             " m, " + FindingNumber(ratio) + " x the square's 4 x side_m = " +
             FindingNumber(4.0 * dataset.side_m) + " m";
    };
    if (ratio < kSquarePathRatioFatalMin || ratio > kSquarePathRatioFatalMax) {
      short_paths.push_back(drives());
    } else if (ratio < kSquarePathRatioWarnMin ||
               ratio > kSquarePathRatioWarnMax) {
      odd_paths.push_back(drives() + ", outside the E_s box [0.8, 1.25]" + fix);
    }
  }
  std::vector<std::string> per_run;
  for (const std::string& line : contradicting) {
    per_run.push_back(line + ", against its label: fix its direction");
  }
  AddPerRunOrAll(
      per_run,
      labelled,
      [](const std::string& first) {
        return "every run turns against its direction label (" + first +
               "): the left and right encoder columns look swapped; swap "
               "left_ticks and right_ticks (or every cw and ccw label)";
      },
      &findings->fatal);
  per_run.clear();
  for (const std::string& line : short_paths) {
    per_run.push_back(line + ": an aborted run or the wrong file");
  }
  AddPerRunOrAll(
      per_run,
      measured,
      [&fix](const std::string& first) {
        return "every run contradicts side_m (" +
               first.substr(0, first.find(": an aborted")) + ")" + fix;
      },
      &findings->fatal);
  AddPerRunOrAll(
      odd_paths,
      measured,
      [&fix](const std::string& first) {
        return "every run's path is outside the E_s box [0.8, 1.25] x 4 x "
               "side_m (" +
               first.substr(0, first.find(", outside")) + ")" + fix;
      },
      &findings->warnings);
}

// Linear interpolation of 'values' over 'times' (sorted) at 't'.
double Interpolate(const std::vector<double>& times,
                   const std::vector<double>& values,
                   double t) {
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  if (upper == times.begin()) return values.front();
  if (upper == times.end()) return values.back();
  const size_t i = size_t(upper - times.begin());
  const double w = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return values[i - 1] + w * (values[i] - values[i - 1]);
}

// The cosine between the encoders' and the ground truth's heading
// increments over the windows of [t0_s, t1_s]; NaN when the ground truth
// turns too little to compare.
double TurnCosine(const RobotParams& robot,
                  const DatasetRun& run,
                  double t0_s,
                  double t1_s) {
  std::vector<double> enc_t, enc_yaw, gt_t, gt_yaw;
  const double left_m = MetresPerTick(robot, robot.wheel_diameter_left_m);
  const double right_m = MetresPerTick(robot, robot.wheel_diameter_right_m);
  for (const EncoderSample& sample : run.encoders) {
    enc_t.push_back(sample.t_s);
    enc_yaw.push_back((double(sample.right_ticks) * right_m -
                       double(sample.left_ticks) * left_m) /
                      robot.wheelbase_m);
  }
  double unwrapped_rad = 0.0;
  for (size_t i = 0; i < run.ground_truth.size(); ++i) {
    if (i > 0) {
      unwrapped_rad += NormalizeAngle(run.ground_truth[i].T_w_b.yaw_rad -
                                      run.ground_truth[i - 1].T_w_b.yaw_rad);
    }
    gt_t.push_back(run.ground_truth[i].t_s);
    gt_yaw.push_back(unwrapped_rad);
  }
  double dot = 0.0, enc_sq = 0.0, gt_sq = 0.0, gt_turn_rad = 0.0;
  for (int k = 0; k < kTurnComparisonWindows; ++k) {
    const double a_s = t0_s + (t1_s - t0_s) * k / kTurnComparisonWindows;
    const double b_s = t0_s + (t1_s - t0_s) * (k + 1) / kTurnComparisonWindows;
    const double enc =
        Interpolate(enc_t, enc_yaw, b_s) - Interpolate(enc_t, enc_yaw, a_s);
    const double gt =
        Interpolate(gt_t, gt_yaw, b_s) - Interpolate(gt_t, gt_yaw, a_s);
    dot += enc * gt;
    enc_sq += enc * enc;
    gt_sq += gt * gt;
    gt_turn_rad += std::abs(gt);
  }
  if (gt_turn_rad < kMinTurnForComparison_rad || enc_sq <= 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return dot / std::sqrt(enc_sq * gt_sq);
}

// Time overlap of encoders and ground truth, and whether they turn alike.
void CheckGroundTruth(const Dataset& dataset,
                      const std::vector<const DatasetRun*>& runs,
                      PlausibilityFindings* findings) {
  std::vector<std::string> opposite;
  size_t compared = 0;
  for (const DatasetRun* run : runs) {
    const auto& gt = run->ground_truth;
    const auto& log = run->encoders;
    const double gt_span_s = gt.back().t_s - gt.front().t_s;
    if (!(gt_span_s > 0.0)) continue;
    const double t0_s = std::max(gt.front().t_s, log.front().t_s);
    const double t1_s = std::min(gt.back().t_s, log.back().t_s);
    const double coverage = std::max(0.0, t1_s - t0_s) / gt_span_s;
    const std::string covers =
        RunLabel(*run) +
        ": its encoder log (t = " + FindingNumber(log.front().t_s) + ".." +
        FindingNumber(log.back().t_s) + " s) covers " +
        FindingNumber(100.0 * coverage) +
        " % of its ground truth's time span (t = " +
        FindingNumber(gt.front().t_s) + ".." + FindingNumber(gt.back().t_s) +
        " s)";
    if (coverage < kMinGroundTruthCoverage) {
      findings->fatal.push_back(
          covers + ": the two are on different clocks; give both t_s on one");
      continue;
    }
    if (coverage < kWarnGroundTruthCoverage) {
      findings->warnings.push_back(
          covers + ": the ground truth outside it has no counts");
    }
    const double cosine = TurnCosine(dataset.robot, *run, t0_s, t1_s);
    if (std::isnan(cosine)) continue;
    ++compared;
    if (cosine < kOppositeTurnCosine) {
      opposite.push_back(RunLabel(*run) +
                         ": its encoders turn against its "
                         "ground truth (cosine of the "
                         "heading increments " +
                         FindingNumber(cosine) + ")");
    }
  }
  std::vector<std::string> per_run;
  for (const std::string& line : opposite) {
    per_run.push_back(line +
                      ": swapped columns in this log, or the wrong "
                      "file");
  }
  AddPerRunOrAll(
      per_run,
      compared,
      [](const std::string& first) {
        return "every run turns against its ground truth (" +
               first.substr(0, first.find(": swapped")) +
               "): the left and right encoder columns look swapped, or the "
               "ground truth is mirrored (y and yaw negated)";
      },
      &findings->fatal);
}

}  // namespace

double EncoderHeadingChangeRad(const RobotParams& robot,
                               const std::vector<EncoderSample>& log) {
  if (log.size() < 2) return 0.0;
  const double left_ticks =
      double(log.back().left_ticks) - double(log.front().left_ticks);
  const double right_ticks =
      double(log.back().right_ticks) - double(log.front().right_ticks);
  return (right_ticks * MetresPerTick(robot, robot.wheel_diameter_right_m) -
          left_ticks * MetresPerTick(robot, robot.wheel_diameter_left_m)) /
         robot.wheelbase_m;
}

PlausibilityFindings CheckPlausibility(const Dataset& dataset) {
  PlausibilityFindings findings;
  std::vector<const DatasetRun*> squares, with_ground_truth;
  for (const DatasetRun& run : dataset.runs) {
    if (!HasLog(run)) continue;
    CheckRawRange(dataset, run, &findings);
    if (!CheckSamplesAndMotion(dataset, run, &findings)) continue;
    const size_t num_fatal = findings.fatal.size();
    CheckEncoderSteps(dataset, run, &findings);
    if (findings.fatal.size() > num_fatal) continue;
    if (IsSquareRun(dataset, run)) squares.push_back(&run);
    if (run.ground_truth.size() >= 2) with_ground_truth.push_back(&run);
  }
  CheckSquares(dataset, squares, &findings);
  CheckGroundTruth(dataset, with_ground_truth, &findings);
  return findings;
}

}  // namespace odocal::internal
