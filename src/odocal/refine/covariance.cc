#include "odocal/refine/covariance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "Eigen/Dense"
#include "ceres/ceres.h"
#include "odocal/refine/residuals/marker_offset_residual.h"

namespace odocal::internal {
namespace {

// Trajectories with at least this many segments (and no end terms or
// robust loss) get the sandwich covariance: their one std for x and y is
// only an approximation of the slip (lateral error grows with the heading's
// random walk, longitudinal error does not), and enough segments estimate
// the spread of the score directly (docs/refinement.md, "Covariance").
constexpr int kMinSandwichSegments = 32;

// Reciprocal condition number of J^T J below which the problem is singular.
constexpr double kMinReciprocalCondition = 1e-12;
// Two minima closer than 0.01 std (Mahalanobis distance) are one.
constexpr double kSameMinimumMahalanobis2 = 1e-4;
// 95 % quantiles of chi-square with 1, 2 and 3 degrees of freedom.
constexpr double kChi2Quantile95[4] = {0.0, 3.841, 5.991, 7.815};

// "E_b = 1.25" when the answer sits on a bound of the box (within 1e-9 of
// the box width), else "".
std::string ActiveBound(const double* params,
                        const ParameterBox& box,
                        bool estimate_scale) {
  const struct {
    const char* name;
    double value, lo, hi;
  } ranges[] = {{"E_b", params[kWheelbaseRatio], box.e_b_min, box.e_b_max},
                {"E_d", params[kDiameterRatio], box.e_d_min, box.e_d_max},
                {"E_s", params[kScale], box.e_s_min, box.e_s_max}};
  for (int i = 0; i < (estimate_scale ? 3 : 2); ++i) {
    const auto& r = ranges[i];
    const double tolerance = 1e-9 * (r.hi - r.lo);
    if (r.value <= r.lo + tolerance || r.value >= r.hi - tolerance) {
      char buffer[64];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "%s = %.6g",
                    r.name,
                    r.value <= r.lo + tolerance ? r.lo : r.hi);
      return buffer;
    }
  }
  return "";
}

// The tangent-space covariance at the problem's current point, unscaled, of
// the error parameters and, when the problem has it, the marker offset (in
// that order); false when Ceres finds the Jacobian rank deficient or cannot
// evaluate it.
bool CeresCovariance(RefinementState* state,
                     int num_parameters,
                     Eigen::MatrixXd* covariance) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  // Singular values with sigma_i / sigma_max < sqrt(this) fail Compute():
  // J^T J has a reciprocal condition number below kMinReciprocalCondition.
  options.min_reciprocal_condition_number = kMinReciprocalCondition;
  options.null_space_rank = 0;
  // Ceres 2.1's DENSE_SVD covariance ignores a failed Evaluate and
  // decomposes an empty Jacobian (SIGSEGV): check that it evaluates first.
  Eigen::MatrixXd jacobian;
  if (!state->problem->EvaluateJacobian(&jacobian)) return false;
  ceres::Covariance ceres_covariance(options);
  const double* params = state->problem->params();
  const double* offset = state->problem->marker_offset();
  const bool with_offset = state->problem->has_marker_offset();
  std::vector<std::pair<const double*, const double*>> blocks = {
      {params, params}};
  if (with_offset) {
    blocks.push_back({params, offset});
    blocks.push_back({offset, offset});
  }
  if (!ceres_covariance.Compute(blocks, state->problem->problem())) {
    return false;
  }
  const int p = num_parameters;
  const int q = with_offset ? kNumMarkerOffsetParams : 0;
  using RowMajor =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  // Tangent blocks: p x p, p x q, q x q, row-major.
  RowMajor ee(p, p), eo(p, std::max(q, 1)), oo(std::max(q, 1), std::max(q, 1));
  if (!ceres_covariance.GetCovarianceBlockInTangentSpace(
          params, params, ee.data())) {
    return false;
  }
  if (with_offset && (!ceres_covariance.GetCovarianceBlockInTangentSpace(
                          params, offset, eo.data()) ||
                      !ceres_covariance.GetCovarianceBlockInTangentSpace(
                          offset, offset, oo.data()))) {
    return false;
  }
  covariance->resize(p + q, p + q);
  covariance->topLeftCorner(p, p) = ee;
  if (with_offset) {
    covariance->topRightCorner(p, q) = eo;
    covariance->bottomLeftCorner(q, p) = eo.transpose();
    covariance->bottomRightCorner(q, q) = oo;
  }
  // Ceres' SVD (V S^-2 V^T) is symmetric only up to rounding.
  const Eigen::MatrixXd symmetric =
      0.5 * (*covariance + covariance->transpose());
  *covariance = symmetric;
  // A zero Jacobian passes the ratio test (0/0) with an infinite inverse.
  return covariance->allFinite();
}

