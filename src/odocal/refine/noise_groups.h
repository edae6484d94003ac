// Variance components of the refinement's noise groups (docs/refinement.md,
// "Noise groups"): with more than one group and an unknown std, the relative
// weights move the optimum, so the unknown stds are re-estimated from the
// residuals and the problem re-solved until they settle.
//
// Units & frames: stds in metres (position groups) and radians (yaw groups).
#ifndef ODOCAL_REFINE_NOISE_GROUPS_H_
#define ODOCAL_REFINE_NOISE_GROUPS_H_

#include <string>

#include "odocal/refine/problem.h"
#include "odocal/refine/terms.h"

namespace odocal::internal {

// Redundancy of each group: residuals minus their share of the parameters
// (0 for absent groups or without variance components).
struct NoiseGroupRedundancy {
  bool estimated = false;  // Variance components ran.
  double of_group[kNumNoiseGroups] = {0.0, 0.0, 0.0, 0.0};
};

// One pass: every present group whose std is unknown gets
//   sigma_g^2 = S_g / r_g,
// S_g the sum of its squared raw residuals at the problem's current point,
// r_g = m_g - tr(H_gg) its redundancy (H = A (A^T A)^-1 A^T the hat matrix of
// the whitened Jacobian A). Returns the largest relative change of an
// estimated std. Leaves the weights unchanged when A^T A is singular, the
// problem cannot be evaluated, or a group has no redundancy (all reported
// later by the diagnostics).
double ReestimateNoiseGroups(const Terms& terms,
                             RefinementProblem* problem,
                             Weights* weights,
                             double* redundancy);

// Solves from state->given and, when variance components apply, re-estimates
// and re-solves until the stds settle; leaves state->problem at the final
// weights. False and 'reason' when the problem cannot be built.
bool SolveWithNoiseGroups(RefinementState* state,
                          Minimum* minimum,
                          NoiseGroupRedundancy* redundancy,
                          std::string* reason);

// Why an estimated group's noise is not determined ("" when it is).
std::string NoRedundancyReason(const Weights& weights,
                               const NoiseGroupRedundancy& redundancy);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_NOISE_GROUPS_H_
