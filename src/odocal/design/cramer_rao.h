// The pieces of the Cramer-Rao bound of (E_b, E_d) (ComputeCramerRaoBound in
// odocal/track_design.h): the truth in the avg parameterisation and the
// Jacobian of a run's predicted final position.
//
// Units & frames: positions in metres in the run frame (x forward, y left);
// E_b, E_d, E_s dimensionless (types.h).
#ifndef ODOCAL_DESIGN_CRAMER_RAO_H_
#define ODOCAL_DESIGN_CRAMER_RAO_H_

#include <vector>

#include "Eigen/Core"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// The actual robot ApplyErrors(nominal, truth, model) expressed in the avg
// parameterisation of WheelScalesFromErrors:
//   E_b = b / b_n,  E_d = D_R / D_L,  E_s = D_a / D_a,n.
ErrorParams AvgParameterisation(const RobotParams& nominal,
                                const ErrorParams& truth,
                                DiameterModel model);

// J = d(x_m, y_m) / d(E_b, E_d) of the final position of 'increments'
// integrated from the run origin with WheelScalesFromErrors(nominal, E_b,
// E_d, E_s), at 'errors', with E_s held at errors.e_s: forward-mode autodiff
// (ceres::Jet<double, 2>) through IntegrateIncrements. Rows (x, y), columns
// (E_b, E_d).
Eigen::Matrix2d EndPositionJacobian(
    const RobotParams& nominal,
    const ErrorParams& errors,
    const std::vector<CountIncrement>& increments);

}  // namespace odocal::internal

#endif  // ODOCAL_DESIGN_CRAMER_RAO_H_
