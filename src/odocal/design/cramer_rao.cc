#include "odocal/design/cramer_rao.h"

#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Dense"
#include "ceres/jet.h"
#include "glog/logging.h"
#include "odocal/core/count_increments.h"
#include "odocal/design/input_checks.h"
#include "odocal/odometry.h"
#include "odocal/track_design.h"

namespace odocal {
namespace internal {

ErrorParams AvgParameterisation(const RobotParams& nominal,
                                const ErrorParams& truth,
                                DiameterModel model) {
  const RobotParams actual = ApplyErrors(nominal, truth, model);
  ErrorParams avg;
  avg.e_b = actual.wheelbase_m / nominal.wheelbase_m;
  avg.e_d = actual.wheel_diameter_right_m / actual.wheel_diameter_left_m;
  avg.e_s = actual.MeanDiameterM() / nominal.MeanDiameterM();
  return avg;
}

Eigen::Matrix2d EndPositionJacobian(
    const RobotParams& nominal,
    const ErrorParams& errors,
    const std::vector<CountIncrement>& increments) {
  // The Jet's derivative slots are the first two entries of the types.h
  // error-block layout: (E_b, E_d).
  static_assert(kWheelbaseRatio == 0 && kDiameterRatio == 1,
                "the Jacobian's columns follow the error-block layout");
  using Jet = ceres::Jet<double, 2>;
  const Jet e_b(errors.e_b, kWheelbaseRatio);
  const Jet e_d(errors.e_d, kDiameterRatio);
  const Jet e_s(errors.e_s);  // Held fixed: no derivative.
  const Pose2T<Jet> end_T_o_b = IntegrateIncrements(
      increments, WheelScalesFromErrors(nominal, e_b, e_d, e_s));
  Eigen::Matrix2d jacobian;
  jacobian.row(0) = end_T_o_b.x_m.v.transpose();
  jacobian.row(1) = end_T_o_b.y_m.v.transpose();
  return jacobian;
}

}  // namespace internal

namespace {

// Below this reciprocal condition number (smallest over largest eigenvalue)
// the information of (E_b, E_d) is treated as singular.
constexpr double kMinReciprocalCondition = 1e-12;

// J^T J at unit sigma over runs_per_direction runs in each direction, one
// rank-one update per row of J (x, then y; CW, then CCW).
bool UnitInformation(const RobotParams& nominal,
                     const ErrorParams& avg,
                     double side_m,
                     int runs_per_direction,
                     double speed_mps,
                     double dt_s,
                     Eigen::Matrix2d* information,
                     std::string* error) {
  information->setZero();
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    std::vector<EncoderSample> counts;
    if (!CommandedSquareCounts(
            nominal, side_m, direction, speed_mps, dt_s, &counts, error)) {
      return false;
    }
    const Eigen::Matrix2d jacobian = internal::EndPositionJacobian(
        nominal, avg, internal::IncrementsFromLog(counts));
    for (int row = 0; row < 2; ++row) {
      information->noalias() +=
          jacobian.row(row).transpose() * jacobian.row(row);
    }
  }
  *information *= double(runs_per_direction);
  return true;
}

bool IsWellConditioned(const Eigen::Matrix2d& information) {
  if (!information.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(
      information, Eigen::EigenvaluesOnly);
  const Eigen::Vector2d eigenvalues = solver.eigenvalues();  // Ascending.
  return solver.info() == Eigen::Success &&
         eigenvalues(0) > kMinReciprocalCondition * eigenvalues(1);
}

}  // namespace

bool ComputeCramerRaoBound(const RobotParams& nominal,
                           const ErrorParams& truth,
                           DiameterModel diameter_model,
                           double side_m,
                           int runs_per_direction,
                           double speed_mps,
                           double dt_s,
                           double endpoint_std_m,
                           CramerRaoBound* bound,
                           std::string* error) {
  CHECK(bound != nullptr);
  if (!internal::CheckSquareInputs(
          "crlb", nominal, truth, side_m, speed_mps, dt_s, error)) {
    return false;
  }
  if (runs_per_direction < 1) {
    return internal::Fail(error, "crlb: runs per direction must be >= 1");
  }
  if (!(endpoint_std_m >= 0.0) || !std::isfinite(endpoint_std_m)) {
    return internal::Fail(error, "crlb: the endpoint std must be >= 0");
  }
  Eigen::Matrix2d information;
  if (!UnitInformation(
          nominal,
          internal::AvgParameterisation(nominal, truth, diameter_model),
          side_m,
          runs_per_direction,
          speed_mps,
          dt_s,
          &information,
          error)) {
    return false;
  }
  if (!IsWellConditioned(information)) {
    return internal::Fail(error,
                          "crlb: the Fisher information of (E_b, E_d) is "
                          "singular for side " +
                              std::to_string(side_m) + " m");
  }
  CramerRaoBound out;
  if (endpoint_std_m > 0.0) {
    const double variance = endpoint_std_m * endpoint_std_m;
    out.fisher = information * (1.0 / variance);
    out.covariance = information.inverse() * variance;
    out.e_b_std = std::sqrt(out.covariance(0, 0));
    out.e_d_std = std::sqrt(out.covariance(1, 1));
  }
  *bound = out;
  return true;
}

}  // namespace odocal
