// The relative-motions estimator (Censi et al. 2013; docs/methods.md,
// "Relative motions"): RefineCalibration's path for datasets of kind
// ExperimentType::kRelativeMotions.
//
// From the closed-form start (relative_motions_closed_form.h) a Ceres fit of
// (E_b, E_d, E_s) and the sensor mount S = (x_m, y_m, yaw_rad) (a yaw-only
// sensor: E_b, E_d and the gyro's rate bias, E_s held at 1) to every
// interval's measured sensor motion (residuals/relative_motion_residual.h),
// whitened by a position and a yaw noise group. Gross outliers are trimmed
// (each round drops, in each group, the intervals whose normalised error is
// beyond its 99.9 % chi-square quantile, at most the worst 1 % of each, up
// to five rounds); the noise is re-estimated on the inliers. A parameter
// the data do not observe (its std, under a prior of one box width, above a
// quarter of the box) is held, in a fixed order, and reported null with the
// reason. The covariance is the inverse information of the inliers in the
// inlier noise.
//
// Units & frames: metres, radians, seconds; wheel rotations in radians
// (Dataset::robot.counts_per_rev = 2 pi); S = T_b_s in the base frame, its
// yaw unbounded in the fit and reported in [-pi, pi).
#ifndef ODOCAL_REFINE_RELATIVE_MOTIONS_H_
#define ODOCAL_REFINE_RELATIVE_MOTIONS_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/refinement.h"

namespace odocal::internal {

// Fewer intervals than this (that move a wheel) are too few to estimate
// six parameters and two noise stds with outliers among them.
constexpr int kMinMotionIntervals = 20;
// A wheel rotation below this (rad) over an interval is at rest.
constexpr double kRestRotation_rad = 1e-3;
// The observability rule (docs/methods.md): a parameter whose std, under a
// prior of one box width, exceeds this fraction of its box is not observed.
constexpr double kUnobservedStdPerBox = 0.25;
// The box of a gyro's rate bias for that rule (rad/s): +-0.05 rad/s is
// beyond the bias of any MEMS gyro a robot carries.
constexpr double kGyroBiasBox_rad_s = 0.1;

// Fills 'result' for a kRelativeMotions dataset. 'start' is the fallback
// start where the closed form is not available. Returns false with 'error'
// only for invalid input (not a relative-motions dataset, a non-finite
// row); data that cannot answer give usable = false with the reason.
bool RefineRelativeMotions(const Dataset& dataset,
                           const RefinementOptions& options,
                           const ErrorParams& start,
                           RefinementResult* result,
                           std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RELATIVE_MOTIONS_H_