// The covariance of every estimated parameter: 'covariance', then the
// marker offset when estimated.
Eigen::MatrixXd JointCovariance(const RefinementResult& out) {
  if (out.sensor_mount_covariance.size() == 0) return out.covariance;
  const int p = int(out.covariance.rows());
  const int q = kNumMarkerOffsetParams;
  Eigen::MatrixXd joint(p + q, p + q);
  joint.topLeftCorner(p, p) = out.covariance;
  joint.topRightCorner(p, q) = out.sensor_mount_cross_covariance;
  joint.bottomLeftCorner(q, p) = out.sensor_mount_cross_covariance.transpose();
  joint.bottomRightCorner(q, q) = out.sensor_mount_covariance;
  return joint;
}

// The names of JointCovariance's rows.
const char* ParameterName(int num_parameters, int i) {
  static constexpr const char* kErrorNames[kNumErrorParams] = {
      "E_b", "E_d", "E_s"};
  static constexpr const char* kOffsetNames[kNumMarkerOffsetParams] = {
      "marker x_m", "marker y_m", "marker yaw_rad"};
  return i < num_parameters ? kErrorNames[i] : kOffsetNames[i - num_parameters];
}

// The most correlated pair (i < j) of 'c' with j >= min_j.
struct Correlation {
  double value = 0.0;
  int i = 0;
  int j = 0;
};

Correlation LargestCorrelation(const Eigen::MatrixXd& c, int min_j) {
  Correlation worst;
  for (int j = std::max(1, min_j); j < c.rows(); ++j) {
    for (int i = 0; i < j; ++i) {
      const double scale = std::sqrt(c(i, i) * c(j, j));
      if (!(scale > 0.0)) continue;
      const double correlation = c(i, j) / scale;
      if (std::abs(correlation) > std::abs(worst.value)) {
        worst = {correlation, i, j};
      }
    }
  }
  return worst;
}

std::string CorrelationText(const Correlation& worst,
                            int num_parameters,
                            double weak_correlation) {
  char buffer[200];
  std::snprintf(buffer,
                sizeof(buffer),
                "%s and %s are correlated %.4f (|corr| > %.3g): the data "
                "determine only a combination of the two",
                ParameterName(num_parameters, worst.i),
                ParameterName(num_parameters, worst.j),
                worst.value,
                weak_correlation);
  return buffer;
}

// A 2-sigma interval wider than the whole plausible box: the data do not
// determine the parameter ("" when all are determined).
std::string UndeterminedParameter(const RefinementResult& out,
                                  const ParameterBox& box,
                                  int num_parameters) {
  const struct {
    const char* name;
    double std, width;
  } spreads[] = {{"E_b", out.e_b_std, box.e_b_max - box.e_b_min},
                 {"E_d", out.e_d_std, box.e_d_max - box.e_d_min},
                 {"E_s", out.e_s_std, box.e_s_max - box.e_s_min}};
  for (int i = 0; i < num_parameters; ++i) {
    if (4.0 * spreads[i].std > spreads[i].width) {
      char buffer[200];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "%s is not determined: its std %.3g is more than a "
                    "quarter of the parameter box (%.3g wide)",
                    spreads[i].name,
                    spreads[i].std,
                    spreads[i].width);
      return buffer;
    }
  }
  return "";
}

double Mahalanobis2(const Minimum& a,
                    const Minimum& b,
                    const Eigen::MatrixXd& covariance) {
  Eigen::VectorXd d(covariance.rows());
  for (int i = 0; i < d.size(); ++i) d(i) = a.params[i] - b.params[i];
  return d.dot(covariance.ldlt().solve(d));
}

