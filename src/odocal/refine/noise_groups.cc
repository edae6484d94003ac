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
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    if (!weights->present[g] || weights->known[g]) continue;
    if (!(redundancy[g] > kMinGroupRedundancy)) continue;
    double* std = weights->Std(g);
    const double updated = std::max(kMinStd, std::sqrt(sum[g] / redundancy[g]));
    change = std::max(change, std::abs(updated / *std - 1.0));
    *std = updated;
  }
  return change;
}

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

std::string NoRedundancyReason(const Weights& weights,
                               const NoiseGroupRedundancy& redundancy) {
  if (!redundancy.estimated) return "";
  for (int g = 0; g < kNumNoiseGroups; ++g) {
    if (weights.present[g] && !weights.known[g] &&
        !(redundancy.of_group[g] > kMinGroupRedundancy)) {
      char buffer[200];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the %s residuals have redundancy %.3g (< %.3g): their "
                    "noise cannot be estimated",
                    NoiseGroupName(g),
                    redundancy.of_group[g],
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
