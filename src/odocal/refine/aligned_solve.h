// The ground-truth alignment steps of the solve cascade (docs/refinement.md,
// "Sensor mount and clock"): the sensor mount rule around one solve
// (SolveAligned), and the clock offset's refinement on the profile
// likelihood around it (RefineClockOffset).
//
// Units & frames: as refinement.h and ground_truth_alignment.h.
#ifndef ODOCAL_REFINE_ALIGNED_SOLVE_H_
#define ODOCAL_REFINE_ALIGNED_SOLVE_H_

#include <string>

#include "odocal/dataset.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// True when some run of 'dataset' has a ground-truth trajectory.
bool HasTrajectories(const Dataset& dataset);

// One solve with the ground truth's stamps shifted by 'clock_offset_s': the
// mount fixed by the dataset, or else (options.estimate_sensor_mount) its
// closed form refined in the NLS and kept where the data separate it; held
// at the identity where they do not and the closed form is within
// options.mount_box of it, else held at the closed form and not usable.
// Fills out->sensor_mount* (the mount S itself, its covariance composed
// from the correction's). False and 'error' for invalid input.
bool SolveAligned(const Dataset& dataset,
                  const RefinementOptions& options,
                  const ErrorParams& start,
                  double clock_offset_s,
                  RefinementResult* out,
                  std::string* error);

// The clock offset that maximises the profile likelihood of the segments
// (every other parameter and the noise re-estimated at each offset), within
// kClockBracket_s of 'coarse_s', and its std from the profile's curvature.
// 'out' is the solve at the answer (SolveAligned with 'options'); false and
// 'error' for invalid input.
bool RefineClockOffset(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       double coarse_s,
                       RefinementResult* out,
                       std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_ALIGNED_SOLVE_H_
