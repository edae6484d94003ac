#include "odocal/refine/noise_groups.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "Eigen/Dense"
#include "glog/logging.h"

namespace odocal::internal {
namespace {

// Floor of estimated standard deviations (noise-free data).
constexpr double kMinStd = 1e-12;
// Passes of re-estimate and re-solve, stopped when no estimated std moves by
// more than kVarianceComponentTolerance (relative; 0.1 % of a std is far
// below its own sampling error).
constexpr int kMaxVarianceComponentPasses = 10;
constexpr double kVarianceComponentTolerance = 1e-3;
// A group with less redundancy than this cannot estimate its own noise.
constexpr double kMinGroupRedundancy = 0.5;
// The two segment groups are estimated apart only when each has at least
// this much redundancy; below it their stds are held in the fixed ratio.
// A variance from r degrees of freedom has a relative std of sqrt(2 / r):
// 71 % at 4, and a 2-run recording (6 residuals) re-weighted on ~1 degree
// of freedom per group drifts into a position-only fit (issue 26).
constexpr double kMinSeparateSegmentRedundancy = 4.0;

}  // namespace

double ReestimateNoiseGroups(const Terms& terms,
                             RefinementProblem* problem,
                             Weights* weights,
                             double* redundancy) {
  for (int g = 0; g < kNumNoiseGroups; ++g) redundancy[g] = 0.0;
  Eigen::MatrixXd a;
  std::vector<double> raw;
  if (!problem->EvaluateJacobian(&a) || !problem->EvaluateRawResiduals(&raw)) {
    return 0.0;
  }
  const std::vector<int> groups = RowGroups(terms);
  CHECK_EQ(size_t(a.rows()), groups.size());
  const Eigen::MatrixXd information = a.transpose() * a;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(information);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return 0.0;
  const Eigen::MatrixXd solved = ldlt.solve(a.transpose());  // p x m.
  for (size_t row = 0; row < groups.size(); ++row) {
    redundancy[groups[row]] += 1.0 - a.row(row).dot(solved.col(row));
  }
  // S_g, one term (block) at a time: x^2 + y^2, then yaw^2.
  double sum[kNumNoiseGroups] = {0.0, 0.0, 0.0, 0.0};
  size_t row = 0;
  const auto add_block = [&](bool use_yaw, int position_group, int yaw_group) {
    sum[position_group] += raw[row] * raw[row] + raw[row + 1] * raw[row + 1];
    if (use_yaw) sum[yaw_group] += raw[row + 2] * raw[row + 2];
    row += use_yaw ? 3 : 2;
  };
  for (const EndTerm& term : terms.end_terms) {
    add_block(term.use_yaw, kEndPosition, kEndYaw);
  }
  for (size_t i = 0; i < terms.segments.size(); ++i) {
    add_block(true, kSegmentPosition, kSegmentYaw);
  }
  double change = 0.0;
  if (weights->segment_ratio_fixed) {
    // One pooled component over both segment groups, in their whitened units.
    const double r = redundancy[kSegmentPosition] + redundancy[kSegmentYaw];
    const double p_std = weights->segment_position_std_m;
    const double y_std = weights->segment_yaw_std_rad;
    const double whitened = sum[kSegmentPosition] / (p_std * p_std) +
                            sum[kSegmentYaw] / (y_std * y_std);
    if (r > kMinGroupRedundancy) {
      const double k = std::max(kMinStd, std::sqrt(whitened / r));
      change = std::abs(k - 1.0);
      weights->segment_position_std_m = k * p_std;
      weights->segment_yaw_std_rad = k * y_std;
    }
  }
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    if (!weights->present[g] || weights->known[g]) continue;
    if (weights->segment_ratio_fixed &&
        (g == kSegmentPosition || g == kSegmentYaw)) {
      continue;
    }
    if (!(redundancy[g] > kMinGroupRedundancy)) continue;
    double* std = weights->Std(g);
    const double updated = std::max(kMinStd, std::sqrt(sum[g] / redundancy[g]));
    change = std::max(change, std::abs(updated / *std - 1.0));
    *std = updated;
  }
  return change;
}

