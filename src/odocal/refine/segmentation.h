// Where a ground-truth trajectory is cut into segments (docs/refinement.md,
// "Segmentation"): by default one segment per run, from the first sample to
// the last (rest to rest); with a finite SegmentationOptions limit, a
// segment ends at the low-speed sample nearest to where the limit is
// reached, and a tail shorter than half the limit is joined to the segment
// before it.
//
// Units & frames: metres, radians, seconds; poses in the run frame.
#ifndef ODOCAL_REFINE_SEGMENTATION_H_
#define ODOCAL_REFINE_SEGMENTATION_H_

#include <cstddef>
#include <utility>
#include <vector>

#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// Ground-truth speed below which a sample counts as at rest.
constexpr double kRestSpeed_m_per_s = 0.01;
// Half width of the time window the speed is measured over (motion-capture
// noise of ~0.5 mm would give 0.05 m/s between 100 Hz samples).
constexpr double kSpeedHalfWindow_s = 0.1;

// Ground-truth speed at every sample: distance between the samples about
// kSpeedHalfWindow_s before and after, over their time difference.
std::vector<double> GroundTruthSpeeds(
    const std::vector<TrajectorySample>& ground_truth);

// [first, last] sample indices of each segment, consecutive and covering the
// trajectory (none for fewer than 2 samples).
std::vector<std::pair<size_t, size_t>> SegmentBounds(
    const std::vector<TrajectorySample>& ground_truth,
    const SegmentationOptions& segmentation);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_SEGMENTATION_H_
