// The terms of the refinement: what each residual block measures, built from
// a dataset (CONVENTIONS §6), and the noise groups that whiten them
// (docs/refinement.md, "Noise groups").
//
// Units & frames: metres, radians. End terms: the measured end pose T_o_b in
// the run frame. Segment terms: the measured T_b0_b1 of a ground-truth
// segment, in the frame of its start.
#ifndef ODOCAL_REFINE_TERMS_H_
#define ODOCAL_REFINE_TERMS_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/refine/ground_truth_alignment.h"
#include "odocal/refine/passes/logs.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal::internal {

// Initial whitening of trajectory segments before the variance components
// are estimated from the residuals.
constexpr double kInitialSegmentPositionStd_m = 0.01;
constexpr double kInitialSegmentYawStd_rad = 0.01;

struct EndTerm {
  int log = 0;  // Index into Terms::logs.
  Pose2 measured_T_o_b;
  bool use_yaw = false;
};

struct SegmentTerm {
  int log = 0;
  Pose2 measured_T_b0_b1;
  // Starts at the ground-truth sample where the previous segment ended (the
  // same run): the two share that sample's measurement noise.
  bool continues_previous = false;
};

// What the residuals measure. What a solve estimates from them is its
// SolveMode (problem.h), decided by the cascade (refinement.cc).
struct Terms {
  std::vector<IncrementsPtr> logs;  // Unique (compressed) count sequences.
  std::vector<EndTerm> end_terms;
  std::vector<SegmentTerm> segments;
  int num_cw = 0;
  int num_ccw = 0;
  double total_turn_rad = 0.0;    // Ground truth, over all segments.
  double total_distance_m = 0.0;  // Ground truth, over all segments.
};

// The end terms of the runs with a measured end and the segment terms of the
// trajectories with ground truth, the latter through 'alignment': a segment
// measures the base motion BaseMotionFromSensorMotion(alignment.T_b_s, the
// truth's motion), its counts taken between the truth's stamps minus
// alignment.clock_offset_s, inside the wheel log only. Returns false and
// fills 'error' (may be null) for invalid input: a run without counts, too
// short or unsorted logs, no usable run at all.
bool BuildTerms(const Dataset& dataset,
                const SegmentationOptions& segmentation,
                const GroundTruthAlignment& alignment,
                Terms* terms,
                std::string* error);

// Why the problem cannot determine its parameters, before solving ("" if it
// can).
std::string StructuralDeficiency(const Dataset& dataset, const Terms& terms);

// Residual rows: end terms x, y[, yaw], then segments x, y, yaw.
int NumResiduals(const Terms& terms);

// Noise groups: the residual components that share one standard deviation.
enum NoiseGroup {
  kEndPosition = 0,  // x, y of the measured end poses.
  kEndYaw,           // yaw of the measured end poses.
  kSegmentPosition,  // x, y of the trajectory segments.
  kSegmentYaw,       // yaw of the trajectory segments.
  kNumNoiseGroups
};

const char* NoiseGroupName(int group);

// The standard deviations that whiten each noise group.
struct Weights {
  double end_position_std_m = 1.0;
  double end_yaw_std_rad = 1.0;
  double segment_position_std_m = kInitialSegmentPositionStd_m;
  double segment_yaw_std_rad = kInitialSegmentYawStd_rad;
  // Per group: it has residuals / its std is given by the dataset.
  bool present[kNumNoiseGroups] = {false, false, false, false};
  bool known[kNumNoiseGroups] = {false, false, false, false};
  bool noise_known = false;  // Every present group whitened by a known std.
  // The two segment groups are scaled together, in the ratio
  // kFixedSegmentYawPerPosition_rad_per_m (too few segments to separate).
  bool segment_ratio_fixed = false;

  double* Std(int group);
  double Std(int group) const;
  bool AnyUnknown() const;
  bool AllUnknown() const;
  int NumPresent() const;
};

// The known stds of the dataset's measurement, unit or initial stds else.
Weights InitialWeights(const Dataset& dataset, const Terms& terms);

// The noise group of every residual row, in the order of NumResiduals.
std::vector<int> RowGroups(const Terms& terms);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_TERMS_H_
