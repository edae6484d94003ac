#include "odocal/refine/covariance.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "Eigen/Dense"
#include "ceres/ceres.h"

namespace odocal::internal {
namespace {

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

// The tangent-space covariance at the problem's current point, unscaled;
// false when Ceres finds the Jacobian rank deficient or cannot evaluate it.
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
  Eigen::Matrix<double, kNumErrorParams, kNumErrorParams, Eigen::RowMajor> c;
  const std::vector<std::pair<const double*, const double*>> blocks = {
      {params, params}};
  if (!ceres_covariance.Compute(blocks, state->problem->problem()) ||
      !ceres_covariance.GetCovarianceBlockInTangentSpace(
          params, params, c.data())) {
    return false;
  }
  // The tangent block is num_parameters x num_parameters, row-major.
  *covariance = Eigen::Map<
      const Eigen::
          Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      c.data(), num_parameters, num_parameters);
  // Ceres' SVD (V S^-2 V^T) is symmetric only up to rounding.
  const Eigen::MatrixXd symmetric =
      0.5 * (*covariance + covariance->transpose());
  *covariance = symmetric;
  // A zero Jacobian passes the ratio test (0/0) with an infinite inverse.
  return covariance->allFinite();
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
  out->covariance = out->sigma2 * covariance;
  out->e_b_std = std::sqrt(out->covariance(0, 0));
  out->e_d_std = std::sqrt(out->covariance(1, 1));
  if (num_parameters == 3) out->e_s_std = std::sqrt(out->covariance(2, 2));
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
  static constexpr const char* kNames[kNumErrorParams] = {"E_b", "E_d", "E_s"};
  const Eigen::MatrixXd& c = out->covariance;
  out->max_correlation = 0.0;
  out->weak_direction.clear();
  int worst_i = 0, worst_j = 0;
  for (int i = 0; i < num_parameters; ++i) {
    for (int j = i + 1; j < num_parameters; ++j) {
      const double scale = std::sqrt(c(i, i) * c(j, j));
      if (!(scale > 0.0)) continue;
      const double correlation = c(i, j) / scale;
      if (std::abs(correlation) > std::abs(out->max_correlation)) {
        out->max_correlation = correlation;
        worst_i = i;
        worst_j = j;
      }
    }
  }
  if (std::abs(out->max_correlation) > weak_correlation) {
    char buffer[200];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "%s and %s are correlated %.4f (|corr| > %.3g): the data "
                  "determine only a combination of the two",
                  kNames[worst_i],
                  kNames[worst_j],
                  out->max_correlation,
                  weak_correlation);
    out->weak_direction = buffer;
  }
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
