// The logs the refinement's passes run over: count sequences shared by
// pointer (runs with identical counts share one), indexed into their
// distinct increments, and the Jet of a pose's derivatives by [E_b, E_d,
// E_s]. Below the passes, the terms and the residuals alike: no Ceres
// beyond ceres/jet.h.
//
// Units & frames: encoder counts per sample (CountIncrement).
#ifndef ODOCAL_REFINE_PASSES_LOGS_H_
#define ODOCAL_REFINE_PASSES_LOGS_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ceres/jet.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// A value and its derivatives by the error block [E_b, E_d, E_s] (types.h
// layout): what the Jacobian pass computes (Pose2T<ErrorJet>) and the
// residuals read.
using ErrorJet = ceres::Jet<double, kNumErrorParams>;

using IncrementsPtr = std::shared_ptr<const std::vector<CountIncrement>>;

// Logs with their distinct count increments (over all of them) and, per
// sample, which one it is. The quantities of a step that depend on the
// increment alone (its sin/cos pair, sinc, and their derivatives:
// ArcIncrement) are then made once per distinct increment and pass: the 10
// jittered 864-sample runs of the benchmark square share ~100 distinct
// increments; logs with none repeated have one per sample.
struct IndexedLogs {
  std::vector<CountIncrement> distinct;
  // Every log's samples, one log after the other: increments[i] of log j is
  // distinct[of_sample[begin[j] + i]], begin[j + 1] - begin[j] samples.
  std::vector<uint32_t> of_sample;
  std::vector<size_t> begin;  // num_logs() + 1 entries.
  size_t num_logs() const { return begin.size() - 1; }
};

IndexedLogs IndexLogs(const std::vector<IncrementsPtr>& logs);

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PASSES_LOGS_H_
