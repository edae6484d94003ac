// The state of one relative-motions fit (relative_motions.h): the
// parameters, which are held, the inliers, the noise groups, the Ceres
// solve, the trimming, the observability rule and the covariance.
//
// Units & frames: as relative_motions.h.
#ifndef ODOCAL_REFINE_RELATIVE_MOTIONS_FIT_H_
#define ODOCAL_REFINE_RELATIVE_MOTIONS_FIT_H_

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "ceres/ceres.h"
#include "odocal/dataset.h"
#include "odocal/refine/residuals/relative_motion_residual.h"
#include "odocal/refinement.h"

namespace odocal::internal {

// The fit's parameter vector: [E_b, E_d, E_s] (the residuals' first block)
// and the mount [x_m, y_m, yaw_rad] or, for a yaw-only sensor, the gyro
// bias (rad/s) alone (the second block).
enum FitParam {
  kFitEb = 0,
  kFitEd,
  kFitEs,
  kFitMountX,
  kFitMountY,
  kFitMountYaw,
  kNumFitParams,
  kFitBias = kFitMountX,
};

// Trimming (docs/methods.md): at most this many rounds, each dropping in each
// noise group the intervals beyond the group's 99.9 % chi-square quantile
// (2 dof for a position, 1 for a yaw), at most kTrimFraction of them.
constexpr int kTrimRounds = 5;
constexpr double kTrimFraction = 0.01;
constexpr double kTrimChiSquarePosition = 13.8155;  // -2 ln(0.001).
constexpr double kTrimChiSquareYaw = 10.8276;

// Why each held parameter is held ("" when estimated).
struct FitReasons {
  std::string e_b, e_d, e_s, mount, bias;
};

// Whether a (free parameters') information matrix is invertible: its
// equilibrated reciprocal condition number is above 1e-12.
bool InformationInvertible(const Eigen::MatrixXd& information);

class MotionFit {
 public:
  MotionFit(const RobotParams& robot, bool yaw_only);

  std::vector<const RelativeMotion*> motions;  // Every interval.
  std::array<double, kNumFitParams> params{};
  std::array<bool, kNumFitParams> held{};

  // Once 'motions' is filled.
  void BuildCostFunctions();
  // Sum of the unweighted squared position residuals of every interval.
  double PositionCost() const;
  // 0.5 sum of the whitened squared residuals of the inliers.
  double Cost() const;
  // The noise groups' stds from the inliers' residuals: robust (the
  // median, for trimming) or their RMS with the degrees of freedom.
  void SetRobustNoise();
  void SetInlierNoise();
  // One trimming round; returns the intervals dropped.
  int Trim();
  // The Ceres fit of the free parameters on the inliers.
  bool Solve(const RefinementOptions& options, std::string* error);
  // One Gauss-Newton step of the free parameters on the inliers, E clamped
  // into the box: what a trimming round needs from the last fit (its
  // residuals to a small fraction of the noise), at one pass.
  void GaussNewtonStep(const ParameterBox& box);
  // The observability rule (relative_motions.h); returns true when it held
  // a parameter that was free.
  bool HoldUnobserved(const RefinementOptions& options, FitReasons* reasons);
  // The result's fields from the fit (covariance included).
  void FillResult(const FitReasons& reasons, RefinementResult* out);
  bool CovarianceOk() const { return covariance_ok_; }

 private:
  int NumParams() const { return yaw_only_ ? 4 : kNumFitParams; }
  int NumRows() const { return yaw_only_ ? 1 : 3; }
  int NumFree() const;
  // Whitened residuals (and, when 'jacobian' is not null, their Jacobian,
  // NumRows() x NumParams(), row-major) of interval i.
  void Evaluate(size_t i, double* residual, double* jacobian) const;
  // Unwhitened residuals of interval i.
  void Unwhitened(size_t i, double* residual) const;
  Eigen::MatrixXd Information() const;
  // The mount (or the gyro bias) of the result, from the covariance 'cov'
  // of all parameters (zero rows for the held ones).
  void FillMount(const FitReasons& reasons,
                 const Eigen::MatrixXd& cov,
                 RefinementResult* out) const;
  // J^T J and J^T r of the inliers (whitened), all parameters.
  void NormalEquations(Eigen::MatrixXd* information,
                       Eigen::VectorXd* gradient) const;

  RobotParams robot_;
  bool yaw_only_;
  MotionWeights weights_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::vector<char> inlier_;
  ceres::TerminationType termination_ = ceres::FAILURE;
  std::string message_;
  int iterations_ = 0;
  bool covariance_ok_ = false;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RELATIVE_MOTIONS_FIT_H_