// The sandwich covariance C B C n / (n - k) of the segments' fit: C =
// (J^T J)^-1 the unscaled 'bread' (whitened J, tangent space), B the
// covariance of the score sum_s g_s, g_s = J_s^T r_s over the three rows of
// segment s (whitened), estimated with the lag-one terms of segments that
// share a ground-truth sample (their measurement noise enters both, with
// opposite signs):
//   B = sum_s g_s g_s^T + sum_{s continues s-1} (g_s g_{s-1}^T + g_{s-1} g_s^T)
// n segments, k parameters. False when the residuals or the Jacobian cannot
// be evaluated, or B is not positive definite.
bool SandwichCovariance(RefinementState* state,
                        const Eigen::MatrixXd& bread,
                        Eigen::MatrixXd* covariance) {
  Eigen::MatrixXd jacobian;
  std::vector<double> raw;
  if (!state->problem->EvaluateJacobian(&jacobian) ||
      !state->problem->EvaluateRawResiduals(&raw)) {
    return false;
  }
  const Terms& terms = state->terms;
  const Weights& weights = state->weights;
  const std::vector<int> groups = RowGroups(terms);
  const int k = int(bread.rows());
  const int n = int(terms.segments.size());
  if (jacobian.cols() != k || int(raw.size()) != 3 * n) return false;
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(k);
  for (int segment = 0; segment < n; ++segment) {
    Eigen::VectorXd score = Eigen::VectorXd::Zero(k);
    for (int row = 3 * segment; row < 3 * segment + 3; ++row) {
      score +=
          jacobian.row(row).transpose() * (raw[row] / weights.Std(groups[row]));
    }
    meat += score * score.transpose();
    if (terms.segments[segment].continues_previous) {
      meat += score * previous.transpose() + previous * score.transpose();
    }
    previous = score;
  }
  Eigen::LDLT<Eigen::MatrixXd> check(meat);
  if (check.info() != Eigen::Success || !check.isPositive()) return false;
  *covariance = double(n) / double(n - k) * bread * meat * bread;
  return covariance->allFinite();
}

}  // namespace

std::string UsabilityReason(const Minimum& best,
                            const ParameterBox& box,
                            bool estimate_scale,
                            bool noise_estimated,
                            int dof,
                            const std::string& no_redundancy) {
  if (best.termination != ceres::CONVERGENCE) {
    return "the solver did not converge: " + best.message;
  }
  if (const std::string bound = ActiveBound(best.params, box, estimate_scale);
      !bound.empty()) {
    return "the optimum lies on the bound " + bound +
           " of the parameter box: plausible parameters do not explain "
           "the data (widen the box with --e_b_min ... only if the robot "
           "really is that far off)";
  }
  if (noise_estimated && dof <= 0) {
    return "as many residuals as parameters: the noise cannot be estimated; "
           "give measurement.position_std_m";
  }
  return no_redundancy;
}

void EstimateCovariance(RefinementState* state,
                        int num_parameters,
                        RefinementResult* out) {
  Eigen::MatrixXd covariance;
  if (!CeresCovariance(state, num_parameters, &covariance)) {
    out->usable = false;
    out->reason =
        "singular problem: ceres::Covariance (DENSE_SVD) finds J^T J rank "
        "deficient (reciprocal condition number < 1e-12) or cannot evaluate "
        "the Jacobian at the answer";
    return;
  }
  const Terms& terms = state->terms;
  Eigen::MatrixXd sandwich;
  if (terms.end_terms.empty() &&
      int(terms.segments.size()) >= kMinSandwichSegments &&
      state->options.loss == LossType::kNone &&
      SandwichCovariance(state, covariance, &sandwich)) {
    covariance = 0.5 * (sandwich + sandwich.transpose());
    out->sandwich_covariance = true;
  } else {
    covariance *= out->sigma2;
  }
  const int p = num_parameters;
  out->covariance = covariance.topLeftCorner(p, p);
  out->e_b_std = std::sqrt(out->covariance(0, 0));
  out->e_d_std = std::sqrt(out->covariance(1, 1));
  if (num_parameters == 3) out->e_s_std = std::sqrt(out->covariance(2, 2));
  if (covariance.rows() > p) {
    const int q = kNumMarkerOffsetParams;
    out->sensor_mount_covariance = covariance.bottomRightCorner(q, q);
    out->sensor_mount_cross_covariance = covariance.topRightCorner(p, q);
    const Eigen::MatrixXd& c = out->sensor_mount_covariance;
    out->sensor_mount_std = {std::sqrt(c(kLeverArmX, kLeverArmX)),
                             std::sqrt(c(kLeverArmY, kLeverArmY)),
                             std::sqrt(c(kMarkerYaw, kMarkerYaw))};
  }
  if (!out->usable) return;
  const std::string undetermined =
      UndeterminedParameter(*out, state->options.box, num_parameters);
  if (!undetermined.empty()) {
    out->usable = false;
    out->reason = undetermined;
  }
}

