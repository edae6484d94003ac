#include "odocal/refine/ground_truth_alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "Eigen/Dense"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/core/pose2.h"
#include "odocal/refine/residuals/marker_offset_residual.h"
#include "odocal/util/lagged_sums.h"

namespace odocal::internal {
namespace {

// A window of the closed-form mount ends once the truth travelled this far or
// turned this much: short enough that the nominal odometry's heading error
// (about the E_b error times the window's turn) stays small, long enough
// that the motion-capture noise does not dominate the direction.
constexpr double kMountWindow_m = 0.2;
constexpr double kMountWindow_rad = 0.2;
// The yaw needs this much squared translation over all windows (m^2).
constexpr double kMinMountTranslation_m2 = 0.01;
// The lever arm needs this much information from rotation (Schur complement
// of the lever-arm block, dimensionless: sum of |I - R(yaw)|^2 / 2 ~ sum of
// yaw^2 over the windows): four windows turning 0.2 rad each.
constexpr double kMinLeverArmInformation = 0.16;

// The clock grid, the half window of its yaw rates (a central difference
// over +-0.1 s: motion-capture yaw noise over one 20 ms step would swamp
// the rate), and the least normalised correlation that shows a peak.
constexpr double kClockGrid_s = 0.02;
constexpr int kRateHalfWindow = 5;
constexpr double kMinClockCorrelation = 0.5;

// The nominal odometry pose of 'log' at each of the increasing times 'at_s'
// (the run frame; before the first sample: the origin, past the last: the
// last pose), the counts interpolated linearly inside a sample. One pass.
std::vector<Pose2> NominalPosesAt(const std::vector<EncoderSample>& log,
                                  const WheelScales<double>& scales,
                                  const std::vector<double>& at_s) {
  std::vector<Pose2> poses;
  poses.reserve(at_s.size());
  ArcState<double> state = MakeArcState(Pose2T<double>());
  size_t i = 0;  // state is the pose at log[i].
  for (double t_s : at_s) {
    while (i + 1 < log.size() && log[i + 1].t_s <= t_s) {
      StepArcState(scales.left_m_per_count *
                       double(log[i + 1].left_ticks - log[i].left_ticks),
                   scales.right_m_per_count *
                       double(log[i + 1].right_ticks - log[i].right_ticks),
                   scales.wheelbase_m,
                   &state);
      ++i;
    }
    ArcState<double> at = state;
    if (i + 1 < log.size() && t_s > log[i].t_s) {
      const double f = (t_s - log[i].t_s) / (log[i + 1].t_s - log[i].t_s);
      StepArcState(f * scales.left_m_per_count *
                       double(log[i + 1].left_ticks - log[i].left_ticks),
                   f * scales.right_m_per_count *
                       double(log[i + 1].right_ticks - log[i].right_ticks),
                   scales.wheelbase_m,
                   &at);
    }
    poses.push_back({at.pose.x_m, at.pose.y_m, at.pose.yaw_rad});
  }
  return poses;
}

// Calls visit(first, last) for consecutive windows of 'gt' that each end
// once the truth travelled kMountWindow_m or turned kMountWindow_rad.
template <typename Visit>
void ForEachWindow(const std::vector<TrajectorySample>& gt, Visit visit) {
  size_t first = 0;
  double travelled_m = 0.0, turned_rad = 0.0;
  for (size_t i = 1; i < gt.size(); ++i) {
    travelled_m += std::hypot(gt[i].T_w_b.x_m - gt[i - 1].T_w_b.x_m,
                              gt[i].T_w_b.y_m - gt[i - 1].T_w_b.y_m);
    turned_rad +=
        std::abs(NormalizeAngle(gt[i].T_w_b.yaw_rad - gt[i - 1].T_w_b.yaw_rad));
    if (travelled_m < kMountWindow_m && turned_rad < kMountWindow_rad) {
      continue;
    }
    visit(first, i);
    first = i;
    travelled_m = turned_rad = 0.0;
  }
}

bool UsableRun(const Dataset& dataset, const DatasetRun& run) {
  return dataset.type == ExperimentType::kTrajectories &&
         run.ground_truth.size() >= 2 && run.encoders.size() >= 2;
}

// T_a_b0^-1 * T_a_b1 as ComposePoses(InversePose(T_a_b0), T_a_b1), as the
// closed-form starts have always computed it: the inverse first, each yaw
// normalised. (RelativePose, core/pose2.h, takes the difference of the
// translations first and rounds differently.)
Pose2 Between(const Pose2& T_a_b0, const Pose2& T_a_b1) {
  return ComposePoses(InversePose(T_a_b0), T_a_b1);
}

// Samples of the unwrapped heading of a run's truth or of its nominal
// odometry on the grid t = k * kClockGrid_s, as yaw rates.
GridSeries GridRates(const std::vector<double>& times_s,
                     const std::vector<double>& yaws_rad) {
  GridSeries out;
  if (times_s.size() < 2) return out;
  out.first_k = long(std::ceil(times_s.front() / kClockGrid_s));
  const long last_k = long(std::floor(times_s.back() / kClockGrid_s));
  std::vector<double> yaw;
  size_t i = 0;
  for (long k = out.first_k; k <= last_k; ++k) {
    const double t_s = k * kClockGrid_s;
    while (i + 2 < times_s.size() && times_s[i + 1] <= t_s) ++i;
    const double span_s = times_s[i + 1] - times_s[i];
    const double f = span_s > 0.0 ? (t_s - times_s[i]) / span_s : 0.0;
    yaw.push_back(yaws_rad[i] + f * (yaws_rad[i + 1] - yaws_rad[i]));
  }
  const size_t w = kRateHalfWindow;
  out.first_k += long(w);
  for (size_t k = w; k + w < yaw.size(); ++k) {
    out.values.push_back((yaw[k + w] - yaw[k - w]) / (2.0 * w * kClockGrid_s));
  }
  // Centred: a constant turn rate (a circle) shows no shift.
  double mean = 0.0;
  for (double r : out.values) mean += r;
  if (!out.values.empty()) mean /= double(out.values.size());
  for (double& r : out.values) r -= mean;
  return out;
}

}  // namespace

Pose2 ComposePoses(const Pose2& T_a_b, const Pose2& T_b_c) {
  return ToPose2(NormalizeYaw(Compose(ToPose2T(T_a_b), ToPose2T(T_b_c))));
}

Pose2 InversePose(const Pose2& T_a_b) {
  return ToPose2(NormalizeYaw(Inverse(ToPose2T(T_a_b))));
}

Pose2 BaseMotionFromSensorMotion(const Pose2& T_b_s, const Pose2& T_s0_s1) {
  const double block[kNumMarkerOffsetParams] = {
      T_b_s.x_m, T_b_s.y_m, T_b_s.yaw_rad};
  return ToPose2(BaseMotionFromMarkerMotion(T_s0_s1, block));
}

bool ClosedFormMount(const Dataset& dataset,
                     double clock_offset_s,
                     MountStart* start,
                     std::string* reason) {
  const WheelScales<double> scales = WheelScalesOf<double>(dataset.robot);
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  start->num_windows = 0;
  for (const DatasetRun& run : dataset.runs) {
    if (!UsableRun(dataset, run)) continue;
    const auto& gt = run.ground_truth;
    std::vector<double> wheel_times_s;
    wheel_times_s.reserve(gt.size());
    for (const TrajectorySample& sample : gt) {
      wheel_times_s.push_back(sample.t_s - clock_offset_s);
    }
    const std::vector<Pose2> odometry =
        NominalPosesAt(run.encoders, scales, wheel_times_s);
    ForEachWindow(gt, [&](size_t first, size_t last) {
      // Outside the wheel log the odometry is extrapolated as a rest.
      if (wheel_times_s[first] < run.encoders.front().t_s ||
          wheel_times_s[last] > run.encoders.back().t_s) {
        return;
      }
      const Pose2 m = Between(gt[first].T_w_b, gt[last].T_w_b);
      const Pose2 o = Between(odometry[first], odometry[last]);
      const double c = std::cos(m.yaw_rad), s = std::sin(m.yaw_rad);
      Eigen::Matrix<double, 2, 4> a;
      a << m.x_m, -m.y_m, 1.0 - c, s, m.y_m, m.x_m, -s, 1.0 - c;
      normal += a.transpose() * a;
      rhs += a.transpose() * Eigen::Vector2d(o.x_m, o.y_m);
      ++start->num_windows;
    });
  }
  // normal(0, 0) = normal(1, 1) = the windows' summed squared translation.
  if (!(normal(0, 0) >= kMinMountTranslation_m2)) {
    char buffer[200];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "the ground truth moves too little to align its frame "
                  "with the wheels (%d windows, %.3g m^2 of translation)",
                  start->num_windows,
                  normal(0, 0));
    *reason = buffer;
    return false;
  }
  const Eigen::Matrix2d lever = normal.bottomRightCorner<2, 2>() -
                                normal.bottomLeftCorner<2, 2>() *
                                    normal.topLeftCorner<2, 2>().inverse() *
                                    normal.topRightCorner<2, 2>();
  const double lever_information =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(lever).eigenvalues()(0);
  start->lever_arm_observed = lever_information >= kMinLeverArmInformation;
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  if (start->lever_arm_observed) {
    u = normal.ldlt().solve(rhs);
  } else {
    u.head<2>() = normal.topLeftCorner<2, 2>().ldlt().solve(rhs.head<2>());
  }
  start->T_b_s = {u(2), u(3), std::atan2(u(1), u(0))};
  return true;
}

