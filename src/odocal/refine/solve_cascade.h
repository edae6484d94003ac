// The solve cascade of RefineCalibration below the ground-truth alignment
// (docs/refinement.md): one problem solved with its noise groups, its
// starts and its diagnostics (SolveTerms), inside the E_s rule
// (SolveWithScaleRule).
//
// Units & frames: as refinement.h.
#ifndef ODOCAL_REFINE_SOLVE_CASCADE_H_
#define ODOCAL_REFINE_SOLVE_CASCADE_H_

#include "odocal/dataset.h"
#include "odocal/refine/problem.h"
#include "odocal/refine/terms.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// Solves 'terms' with what 'mode' frees (E_s, the mount correction) into
// 'out'; while the correction is estimated, out->sensor_mount and its stds
// hold it.
void SolveTerms(const Dataset& dataset,
                const RefinementOptions& options,
                const Terms& terms,
                const SolveMode& mode,
                const ErrorParams& start,
                RefinementResult* out);

// The E_s rule (docs/refinement.md): E_s estimated where 'terms' has
// segments, options.scale allows it and the data separate it, else held at
// 1. The mount correction is estimated by the mount rule's decision
// 'estimate_sensor_mount', in options.mount_box. The rule's decision is
// out->estimated_scale, with out->e_s_observable and out->e_s_reason.
void SolveWithScaleRule(const Dataset& dataset,
                        const RefinementOptions& options,
                        const ErrorParams& start,
                        const Terms& terms,
                        bool estimate_sensor_mount,
                        RefinementResult* out);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SOLVE_CASCADE_H_