void FindWeakDirection(int num_parameters,
                       double weak_correlation,
                       RefinementResult* out) {
  const Correlation worst = LargestCorrelation(JointCovariance(*out), 0);
  out->max_correlation = worst.value;
  out->weak_direction.clear();
  if (std::abs(worst.value) > weak_correlation) {
    out->weak_direction =
        CorrelationText(worst, num_parameters, weak_correlation);
  }
}

std::string MarkerOffsetNotSeparable(const RefinementResult& fit,
                                     int num_parameters,
                                     const SensorMountBox& box,
                                     double weak_correlation) {
  const std::string held = "; held at 0";
  if (!fit.usable) {
    return "the fit with the marker offset is not usable (" + fit.reason + ")" +
           held;
  }
  if (fit.sensor_mount_covariance.size() == 0) {
    return "the fit with the marker offset has no covariance" + held;
  }
  const struct {
    const char* name;
    double value, std, limit;
  } parts[] = {{"x_m",
                fit.sensor_mount.x_m,
                fit.sensor_mount_std.x_m,
                box.max_lever_arm_m},
               {"y_m",
                fit.sensor_mount.y_m,
                fit.sensor_mount_std.y_m,
                box.max_lever_arm_m},
               {"yaw_rad",
                fit.sensor_mount.yaw_rad,
                fit.sensor_mount_std.yaw_rad,
                box.max_yaw_rad}};
  char buffer[240];
  for (const auto& part : parts) {
    // The same rules as the error parameters: on a bound, or a 2-sigma
    // interval wider than the whole box (2 * limit wide).
    if (std::abs(part.value) >= part.limit * (1.0 - 1e-9)) {
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the marker offset %s = %.6g lies on the bound of "
                    "RefinementOptions::mount_box (+-%.3g)",
                    part.name,
                    part.value,
                    part.limit);
      return buffer + held;
    }
    if (4.0 * part.std > 2.0 * part.limit) {
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the marker offset %s is not determined: its std %.3g is "
                    "more than a quarter of its box (%.3g wide)",
                    part.name,
                    part.std,
                    2.0 * part.limit);
      return buffer + held;
    }
  }
  const Correlation worst =
      LargestCorrelation(JointCovariance(fit), num_parameters);
  if (std::abs(worst.value) > weak_correlation) {
    return "the marker offset is not separable: " +
           CorrelationText(worst, num_parameters, weak_correlation) + held;
  }
  return "";
}

double ChiSquareQuantile999(int dof) {
  if (dof == 1) return 10.827566;  // Tables (Abramowitz & Stegun 26.4).
  if (dof == 2) return -2.0 * std::log(1e-3);
  constexpr double kNormalQuantile999 = 3.090232;
  const double k = dof;
  const double a = 2.0 / (9.0 * k);
  const double cube = 1.0 - a + kNormalQuantile999 * std::sqrt(a);
  return k * cube * cube * cube;
}

void FindRunnerUp(const std::vector<Minimum>& distinct,
                  int num_parameters,
                  RefinementResult* out) {
  // The lowest other minimum that is distinct also in units of the
  // uncertainty (a flat valley can stop two solves a few 1e-6 apart).
  const Minimum& best = distinct.front();
  const Minimum* runner_up = nullptr;
  for (size_t k = 1; k < distinct.size() && runner_up == nullptr; ++k) {
    if (out->usable && Mahalanobis2(distinct[k], best, out->covariance) <
                           kSameMinimumMahalanobis2) {
      continue;
    }
    runner_up = &distinct[k];
  }
  if (runner_up == nullptr) return;
  const Minimum& second = *runner_up;
  out->has_runner_up = true;
  out->runner_up = {second.params[kWheelbaseRatio],
                    second.params[kDiameterRatio],
                    second.params[kScale],
                    second.cost};
  const double delta = second.cost - best.cost;
  const double chi2 =
      out->sigma2 > 0.0
          ? 2.0 * delta / out->sigma2
          : (delta > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  const bool outside_confidence =
      !out->usable || Mahalanobis2(second, best, out->covariance) >
                          kChi2Quantile95[num_parameters];
  out->ambiguous = chi2 < kChi2Quantile95[num_parameters] && outside_confidence;
}

}  // namespace odocal::internal
