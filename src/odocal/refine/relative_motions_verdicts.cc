// The observability rule and the result of a relative-motions fit
// (relative_motions_fit.h; docs/methods.md, "Relative motions").
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "Eigen/Dense"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/relative_motions.h"
#include "odocal/refine/relative_motions_fit.h"

namespace odocal::internal {
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

// The order in which unobserved parameters are held: the scale and the
// mount yaw first (turns alone see r / b and the lever arm in the sensor
// frame), then the lever arm (straights alone), then E_b and E_d.
constexpr int kHoldOrder[] = {
    kFitEs, kFitMountYaw, kFitMountX, kFitMountY, kFitEb, kFitEd};
constexpr int kHoldOrderYawOnly[] = {kFitEb, kFitEd, kFitBias};

const char* ParamName(int i, bool yaw_only) {
  switch (i) {
    case kFitEb:
      return "E_b";
    case kFitEd:
      return "E_d";
    case kFitEs:
      return "E_s";
    case kFitMountX:
      return yaw_only ? "gyro_bias_rad_s" : "the mount's x_m";
    case kFitMountY:
      return "the mount's y_m";
    default:
      return "the mount's yaw_rad";
  }
}

// The std (in box widths) of each free parameter under a prior of one box
// width on each: a parameter the data do not see keeps ~1, one they see
// shrinks to its std from the data.
Eigen::VectorXd StdPerBox(const Eigen::MatrixXd& information,
                          const Eigen::VectorXd& box_width,
                          const std::vector<int>& free) {
  const int n = int(free.size());
  Eigen::MatrixXd scaled(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      scaled(a, b) = information(free[a], free[b]) * box_width(free[a]) *
                     box_width(free[b]);
    }
  }
  scaled += Eigen::MatrixXd::Identity(n, n);
  return scaled.ldlt()
      .solve(Eigen::MatrixXd::Identity(n, n))
      .diagonal()
      .cwiseSqrt();
}

// The inverse information of the free parameters, zero rows for the held
// ones; false when it is singular.
bool FreeCovariance(const Eigen::MatrixXd& information,
                    const std::vector<int>& free,
                    Eigen::MatrixXd* cov) {
  const int n = int(free.size());
  *cov = Eigen::MatrixXd::Zero(information.rows(), information.cols());
  Eigen::MatrixXd free_information(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      free_information(a, b) = information(free[a], free[b]);
    }
  }
  if (!InformationInvertible(free_information)) return false;
  if (n == 0) return true;
  const Eigen::MatrixXd inv =
      free_information.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) (*cov)(free[a], free[b]) = inv(a, b);
  }
  return true;
}

}  // namespace

bool MotionFit::HoldUnobserved(const RefinementOptions& options,
                               FitReasons* reasons) {
  const ParameterBox& box = options.box;
  const int np = NumParams();
  Eigen::VectorXd width(np);
  width.head<3>() << box.e_b_max - box.e_b_min, box.e_d_max - box.e_d_min,
      box.e_s_max - box.e_s_min;
  if (yaw_only_) {
    width(kFitBias) = kGyroBiasBox_rad_s;
  } else {
    const double lever_m = 2.0 * options.mount_box.max_lever_arm_m;
    width.tail<3>() << lever_m, lever_m, 2.0 * M_PI;
  }
  const Eigen::MatrixXd information = Information();
  bool changed = false;
  for (;;) {
    std::vector<int> free;
    for (int i = 0; i < np; ++i) {
      if (!held[i]) free.push_back(i);
    }
    if (free.empty()) return changed;
    const Eigen::VectorXd std_per_box = StdPerBox(information, width, free);
    int hold = -1;
    double hold_std = 0.0;
    auto order = yaw_only_ ? std::vector<int>(std::begin(kHoldOrderYawOnly),
                                              std::end(kHoldOrderYawOnly))
                           : std::vector<int>(std::begin(kHoldOrder),
                                              std::end(kHoldOrder));
    for (int i : order) {
      const auto at = std::find(free.begin(), free.end(), i);
      if (at == free.end()) continue;
      const double s = std_per_box(at - free.begin());
      if (s > kUnobservedStdPerBox) {
        hold = i;
        hold_std = s;
        break;
      }
    }
    if (hold < 0) return changed;
    held[hold] = true;
    changed = true;
    const std::string why = std::string("not observed by these motions (") +
                            ParamName(hold, yaw_only_) + ": std " +
                            Number(hold_std) +
                            " of its box under a prior of one box, more than " +
                            Number(kUnobservedStdPerBox) + ")";
    if (hold <= kFitEs) {
      params[hold] = 1.0;
      std::string* reason = hold == kFitEb   ? &reasons->e_b
                            : hold == kFitEd ? &reasons->e_d
                                             : &reasons->e_s;
      *reason = why + "; held at 1";
      if (hold == kFitEs)
        *reason += " (E_b is then b / r relative to the nominal)";
    } else if (yaw_only_) {
      params[hold] = 0.0;
      reasons->bias = why;
    } else {
      if (hold != kFitMountYaw) params[hold] = 0.0;
      if (reasons->mount.empty()) reasons->mount = why;
    }
  }
}