namespace {

// Re-estimates the unknown stds and re-solves until they settle.
bool IterateVarianceComponents(RefinementState* state,
                               Minimum* minimum,
                               NoiseGroupRedundancy* redundancy,
                               std::string* reason) {
  for (int pass = 0; pass < kMaxVarianceComponentPasses; ++pass) {
    const Minimum previous = *minimum;
    std::copy(
        previous.params, previous.params + kNumErrorParams, state->params);
    const double change = ReestimateNoiseGroups(state->terms,
                                                state->problem.get(),
                                                &state->weights,
                                                redundancy->of_group);
    if (!state->Rebuild(reason)) return false;
    *minimum = SolveFrom(previous.params,
                         state->solver,
                         state->options.verbosity,
                         state->problem.get());
    if (change < kVarianceComponentTolerance) break;
  }
  return true;
}

// An unknown segment group with too little redundancy of its own to be
// estimated apart from the other.
bool SegmentGroupUnderdetermined(const Weights& weights,
                                 const NoiseGroupRedundancy& redundancy) {
  for (int g : {kSegmentPosition, kSegmentYaw}) {
    if (weights.present[g] && !weights.known[g] &&
        !(redundancy.of_group[g] >= kMinSeparateSegmentRedundancy)) {
      return true;
    }
  }
  return false;
}

}  // namespace

bool SolveWithNoiseGroups(RefinementState* state,
                          Minimum* minimum,
                          NoiseGroupRedundancy* redundancy,
                          std::string* reason) {
  if (!state->Rebuild(reason)) return false;
  *minimum = SolveFrom(state->given,
                       state->solver,
                       state->options.verbosity,
                       state->problem.get());
  // One group alone: its scale does not move the optimum, and sigma2 scales
  // the covariance.
  redundancy->estimated =
      state->weights.AnyUnknown() && state->weights.NumPresent() > 1;
  if (!redundancy->estimated) return true;
  if (!IterateVarianceComponents(state, minimum, redundancy, reason)) {
    return false;
  }
  if (!SegmentGroupUnderdetermined(state->weights, *redundancy)) return true;
  // Too few segments to tell slip in position from slip in yaw: hold their
  // stds in a fixed ratio and estimate one common scale.
  Weights& weights = state->weights;
  weights.segment_ratio_fixed = true;
  weights.segment_position_std_m = kInitialSegmentPositionStd_m;
  weights.segment_yaw_std_rad =
      kInitialSegmentPositionStd_m * kFixedSegmentYawPerPosition_rad_per_m;
  if (!state->Rebuild(reason)) return false;
  *minimum = SolveFrom(state->given,
                       state->solver,
                       state->options.verbosity,
                       state->problem.get());
  return IterateVarianceComponents(state, minimum, redundancy, reason);
}

std::string NoRedundancyReason(const Weights& weights,
                               const NoiseGroupRedundancy& redundancy) {
  if (!redundancy.estimated) return "";
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    double r = redundancy.of_group[g];
    if (weights.segment_ratio_fixed && g == kSegmentPosition) {
      r += redundancy.of_group[kSegmentYaw];
    } else if (weights.segment_ratio_fixed && g == kSegmentYaw) {
      continue;
    }
    if (weights.present[g] && !weights.known[g] && !(r > kMinGroupRedundancy)) {
      char buffer[200];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the %s residuals have redundancy %.3g (< %.3g): their "
                    "noise cannot be estimated",
                    weights.segment_ratio_fixed && g == kSegmentPosition
                        ? "segment"
                        : NoiseGroupName(g),
                    r,
                    kMinGroupRedundancy);
      std::string reason = buffer;
      if (g == kEndYaw) reason += "; give measurement.yaw_std_rad";
      if (g == kEndPosition) reason += "; give measurement.position_std_m";
      return reason;
    }
  }
  return "";
}

}  // namespace odocal::internal
