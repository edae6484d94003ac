// Transitional alias: the end pose of a run is the segment from its start to
// its end (segment_pose_residual.h). Kept only so that
// src/odocal/design/track_design.cc (not part of refine) builds until it
// includes segment_pose_residual.h and says SegmentPoseResidual; then delete.
//
// Units & frames: as SegmentPoseResidual (metres, radians, run frame).
#ifndef ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_

#include "odocal/refine/residuals/segment_pose_residual.h"

namespace odocal::internal {

using EndPoseResidual = SegmentPoseResidual;

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_