double SidewaysFraction(const Dataset& dataset,
                        const GroundTruthAlignment& alignment) {
  double sideways_m = 0.0, travel_m = 0.0;
  for (const DatasetRun& run : dataset.runs) {
    if (!UsableRun(dataset, run)) continue;
    const auto& gt = run.ground_truth;
    ForEachWindow(gt, [&](size_t first, size_t last) {
      const Pose2 base = BaseMotionFromSensorMotion(
          alignment.T_b_s, Between(gt[first].T_w_b, gt[last].T_w_b));
      const double half = 0.5 * base.yaw_rad;
      sideways_m +=
          std::abs(base.y_m * std::cos(half) - base.x_m * std::sin(half));
      travel_m += std::hypot(base.x_m, base.y_m);
    });
  }
  return travel_m > 0.0 ? sideways_m / travel_m : 0.0;
}

bool CoarseClockOffset(const Dataset& dataset,
                       double max_abs_s,
                       ClockStart* start,
                       std::string* reason) {
  const WheelScales<double> scales = WheelScalesOf<double>(dataset.robot);
  const long max_lag = long(std::floor(max_abs_s / kClockGrid_s));
  // Per lag: sum of products and of both squares over the overlaps.
  std::vector<double> products(2 * max_lag + 1, 0.0);
  std::vector<double> wheel_squares(products.size(), 0.0);
  std::vector<double> truth_squares(products.size(), 0.0);
  for (const DatasetRun& run : dataset.runs) {
    if (!UsableRun(dataset, run)) continue;
    std::vector<double> truth_t_s, truth_yaw_rad, wheel_t_s, wheel_yaw_rad;
    double unwrapped = run.ground_truth.front().T_w_b.yaw_rad;
    for (size_t i = 0; i < run.ground_truth.size(); ++i) {
      const TrajectorySample& sample = run.ground_truth[i];
      if (i > 0) {
        unwrapped += NormalizeAngle(sample.T_w_b.yaw_rad -
                                    run.ground_truth[i - 1].T_w_b.yaw_rad);
      }
      truth_t_s.push_back(sample.t_s);
      truth_yaw_rad.push_back(unwrapped);
    }
    for (const EncoderSample& sample : run.encoders) {
      wheel_t_s.push_back(sample.t_s);
    }
    for (const Pose2& pose : NominalPosesAt(run.encoders, scales, wheel_t_s)) {
      wheel_yaw_rad.push_back(pose.yaw_rad);
    }
    const GridSeries truth = GridRates(truth_t_s, truth_yaw_rad);
    const GridSeries wheel = GridRates(wheel_t_s, wheel_yaw_rad);
    // One offset for every run: the runs' overlaps pooled, each run's rates
    // centred over its own span (GridRates).
    const std::vector<PairSums> sums = LaggedPairSums(wheel, truth, max_lag);
    for (size_t i = 0; i < sums.size(); ++i) {
      products[i] += sums[i].ab;
      wheel_squares[i] += sums[i].aa;
      truth_squares[i] += sums[i].bb;
    }
  }
  std::vector<double> correlation(products.size(), 0.0);
  size_t best = 0;
  for (size_t i = 0; i < products.size(); ++i) {
    const double norm = std::sqrt(wheel_squares[i] * truth_squares[i]);
    correlation[i] = norm > 0.0 ? products[i] / norm : 0.0;
    if (correlation[i] > correlation[best]) best = i;
  }
  start->peak_correlation = correlation[best];
  if (!(correlation[best] >= kMinClockCorrelation)) {
    char buffer[200];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "the yaw rates of the wheels and the ground truth do not "
                  "correlate within +-%.3g s (peak %.3g < %.3g): the clock "
                  "offset is not observable",
                  max_abs_s,
                  correlation[best],
                  kMinClockCorrelation);
    *reason = buffer;
    return false;
  }
  double shift = 0.0;
  if (best > 0 && best + 1 < correlation.size()) {
    const double a = correlation[best - 1], b = correlation[best],
                 c = correlation[best + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature < 0.0) shift = 0.5 * (a - c) / curvature;
  }
  start->clock_offset_s = (double(long(best) - max_lag) + shift) * kClockGrid_s;
  return true;
}

}  // namespace odocal::internal
