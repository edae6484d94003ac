// The encoder-step checks of CheckPlausibility; see
// methods/plausibility_steps.h.
#include "odocal/methods/plausibility_steps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"

namespace odocal::internal {
namespace {

// Metres of wheel arc per count.
double MetresPerTick(const RobotParams& robot, double diameter_m) {
  return MetresPerCount(diameter_m, robot.counts_per_rev);
}

// The median (the upper one of an even count) of the 'n' > 0 values at
// 'values', which it reorders.
double MedianOf(double* values, size_t n) {
  double* const middle = values + n / 2;
  std::nth_element(values, middle, values + n);
  return *middle;
}

// The width of a counter whose wrap explains a step of 'step_ticks' within
// 'slack_ticks' (the most the wheel can really have moved), or 0.
int WrapBits(double step_ticks, double slack_ticks) {
  for (int bits = 8; bits <= 63; ++bits) {
    if (std::abs(std::abs(step_ticks) - std::ldexp(1.0, bits)) <= slack_ticks) {
      return bits;
    }
  }
  return 0;
}

// Why a step is too large and what to do about it.
std::string StepCause(int counter_bits, double step_ticks, double slack) {
  if (counter_bits > 0) {
    return "with robot.counter_bits: " + std::to_string(counter_bits) +
           " the unwrapped step is still too large: the counter is wider "
           "than that (raw values beyond counter_bits) or the row is "
           "corrupt; fix robot.counter_bits";
  }
  const int bits = WrapBits(step_ticks, slack);
  if (bits > 0) {
    return "a " + std::to_string(bits) +
           "-bit counter wrap; set robot.counter_bits: " + std::to_string(bits);
  }
  return "a counter wrap (set robot.counter_bits) or a corrupt row";
}

// The fatal finding of the too large step 'step_ticks' of 'wheel' (0 left,
// 1 right) at sample 'i' of 'run', 'dt_s' after the sample before.
std::string TooFastStep(const Dataset& dataset,
                        const DatasetRun& run,
                        size_t i,
                        int wheel,
                        double step_ticks,
                        double arc_m,
                        double dt_s,
                        double allowed_ticks) {
  return RunLabel(run) + ": sample " + std::to_string(i) +
         " (t = " + FindingNumber(run.encoders[i].t_s) + " s): the " +
         (wheel == 0 ? "left" : "right") + " wheel steps " +
         FindingNumber(step_ticks) + " counts (" + FindingNumber(arc_m) +
         " m) in " + FindingNumber(dt_s) + " s, faster than " +
         FindingNumber(kMaxWheelSpeed_mps) + " m/s; " +
         StepCause(dataset.counter_bits, step_ticks, allowed_ticks);
}

// The fatal finding of the steps beyond kMaxWheelSpeed_mps of 'run' (the
// first, and their number), or "": each sample is allowed at least
// 'median_dt_s'.
std::string TooFastSteps(const Dataset& dataset,
                         const DatasetRun& run,
                         const double per_tick_m[2],
                         double median_dt_s) {
  const std::vector<EncoderSample>& log = run.encoders;
  std::string fatal;
  int num_fatal = 0;
  for (size_t i = 1; i < log.size(); ++i) {
    const double sample_dt_s = log[i].t_s - log[i - 1].t_s;
    const double dt_s = std::max(sample_dt_s, median_dt_s);
    const double steps[2] = {
        double(log[i].left_ticks) - double(log[i - 1].left_ticks),
        double(log[i].right_ticks) - double(log[i - 1].right_ticks)};
    for (int wheel = 0; wheel < 2; ++wheel) {
      const double arc_m = std::abs(steps[wheel]) * per_tick_m[wheel];
      const double allowed_ticks =
          kMaxWheelSpeed_mps * dt_s / per_tick_m[wheel] + kStepSlack_ticks;
      if (std::abs(steps[wheel]) > allowed_ticks && num_fatal++ == 0) {
        fatal = TooFastStep(dataset,
                            run,
                            i,
                            wheel,
                            steps[wheel],
                            arc_m,
                            sample_dt_s,
                            allowed_ticks);
      }
    }
  }
  if (num_fatal > 1) {
    fatal += " (" + std::to_string(num_fatal) + " such steps)";
  }
  return fatal;
}

// The speeds of the samples of 'log' (each allowed at least 'median_dt_s')
// into 'speeds_mps', of the moving ones into 'moving_mps' (both room for
// log.size() - 1), and whether a step is beyond the speed bound of the
// median period.
struct StepScan {
  size_t num_moving = 0;
  double max_mps = 0.0;
  bool beyond_median_bound = false;
};

StepScan ScanSteps(const std::vector<EncoderSample>& log,
                   const double per_tick_m[2],
                   double median_dt_s,
                   double* speeds_mps,
                   double* moving_mps) {
  // The bound at the median period; -infinity (no shortcut) for a wheel
  // scale for which it would not be a lower bound.
  const auto median_allowed = [median_dt_s](double per_tick_m) {
    return per_tick_m > 0.0 ? kMaxWheelSpeed_mps * median_dt_s / per_tick_m +
                                  kStepSlack_ticks
                            : -std::numeric_limits<double>::infinity();
  };
  const double median_allowed_left = median_allowed(per_tick_m[0]);
  const double median_allowed_right = median_allowed(per_tick_m[1]);
  const double left_m = per_tick_m[0];
  const double right_m = per_tick_m[1];
  const EncoderSample* const samples = log.data();
  const size_t num_samples = log.size();
  StepScan scan;
  size_t num_moving = 0;
  double max_mps = 0.0;
  bool beyond_median_bound = false;
  for (size_t i = 1; i < num_samples; ++i) {
    const EncoderSample& previous = samples[i - 1];
    const EncoderSample& current = samples[i];
    // Jittered timestamps: a sample is allowed at least the median period.
    const double dt_s = std::max(current.t_s - previous.t_s, median_dt_s);
    const double abs_left =
        std::abs(double(current.left_ticks) - double(previous.left_ticks));
    const double abs_right =
        std::abs(double(current.right_ticks) - double(previous.right_ticks));
    const double step_m =
        std::max(std::max(0.0, abs_left * left_m), abs_right * right_m);
    beyond_median_bound |= !(abs_left <= median_allowed_left) |
                           !(abs_right <= median_allowed_right);
    const double speed_mps = step_m / dt_s;
    speeds_mps[i - 1] = speed_mps;
    max_mps = std::max(max_mps, speed_mps);
    // Written always, kept when moving (index <= i - 1: within the storage).
    moving_mps[num_moving] = speed_mps;
    num_moving += step_m > 0.0 ? 1 : 0;
  }
  scan.num_moving = num_moving;
  scan.max_mps = max_mps;
  scan.beyond_median_bound = beyond_median_bound;
  return scan;
}

// The first sample of a log whose speed is far beyond the log's median
// moving speed (the warning of CheckEncoderSteps), or 0 with none:
// 'speeds_mps' of its 'num_steps' samples, the 'num_moving' of them that
// move at 'moving_mps' (reordered here), 'max_mps' the largest speed.
//
// The warning's bound kStepOverMedianFactor * median + slack_mps does not
// decrease with the median (each rounded operation is monotonic), so when
// the bound at v = max_mps / kStepOverMedianFactor already covers max_mps
// and the median is at least v (at most half the moving speeds below v, a
// count), no speed exceeds the bound: no median is needed. Otherwise the
// median is computed and every speed compared, as always.
size_t FirstOverMedian(const double* speeds_mps,
                       size_t num_steps,
                       double* moving_mps,
                       size_t num_moving,
                       double max_mps,
                       double slack_mps,
                       double* median_mps) {
  const double v_mps = max_mps / kStepOverMedianFactor;
  if (kStepOverMedianFactor * v_mps + slack_mps >= max_mps) {
    size_t below = 0;
    for (size_t i = 0; i < num_moving; ++i) below += moving_mps[i] < v_mps;
    if (below <= num_moving / 2) return 0;
  }
  *median_mps = MedianOf(moving_mps, num_moving);
  for (size_t i = 0; i < num_steps; ++i) {
    if (speeds_mps[i] > kStepOverMedianFactor * *median_mps + slack_mps) {
      return i + 1;
    }
  }
  return 0;
}

}  // namespace

// A step of a sample 'dt_s' long may be kMaxWheelSpeed_mps * dt_s /
// per_tick_m + kStepSlack_ticks counts. The sample's period is at least the
// median's, and that bound does not decrease with the period (each rounded
// operation is monotonic, per_tick_m > 0), so a step within the bound of
// the median period is within its own: each step is checked against the
// bound of its own period (TooFastSteps, the same operations as always)
// only when a step of the log is beyond that of the median period.
void CheckEncoderSteps(const Dataset& dataset,
                       const DatasetRun& run,
                       PlausibilityFindings* findings) {
  const std::vector<EncoderSample>& log = run.encoders;
  if (log.size() < 2) return;
  const RobotParams& robot = dataset.robot;
  const double per_tick_m[2] = {
      MetresPerTick(robot, robot.wheel_diameter_left_m),
      MetresPerTick(robot, robot.wheel_diameter_right_m)};
  const size_t num_steps = log.size() - 1;
  const EncoderSample* const samples = log.data();
  // Uninitialised: the periods (reordered by their median, then the moving
  // speeds), and the speeds of the samples.
  const std::unique_ptr<double[]> storage(new double[2 * num_steps]);
  double* const dts = storage.get();
  double* const speeds_mps = dts + num_steps;
  for (size_t i = 1; i <= num_steps; ++i) {
    const double dt_s = samples[i].t_s - samples[i - 1].t_s;
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
      findings->fatal.push_back(RunLabel(run) + ": sample " +
                                std::to_string(i) +
                                ": t_s does not increase; fix the log");
      return;
    }
    dts[i - 1] = dt_s;
  }
  const double median_dt_s = MedianOf(dts, num_steps);
  double* const moving_mps = dts;  // The periods are no longer needed.
  const StepScan scan =
      ScanSteps(log, per_tick_m, median_dt_s, speeds_mps, moving_mps);
  if (scan.beyond_median_bound) {
    // Each step against the bound of its own period.
    std::string fatal = TooFastSteps(dataset, run, per_tick_m, median_dt_s);
    if (!fatal.empty()) {
      findings->fatal.push_back(std::move(fatal));
      return;
    }
  }
  if (scan.num_moving == 0) return;
  const double slack_mps =
      kStepSlack_ticks * std::max(per_tick_m[0], per_tick_m[1]) / median_dt_s;
  double median_mps = 0.0;
  const size_t i = FirstOverMedian(speeds_mps,
                                   num_steps,
                                   moving_mps,
                                   scan.num_moving,
                                   scan.max_mps,
                                   slack_mps,
                                   &median_mps);
  if (i == 0) return;
  findings->warnings.push_back(
      RunLabel(run) + ": sample " + std::to_string(i) +
      " (t = " + FindingNumber(log[i].t_s) + " s): a wheel moves at " +
      FindingNumber(speeds_mps[i - 1]) + " m/s, " +
      FindingNumber(speeds_mps[i - 1] / median_mps) + " x the log's median " +
      FindingNumber(median_mps) +
      " m/s: a small counter wrap (set robot.counter_bits) or a "
      "dropped row, unless the robot really sped up");
}

}  // namespace odocal::internal
