// The solve cascade of RefineCalibration below the ground-truth alignment
// (docs/refinement.md): one problem solved with its noise groups, its
// starts and its diagnostics (SolveTerms), inside the E_s rule
// (SolveWithScaleRule).
//
// Units & frames: as refinement.h.
#ifndef ODOCAL_REFINE_SOLVE_CASCADE_H_
#define ODOCAL_REFINE_SOLVE_CASCADE_H_

#include "odocal/dataset.h"
#include "odocal/refine/terms.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// Solves 'terms' (E_s free or held by terms.estimate_scale, the mount
// correction by terms.estimate_sensor_mount) into 'out'; while the
// correction is estimated, out->sensor_mount and its stds hold it.
void SolveTerms(const Dataset& dataset,
                const RefinementOptions& options,
                const Terms& terms,
                const ErrorParams& start,
                RefinementResult* out);

// E_s by options.scale (docs/refinement.md): estimated, or held at 1 when
// the data do not separate it; 'terms' holds the final choice.
void SolveWithScaleRule(const Dataset& dataset,
                        const RefinementOptions& options,
                        const ErrorParams& start,
                        Terms* terms,
                        RefinementResult* out);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SOLVE_CASCADE_H_
