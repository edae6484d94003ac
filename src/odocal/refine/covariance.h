// Diagnostics of the refinement's answer: whether it is usable (converged,
// inside the box, noise determined), its covariance and rank test from
// ceres::Covariance (DENSE_SVD), and whether a second minimum is as good.
//
// Units & frames: covariances of the dimensionless (E_b, E_d[, E_s]) in the
// tangent space of the parameter block, and of the marker offset (m, m, rad);
// costs in Ceres units (0.5 sum of squared whitened residuals).
#ifndef ODOCAL_REFINE_COVARIANCE_H_
#define ODOCAL_REFINE_COVARIANCE_H_

#include <string>
#include <vector>

#include "odocal/refine/problem.h"
#include "odocal/refinement.h"

namespace odocal::internal {

// Why 'best' is not usable before its covariance is looked at ("" if it
// is): not converged, on a bound of the box, or the noise not estimable
// ('no_redundancy', from NoRedundancyReason).
std::string UsabilityReason(const Minimum& best,
                            const ParameterBox& box,
                            bool estimate_scale,
                            bool noise_estimated,
                            int dof,
                            const std::string& no_redundancy);

// out->covariance (scaled by out->sigma2) and the stds at the problem's
// current point; with the problem's marker offset block also
// out->sensor_mount_covariance, _cross_covariance and _std (the same
// inverse information, so out->covariance is marginal over the offset). Clears
// out->usable with the reason when Ceres finds the Jacobian rank deficient
// (reciprocal condition number of J^T J below 1e-12), cannot evaluate it, or a
// parameter's 2-sigma interval is wider than the box.
void EstimateCovariance(RefinementState* state,
                        int num_parameters,
                        RefinementResult* out);

// out->max_correlation and out->weak_direction from out->covariance (and the
// marker offset's covariances when estimated): the most correlated pair of
// estimated parameters, named when its |correlation| exceeds
// 'weak_correlation'.
void FindWeakDirection(int num_parameters,
                       double weak_correlation,
                       RefinementResult* out);

// Why the marker offset of 'fit' (fitted with it) cannot be told apart from
// the other parameters ("" when it can): the fit is not usable or has no
// covariance, a component lies on the bound of 'box' or has a std above a
// quarter of its width, or a component's |correlation| with any other
// estimated parameter exceeds 'weak_correlation'. The text ends in "; held
// at 0".
std::string MarkerOffsetNotSeparable(const RefinementResult& fit,
                                     int num_parameters,
                                     const SensorMountBox& box,
                                     double weak_correlation);

// The 99.9 % quantile of chi-square with 'dof' >= 1 degrees of freedom:
// exact for 1 and 2, the Wilson-Hilferty cube approximation above (relative
// error below 1 % from 3 dof on, docs/refinement.md).
double ChiSquareQuantile999(int dof);

// out->runner_up and out->ambiguous from the distinct minima (lowest first).
void FindRunnerUp(const std::vector<Minimum>& distinct,
                  int num_parameters,
                  RefinementResult* out);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_COVARIANCE_H_