void MotionFit::FillMount(const FitReasons& reasons,
                          const Eigen::MatrixXd& cov,
                          RefinementResult* out) const {
  auto stdev = [&](int i) { return std::sqrt(std::max(0.0, cov(i, i))); };
  if (yaw_only_) {
    out->gyro_bias_estimated = !held[kFitBias];
    out->gyro_bias_rad_s = params[kFitBias];
    out->gyro_bias_rad_s_std = stdev(kFitBias);
    out->sensor_mount_reason = reasons.mount;
    return;
  }
  const int ne = out->estimated_scale ? 3 : 2;
  if (!held[kFitMountX] && !held[kFitMountY] && !held[kFitMountYaw]) {
    out->sensor_mount_estimated = true;
    out->sensor_mount = {params[kFitMountX],
                         params[kFitMountY],
                         NormalizeAngle(params[kFitMountYaw])};
    out->sensor_mount_std = {
        stdev(kFitMountX), stdev(kFitMountY), stdev(kFitMountYaw)};
    out->sensor_mount_covariance = cov.bottomRightCorner(3, 3);
    out->sensor_mount_cross_covariance = cov.block(0, kFitMountX, ne, 3);
    return;
  }
  out->sensor_mount_reason = reasons.mount;
  if (held[kFitMountYaw] && !held[kFitMountX] && !held[kFitMountY]) {
    // Turns alone: the lever arm is seen in the sensor's own axes.
    const double c = std::cos(params[kFitMountYaw]);
    const double s = std::sin(params[kFitMountYaw]);
    const double x = params[kFitMountX], y = params[kFitMountY];
    out->sensor_mount_reason += "; the lever arm in the sensor's axes is (" +
                                Number(c * x + s * y) + ", " +
                                Number(-s * x + c * y) + ") m";
  } else if (!held[kFitMountYaw]) {
    out->sensor_mount_reason += "; the mount yaw is " +
                                Number(NormalizeAngle(params[kFitMountYaw])) +
                                " +- " + Number(stdev(kFitMountYaw)) + " rad";
  }
}

void MotionFit::FillResult(const FitReasons& reasons, RefinementResult* out) {
  std::vector<int> free;
  for (int i = 0; i < NumParams(); ++i) {
    if (!held[i]) free.push_back(i);
  }
  Eigen::MatrixXd cov;
  covariance_ok_ = FreeCovariance(Information(), free, &cov);
  auto stdev = [&](int i) { return std::sqrt(std::max(0.0, cov(i, i))); };
  out->e_b = params[kFitEb];
  out->e_d = params[kFitEd];
  out->e_s = params[kFitEs];
  out->e_b_std = stdev(kFitEb);
  out->e_d_std = stdev(kFitEd);
  out->e_s_std = stdev(kFitEs);
  out->e_b_observable = !held[kFitEb];
  out->e_b_reason = reasons.e_b;
  out->e_d_observable = !held[kFitEd];
  out->e_d_reason = reasons.e_d;
  out->estimated_scale = !held[kFitEs];
  out->e_s_observable = !held[kFitEs];
  out->e_s_reason = reasons.e_s;
  const int ne = out->estimated_scale ? 3 : 2;
  out->covariance = cov.topLeftCorner(ne, ne);
  out->corrected =
      ApplyErrors(robot_, {out->e_b, out->e_d, out->e_s}, DiameterModel::kAvg);
  FillMount(reasons, cov, out);
  out->max_correlation = 0.0;
  for (size_t a = 0; a < free.size(); ++a) {
    for (size_t b = a + 1; b < free.size(); ++b) {
      const double denom = stdev(free[a]) * stdev(free[b]);
      if (denom > 0.0) {
        out->max_correlation = std::max(
            out->max_correlation, std::abs(cov(free[a], free[b])) / denom);
      }
    }
  }
  int outliers = 0;
  for (char in : inlier_) outliers += in ? 0 : 1;
  out->num_outliers = outliers;
  out->noise_estimated = true;
  out->sigma2 = 1.0;
  out->segment_position_std_m = yaw_only_ ? 0.0 : 1.0 / weights_.position_per_m;
  out->segment_yaw_std_rad = 1.0 / weights_.yaw_per_rad;
  out->final_cost = Cost();
  out->num_residual_blocks = int(motions.size()) - outliers;
  out->num_residuals = out->num_residual_blocks * NumRows();
  out->num_starts = 1;
  out->iterations = iterations_;
  out->termination = termination_;
  out->message = message_;
}

}  // namespace odocal::internal
