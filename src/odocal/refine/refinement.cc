#include "odocal/refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "Eigen/Dense"
#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/residuals/relative_pose_residual.h"
#include "odocal/refine/residuals/shared_end_pose_cost_function.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

using internal::CountIncrement;
using IncrementsPtr = std::shared_ptr<const std::vector<CountIncrement>>;

// Global start strategy (docs/refinement.md): grid step in heading phase.
// Moving one parameter by one grid step changes the predicted heading
// anywhere along any residual's path by at most this much (to first order).
// The basin of the true minimum measured on 4-16 m squares spans about 5 rad
// of this phase, so a 1 rad step puts several grid points inside it.
constexpr double kGridPhaseStep_rad = 1.0;
constexpr int kMaxGridPointsPerAxis = 128;
// Solves from grid minima besides the given start.
constexpr int kMaxGridStarts = 3;
// Two converged solutions closer than this (in E_b, E_d, E_s) are one minimum.
constexpr double kSameMinimum = 1e-6;
// ... and closer than 0.01 std (Mahalanobis distance) to the answer.
constexpr double kSameMinimumMahalanobis2 = 1e-4;
// A trajectory data set must turn at least this much in total to observe E_b.
constexpr double kMinTotalTurn_rad = 0.5 * M_PI;
// Reciprocal condition number of J^T J below which the problem is singular.
constexpr double kMinReciprocalCondition = 1e-12;
// Initial whitening of trajectory segments before the variance components
// are estimated from the residuals.
constexpr double kInitialSegmentPositionStd_m = 0.01;
constexpr double kInitialSegmentYawStd_rad = 0.01;
// Floor of estimated standard deviations (noise-free data).
constexpr double kMinStd = 1e-12;
// Variance components (docs/refinement.md, "Noise groups"): passes of
// re-estimate and re-solve, stopped when no estimated std moves by more than
// kVarianceComponentTolerance (relative; 0.1 % of a std is far below its own
// sampling error).
constexpr int kMaxVarianceComponentPasses = 10;
constexpr double kVarianceComponentTolerance = 1e-3;
// A group with less redundancy (residuals minus their share of the
// parameters) than this cannot estimate its own noise.
constexpr double kMinGroupRedundancy = 0.5;
// 95 % quantiles of chi-square with 2 and 3 degrees of freedom.
constexpr double kChi2Quantile95[4] = {0.0, 3.841, 5.991, 7.815};

struct EndTerm {
  int log = 0;  // Index into Terms::logs.
  Pose2 measured_T_o_b;
  bool use_yaw = false;
};

struct SegmentTerm {
  int log = 0;
  Pose2 measured_T_b0_b1;
};

struct Terms {
  std::vector<IncrementsPtr> logs;  // Unique (compressed) count sequences.
  std::vector<EndTerm> end_terms;
  std::vector<SegmentTerm> segments;
  bool estimate_scale = false;
  int num_cw = 0;
  int num_ccw = 0;
  double total_turn_rad = 0.0;    // Ground truth, over all segments.
  double total_distance_m = 0.0;  // Ground truth, over all segments.
};

// Noise groups (docs/refinement.md, "Noise groups"): the residual components
// that share one standard deviation.
enum NoiseGroup {
  kEndPosition = 0,  // x, y of the measured end poses.
  kEndYaw,           // yaw of the measured end poses.
  kSegmentPosition,  // x, y of the trajectory segments.
  kSegmentYaw,       // yaw of the trajectory segments.
  kNumNoiseGroups
};

constexpr const char* kNoiseGroupNames[kNumNoiseGroups] = {
    "end position", "end yaw", "segment position", "segment yaw"};

struct Weights {
  double end_position_std_m = 1.0;
  double end_yaw_std_rad = 1.0;
  double segment_position_std_m = kInitialSegmentPositionStd_m;
  double segment_yaw_std_rad = kInitialSegmentYawStd_rad;
  // Per group: it has residuals / its std is given by the dataset.
  bool present[kNumNoiseGroups] = {false, false, false, false};
  bool known[kNumNoiseGroups] = {false, false, false, false};
  bool noise_known = false;  // Every present group whitened by a known std.

  double* Std(int group) {
    switch (group) {
      case kEndPosition:
        return &end_position_std_m;
      case kEndYaw:
        return &end_yaw_std_rad;
      case kSegmentPosition:
        return &segment_position_std_m;
      default:
        return &segment_yaw_std_rad;
    }
  }
  bool AnyUnknown() const {
    for (int g = 0; g < kNumNoiseGroups; ++g) {
      if (present[g] && !known[g]) return true;
    }
    return false;
  }
  bool AllUnknown() const {
    for (int g = 0; g < kNumNoiseGroups; ++g) {
      if (present[g] && known[g]) return false;
    }
    return true;
  }
  int NumPresent() const {
    int n = 0;
    for (int g = 0; g < kNumNoiseGroups; ++g) n += present[g] ? 1 : 0;
    return n;
  }
};

int AddLog(std::vector<CountIncrement> increments, Terms* terms) {
  for (size_t i = 0; i < terms->logs.size(); ++i) {
    const auto& other = *terms->logs[i];
    if (other.size() == increments.size() &&
        std::equal(other.begin(),
                   other.end(),
                   increments.begin(),
                   [](const CountIncrement& a, const CountIncrement& b) {
                     return a.left == b.left && a.right == b.right;
                   })) {
      return int(i);
    }
  }
  terms->logs.push_back(std::make_shared<const std::vector<CountIncrement>>(
      std::move(increments)));
  return int(terms->logs.size()) - 1;
}

bool SameCounts(const std::vector<EncoderSample>& a,
                const std::vector<EncoderSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].left_ticks != b[i].left_ticks ||
        a[i].right_ticks != b[i].right_ticks) {
      return false;
    }
  }
  return true;
}

bool IsSorted(const std::vector<EncoderSample>& log) {
  for (size_t i = 1; i < log.size(); ++i) {
    if (!(log[i].t_s > log[i - 1].t_s)) return false;
  }
  return true;
}

// Cuts one ground-truth trajectory into segments (SegmentationOptions).
void AddSegments(const DatasetRun& run,
                 const std::vector<EncoderSample>& counts,
                 const SegmentationOptions& segmentation,
                 Terms* terms) {
  const auto& gt = run.ground_truth;
  size_t start = 0;
  double distance_m = 0.0, turn_rad = 0.0;
  for (size_t i = 1; i < gt.size(); ++i) {
    distance_m += std::hypot(gt[i].T_o_b.x_m - gt[i - 1].T_o_b.x_m,
                             gt[i].T_o_b.y_m - gt[i - 1].T_o_b.y_m);
    turn_rad += std::abs(internal::NormalizeAngle(gt[i].T_o_b.yaw_rad -
                                                  gt[i - 1].T_o_b.yaw_rad));
    const bool last = i + 1 == gt.size();
    if (distance_m >= segmentation.max_distance_m ||
        turn_rad >= segmentation.max_turn_rad || last) {
      std::vector<CountIncrement> increments =
          internal::MergeProportionalIncrements(
              internal::IncrementsBetween(counts, gt[start].t_s, gt[i].t_s));
      if (!increments.empty()) {
        SegmentTerm segment;
        segment.measured_T_b0_b1 =
            internal::RelativePose(gt[start].T_o_b, gt[i].T_o_b);
        terms->logs.push_back(
            std::make_shared<const std::vector<CountIncrement>>(
                std::move(increments)));
        segment.log = int(terms->logs.size()) - 1;
        terms->segments.push_back(segment);
        terms->total_turn_rad += turn_rad;
        terms->total_distance_m += distance_m;
      }
      start = i;
      distance_m = 0.0;
      turn_rad = 0.0;
    }
  }
}

bool BuildTerms(const Dataset& dataset,
                const SegmentationOptions& segmentation,
                Terms* terms,
                std::string* error) {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  // Logs already converted, to skip converting identical ones again.
  std::vector<std::pair<const std::vector<EncoderSample>*, int>> raw_logs;
  for (const DatasetRun& run : dataset.runs) {
    const bool trajectory = dataset.type == ExperimentType::kTrajectories &&
                            run.ground_truth.size() >= 2;
    if (!trajectory && !run.has_end) {
      if (dataset.type == ExperimentType::kTrajectories) continue;
      return fail("run " + run.id + ": no measured end pose");
    }
    // A run without a log drove the commanded square (CONVENTIONS §6/§7).
    std::vector<EncoderSample> commanded;
    const std::vector<EncoderSample>* log =
        RunCounts(dataset, run, &commanded, error);
    if (log == nullptr) return false;
    if (log->size() < 2) {
      return fail("run " + run.id +
                  ": an encoder log needs at least 2 samples");
    }
    if (!IsSorted(*log)) {
      return fail("run " + run.id + ": encoder times are not increasing");
    }
    if (trajectory) {
      AddSegments(run, *log, segmentation, terms);
      continue;
    }
    EndTerm term;
    term.log = -1;
    for (size_t i = 0; i < raw_logs.size(); ++i) {
      if (SameCounts(*raw_logs[i].first, *log)) {
        term.log = raw_logs[i].second;
        break;
      }
    }
    if (term.log < 0) {
      term.log = AddLog(internal::MergeProportionalIncrements(
                            internal::IncrementsFromLog(*log)),
                        terms);
      if (log == &run.encoders) raw_logs.push_back({log, term.log});
    }
    term.measured_T_o_b = run.end;
    term.use_yaw = run.has_end_yaw;
    terms->end_terms.push_back(term);
    if (run.direction == Direction::kCw) ++terms->num_cw;
    if (run.direction == Direction::kCcw) ++terms->num_ccw;
  }
  if (terms->end_terms.empty() && terms->segments.empty()) {
    return fail(dataset.type == ExperimentType::kTrajectories
                    ? "no run with a ground-truth trajectory or a measured end"
                    : "no run with a measured end pose");
  }
  terms->estimate_scale = !terms->segments.empty();
  return true;
}

// Why the problem cannot determine its parameters, before solving ("" if it
// can).
std::string StructuralDeficiency(const Dataset& dataset, const Terms& terms) {
  if (dataset.type == ExperimentType::kUmbmark) {
    if (terms.num_cw == 0 || terms.num_ccw == 0) {
      return std::string("only ") + (terms.num_cw == 0 ? "CCW" : "CW") +
             " runs: a one-directional square sees E_b and E_d only through "
             "alpha + beta (CONVENTIONS §4); drive both directions";
    }
    return "";
  }
  if (!terms.segments.empty()) {
    if (terms.total_turn_rad < kMinTotalTurn_rad) {
      char buffer[160];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "the trajectories turn only %.3g rad in total: E_b needs "
                    "turning (at least %.3g rad)",
                    terms.total_turn_rad,
                    kMinTotalTurn_rad);
      return buffer;
    }
    if (terms.total_distance_m <= 0.0) {
      return "the trajectories do not move: E_s needs measured distances";
    }
  }
  return "";
}

Weights InitialWeights(const Dataset& dataset, const Terms& terms) {
  Weights weights;
  const bool position_known =
      dataset.has_measurement && dataset.measurement.position_std_m > 0.0;
  const bool yaw_known =
      dataset.has_measurement && dataset.measurement.yaw_std_rad > 0.0;
  if (position_known) {
    weights.end_position_std_m = dataset.measurement.position_std_m;
  }
  if (yaw_known) weights.end_yaw_std_rad = dataset.measurement.yaw_std_rad;
  bool uses_yaw = false;
  for (const EndTerm& term : terms.end_terms) uses_yaw |= term.use_yaw;
  weights.present[kEndPosition] = !terms.end_terms.empty();
  weights.present[kEndYaw] = uses_yaw;
  weights.present[kSegmentPosition] = !terms.segments.empty();
  weights.present[kSegmentYaw] = !terms.segments.empty();
  weights.known[kEndPosition] = position_known;
  weights.known[kEndYaw] = yaw_known;
  // The segment noise is the robot's own slip: never given.
  weights.noise_known = !weights.AnyUnknown();
  return weights;
}

internal::WheelScales<double> ScalesAt(const RobotParams& nominal,
                                       const double* params) {
  return internal::WheelScalesFromErrors(
      nominal, params[kWheelbaseRatio], params[kDiameterRatio], params[kScale]);
}

// Raw (unwhitened) errors predicted - measured of every term at 'params'.
struct RawErrors {
  std::vector<Pose2> end;
  std::vector<Pose2> segments;
};

RawErrors ComputeRawErrors(const Terms& terms,
                           const RobotParams& nominal,
                           const double* params) {
  const auto scales = ScalesAt(nominal, params);
  std::vector<internal::Pose2T<double>> poses(terms.logs.size());
  std::vector<bool> done(terms.logs.size(), false);
  const auto pose_of = [&](int log) {
    if (!done[log]) {
      poses[log] = internal::IntegrateIncrements(*terms.logs[log], scales);
      done[log] = true;
    }
    return poses[log];
  };
  RawErrors errors;
  for (const EndTerm& term : terms.end_terms) {
    const auto p = pose_of(term.log);
    errors.end.push_back(
        {p.x_m - term.measured_T_o_b.x_m,
         p.y_m - term.measured_T_o_b.y_m,
         term.use_yaw
             ? internal::NormalizeAngle(p.yaw_rad - term.measured_T_o_b.yaw_rad)
             : 0.0});
  }
  for (const SegmentTerm& term : terms.segments) {
    const auto p = pose_of(term.log);
    errors.segments.push_back(
        {p.x_m - term.measured_T_b0_b1.x_m,
         p.y_m - term.measured_T_b0_b1.y_m,
         internal::NormalizeAngle(p.yaw_rad - term.measured_T_b0_b1.yaw_rad)});
  }
  return errors;
}

int NumResiduals(const Terms& terms) {
  int m = 3 * int(terms.segments.size());
  for (const EndTerm& term : terms.end_terms) m += term.use_yaw ? 3 : 2;
  return m;
}

// The robust loss, already in whitened units: loss scale / position std.
struct LossSpec {
  LossType type = LossType::kNone;
  double end_scale = 1.0;
  double segment_scale = 1.0;
};

ceres::LossFunction* MakeLoss(LossType type, double scale) {
  switch (type) {
    case LossType::kNone:
      return nullptr;
    case LossType::kHuber:
      return new ceres::HuberLoss(scale);
    case LossType::kCauchy:
      return new ceres::CauchyLoss(scale);
  }
  return nullptr;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

LossSpec ResolveLoss(const RefinementOptions& options,
                     const Dataset& dataset,
                     const Terms& terms,
                     const Weights& weights,
                     const RobotParams& nominal,
                     const double* start) {
  LossSpec spec;
  spec.type = options.loss;
  if (options.loss == LossType::kNone) return spec;
  double scale_m = options.loss_scale_m;
  if (!(scale_m > 0.0)) {
    // Automatic: a multiple of the position noise (95 % efficiency at the
    // Gaussian: Huber 1.345 sigma, Cauchy 2.385 sigma).
    double sigma_m = 0.0;
    if (dataset.has_measurement && dataset.measurement.position_std_m > 0.0 &&
        terms.segments.empty()) {
      sigma_m = dataset.measurement.position_std_m;
    } else {
      const RawErrors errors = ComputeRawErrors(terms, nominal, start);
      std::vector<double> abs_errors;
      for (const Pose2& e : errors.end) {
        abs_errors.push_back(std::abs(e.x_m));
        abs_errors.push_back(std::abs(e.y_m));
      }
      for (const Pose2& e : errors.segments) {
        abs_errors.push_back(std::abs(e.x_m));
        abs_errors.push_back(std::abs(e.y_m));
      }
      sigma_m = 1.4826 * Median(abs_errors);
    }
    scale_m = (options.loss == LossType::kHuber ? 1.345 : 2.385) *
              std::max(sigma_m, kMinStd);
  }
  spec.end_scale = scale_m / weights.end_position_std_m;
  spec.segment_scale = scale_m / weights.segment_position_std_m;
  return spec;
}

void AddResiduals(const Terms& terms,
                  const Weights& weights,
                  const LossSpec& loss,
                  const RobotParams& nominal,
                  const ParameterBox& box,
                  double* params,
                  ceres::Problem* problem) {
  // Runs with identical logs share one integration per parameter point.
  std::vector<std::shared_ptr<const internal::EndPosePrediction>> predictions(
      terms.logs.size());
  for (const EndTerm& term : terms.end_terms) {
    if (predictions[term.log] == nullptr) {
      predictions[term.log] = std::make_shared<internal::EndPosePrediction>(
          terms.logs[term.log], nominal);
    }
    problem->AddResidualBlock(
        new internal::SharedEndPoseCostFunction(predictions[term.log],
                                                term.measured_T_o_b,
                                                term.use_yaw,
                                                weights.end_position_std_m,
                                                weights.end_yaw_std_rad),
        MakeLoss(loss.type, loss.end_scale),
        params);
  }
  for (const SegmentTerm& term : terms.segments) {
    problem->AddResidualBlock(
        internal::RelativePoseResidual::Create(*terms.logs[term.log],
                                               nominal,
                                               term.measured_T_b0_b1,
                                               weights.segment_position_std_m,
                                               weights.segment_yaw_std_rad),
        MakeLoss(loss.type, loss.segment_scale),
        params);
  }
  problem->SetParameterLowerBound(params, kWheelbaseRatio, box.e_b_min);
  problem->SetParameterUpperBound(params, kWheelbaseRatio, box.e_b_max);
  problem->SetParameterLowerBound(params, kDiameterRatio, box.e_d_min);
  problem->SetParameterUpperBound(params, kDiameterRatio, box.e_d_max);
  if (terms.estimate_scale) {
    problem->SetParameterLowerBound(params, kScale, box.e_s_min);
    problem->SetParameterUpperBound(params, kScale, box.e_s_max);
  } else {
    // A closed square does not observe the mean wheel scale (CONVENTIONS §3).
    problem->SetManifold(params,
                         new ceres::SubsetManifold(kNumErrorParams, {kScale}));
  }
}

ceres::Solver::Options SolverOptions(const RefinementOptions& options) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  // Tight tolerances: the answer must be the least-squares optimum to ~1e-9
  // (docs/refinement.md); a few extra iterations of a 2-3 parameter problem
  // are cheap.
  solver.function_tolerance = 1e-15;
  solver.gradient_tolerance = 1e-16;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type =
      options.verbosity >= 1 ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

struct Minimum {
  double params[kNumErrorParams] = {1.0, 1.0, 1.0};
  double cost = 0.0;
  int iterations = 0;
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;
};

Minimum SolveFrom(const double* start,
                  const ceres::Solver::Options& solver,
                  int verbosity,
                  double* params,
                  ceres::Problem* problem) {
  std::copy(start, start + kNumErrorParams, params);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
  if (verbosity >= 2) {
    VLOG(2) << summary.FullReport();
  } else if (verbosity >= 1) {
    VLOG(1) << "refinement from (" << start[0] << ", " << start[1] << ", "
            << start[2] << "): " << summary.BriefReport();
  }
  Minimum minimum;
  std::copy(params, params + kNumErrorParams, minimum.params);
  minimum.cost = summary.final_cost;
  minimum.iterations = int(summary.iterations.size()) - 1;
  minimum.termination = summary.termination_type;
  minimum.message = summary.message;
  return minimum;
}

bool SameMinimum(const Minimum& a, const Minimum& b) {
  for (int i = 0; i < kNumErrorParams; ++i) {
    if (std::abs(a.params[i] - b.params[i]) > kSameMinimum) return false;
  }
  return true;
}

// Max over every residual's path of |d yaw / d E_b| and |d yaw / d E_d| at
// 'at': how fast the predicted headings turn with each parameter.
void HeadingSensitivities(const Terms& terms,
                          const RobotParams& nominal,
                          const double* at,
                          double* per_e_b,
                          double* per_e_d) {
  using Jet = ceres::Jet<double, 2>;
  const auto scales =
      internal::WheelScalesFromErrors(nominal,
                                      Jet(at[kWheelbaseRatio], 0),
                                      Jet(at[kDiameterRatio], 1),
                                      Jet(at[kScale]));
  *per_e_b = 0.0;
  *per_e_d = 0.0;
  for (const IncrementsPtr& log : terms.logs) {
    internal::Pose2T<Jet> pose;
    for (const CountIncrement& inc : *log) {
      internal::StepExactArc(scales.left_m_per_count * inc.left,
                             scales.right_m_per_count * inc.right,
                             scales.wheelbase_m,
                             &pose);
      *per_e_b = std::max(*per_e_b, std::abs(pose.yaw_rad.v[0]));
      *per_e_d = std::max(*per_e_d, std::abs(pose.yaw_rad.v[1]));
    }
  }
}

int GridPoints(double range, double sensitivity) {
  const double n = std::ceil(range * sensitivity / kGridPhaseStep_rad) + 1.0;
  return int(std::min<double>(kMaxGridPointsPerAxis, std::max(1.0, n)));
}

// The cost (with the loss) at 'params', in double, for screening.
double ScreeningCost(const Terms& terms,
                     const Weights& weights,
                     const ceres::LossFunction* end_loss,
                     const ceres::LossFunction* segment_loss,
                     const RobotParams& nominal,
                     const double* params) {
  const RawErrors errors = ComputeRawErrors(terms, nominal, params);
  double cost = 0.0;
  const auto add = [&cost](double squared_norm,
                           const ceres::LossFunction* loss) {
    if (loss == nullptr) {
      cost += 0.5 * squared_norm;
    } else {
      double rho[3];
      loss->Evaluate(squared_norm, rho);
      cost += 0.5 * rho[0];
    }
  };
  for (size_t i = 0; i < errors.end.size(); ++i) {
    const Pose2& e = errors.end[i];
    const double p = weights.end_position_std_m, y = weights.end_yaw_std_rad;
    add((e.x_m * e.x_m + e.y_m * e.y_m) / (p * p) +
            (terms.end_terms[i].use_yaw ? e.yaw_rad * e.yaw_rad / (y * y)
                                        : 0.0),
        end_loss);
  }
  for (const Pose2& e : errors.segments) {
    const double p = weights.segment_position_std_m;
    const double y = weights.segment_yaw_std_rad;
    add((e.x_m * e.x_m + e.y_m * e.y_m) / (p * p) +
            e.yaw_rad * e.yaw_rad / (y * y),
        segment_loss);
  }
  return cost;
}

struct GridMinimum {
  double e_b, e_d, cost;
};

// Evaluates the cost on the grid and returns its local minima (8-neighbour),
// lowest first. *num_points is 0 when the box spans too little phase for a
// grid to matter.
std::vector<GridMinimum> ScreenGrid(const Terms& terms,
                                    const Weights& weights,
                                    const LossSpec& loss,
                                    const RobotParams& nominal,
                                    const ParameterBox& box,
                                    const double* start,
                                    double* step_b,
                                    double* step_d,
                                    int* num_points) {
  double per_e_b = 0.0, per_e_d = 0.0;
  HeadingSensitivities(terms, nominal, start, &per_e_b, &per_e_d);
  const int n_b = GridPoints(box.e_b_max - box.e_b_min, per_e_b);
  const int n_d = GridPoints(box.e_d_max - box.e_d_min, per_e_d);
  *num_points = 0;
  std::vector<GridMinimum> minima;
  if (n_b <= 2 && n_d <= 2) return minima;
  const auto at = [](double lo, double hi, int n, int i) {
    return n == 1 ? 0.5 * (lo + hi)
                  : lo + (hi - lo) * double(i) / double(n - 1);
  };
  *step_b = n_b > 1 ? (box.e_b_max - box.e_b_min) / (n_b - 1) : 1.0;
  *step_d = n_d > 1 ? (box.e_d_max - box.e_d_min) / (n_d - 1) : 1.0;
  std::unique_ptr<ceres::LossFunction> end_loss(
      MakeLoss(loss.type, loss.end_scale));
  std::unique_ptr<ceres::LossFunction> segment_loss(
      MakeLoss(loss.type, loss.segment_scale));
  std::vector<double> cost(size_t(n_b) * n_d);
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      const double params[kNumErrorParams] = {
          at(box.e_b_min, box.e_b_max, n_b, i),
          at(box.e_d_min, box.e_d_max, n_d, j),
          start[kScale]};
      cost[size_t(i) * n_d + j] = ScreeningCost(
          terms, weights, end_loss.get(), segment_loss.get(), nominal, params);
    }
  }
  *num_points = n_b * n_d;
  for (int i = 0; i < n_b; ++i) {
    for (int j = 0; j < n_d; ++j) {
      const double c = cost[size_t(i) * n_d + j];
      bool is_minimum = true;
      for (int di = -1; di <= 1 && is_minimum; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int ii = i + di, jj = j + dj;
          if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= n_b ||
              jj >= n_d) {
            continue;
          }
          if (cost[size_t(ii) * n_d + jj] < c) {
            is_minimum = false;
            break;
          }
        }
      }
      if (is_minimum) {
        minima.push_back({at(box.e_b_min, box.e_b_max, n_b, i),
                          at(box.e_d_min, box.e_d_max, n_d, j),
                          c});
      }
    }
  }
  std::sort(minima.begin(),
            minima.end(),
            [](const GridMinimum& a, const GridMinimum& b) {
              return a.cost < b.cost;
            });
  return minima;
}

// "E_b = 1.25" when the answer sits on a bound of the box (within 1e-9 of
// the box width), else "".
std::string ActiveBound(const double* params,
                        const ParameterBox& box,
                        bool estimate_scale) {
  const struct {
    const char* name;
    double value, lo, hi;
  } ranges[] = {{"E_b", params[kWheelbaseRatio], box.e_b_min, box.e_b_max},
                {"E_d", params[kDiameterRatio], box.e_d_min, box.e_d_max},
                {"E_s", params[kScale], box.e_s_min, box.e_s_max}};
  for (int i = 0; i < (estimate_scale ? 3 : 2); ++i) {
    const auto& r = ranges[i];
    const double tolerance = 1e-9 * (r.hi - r.lo);
    if (r.value <= r.lo + tolerance || r.value >= r.hi - tolerance) {
      char buffer[64];
      std::snprintf(buffer,
                    sizeof(buffer),
                    "%s = %.6g",
                    r.name,
                    r.value <= r.lo + tolerance ? r.lo : r.hi);
      return buffer;
    }
  }
  return "";
}

double Clamp(double value, double lo, double hi) {
  return std::min(hi, std::max(lo, value));
}

// The Jacobian of the whitened residuals (loss applied) at the current
// values of the problem's parameters, in the tangent space: one row per
// residual in the order of AddResiduals (end terms x, y[, yaw]; segments x,
// y, yaw), one column per estimated parameter.
Eigen::MatrixXd WhitenedJacobian(ceres::Problem* problem) {
  ceres::CRSMatrix crs;
  double cost = 0.0;
  problem->Evaluate(
      ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs);
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) {
      jacobian(row, crs.cols[k]) = crs.values[k];
    }
  }
  return jacobian;
}

// The noise group of every residual row, in the order of AddResiduals.
std::vector<int> RowGroups(const Terms& terms) {
  std::vector<int> groups;
  for (const EndTerm& term : terms.end_terms) {
    groups.push_back(kEndPosition);
    groups.push_back(kEndPosition);
    if (term.use_yaw) groups.push_back(kEndYaw);
  }
  for (size_t i = 0; i < terms.segments.size(); ++i) {
    groups.push_back(kSegmentPosition);
    groups.push_back(kSegmentPosition);
    groups.push_back(kSegmentYaw);
  }
  return groups;
}

// One pass of the variance-component estimation (docs/refinement.md, "Noise
// groups"): every present group whose std is unknown gets
//   sigma_g^2 = S_g / r_g,
// S_g the sum of its squared raw residuals at 'params', r_g = m_g - tr(H_gg)
// its redundancy (m_g residuals; H = A (A^T A)^-1 A^T the hat matrix of the
// whitened Jacobian A at the current weights; sum over all groups of r_g =
// m - p). 'problem' must hold the current weights with its parameters at
// 'params'. Returns the largest relative change of an estimated std; fills
// redundancy[g] (0 for absent groups). Leaves the weights unchanged when
// A^T A is singular (reported later) or a group has no redundancy.
double ReestimateNoiseGroups(const Terms& terms,
                             const RobotParams& nominal,
                             const double* params,
                             ceres::Problem* problem,
                             Weights* weights,
                             double* redundancy) {
  for (int g = 0; g < kNumNoiseGroups; ++g) redundancy[g] = 0.0;
  const Eigen::MatrixXd a = WhitenedJacobian(problem);
  const std::vector<int> groups = RowGroups(terms);
  CHECK_EQ(size_t(a.rows()), groups.size());
  const Eigen::MatrixXd information = a.transpose() * a;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(information);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return 0.0;
  const Eigen::MatrixXd solved = ldlt.solve(a.transpose());  // p x m.
  for (size_t row = 0; row < groups.size(); ++row) {
    redundancy[groups[row]] += 1.0 - a.row(row).dot(solved.col(row));
  }
  const RawErrors errors = ComputeRawErrors(terms, nominal, params);
  double sum[kNumNoiseGroups] = {0.0, 0.0, 0.0, 0.0};
  for (size_t i = 0; i < errors.end.size(); ++i) {
    const Pose2& e = errors.end[i];
    sum[kEndPosition] += e.x_m * e.x_m + e.y_m * e.y_m;
    if (terms.end_terms[i].use_yaw) sum[kEndYaw] += e.yaw_rad * e.yaw_rad;
  }
  for (const Pose2& e : errors.segments) {
    sum[kSegmentPosition] += e.x_m * e.x_m + e.y_m * e.y_m;
    sum[kSegmentYaw] += e.yaw_rad * e.yaw_rad;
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

}  // namespace

const char* LossTypeName(LossType loss) {
  switch (loss) {
    case LossType::kNone:
      return "none";
    case LossType::kHuber:
      return "huber";
    case LossType::kCauchy:
      return "cauchy";
  }
  return "none";
}

bool ParseLossType(const std::string& name, LossType* loss) {
  if (name == "none") {
    *loss = LossType::kNone;
  } else if (name == "huber") {
    *loss = LossType::kHuber;
  } else if (name == "cauchy") {
    *loss = LossType::kCauchy;
  } else {
    return false;
  }
  return true;
}

const char* StartStrategyName(StartStrategy strategy) {
  return strategy == StartStrategy::kGiven ? "given" : "global";
}

bool ParseStartStrategy(const std::string& name, StartStrategy* strategy) {
  if (name == "given") {
    *strategy = StartStrategy::kGiven;
  } else if (name == "global") {
    *strategy = StartStrategy::kGlobal;
  } else {
    return false;
  }
  return true;
}

bool RefinementOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (std::isnan(loss_scale_m) || std::isinf(loss_scale_m)) {
    return fail("loss_scale_m: must be a finite number (<= 0: automatic)");
  }
  if (max_iterations < 1) return fail("max_iterations: must be >= 1");
  const struct {
    const char* name;
    double lo, hi;
  } ranges[] = {{"e_b", box.e_b_min, box.e_b_max},
                {"e_d", box.e_d_min, box.e_d_max},
                {"e_s", box.e_s_min, box.e_s_max}};
  for (const auto& range : ranges) {
    if (!(range.lo > 0.0) || !std::isfinite(range.lo) ||
        !std::isfinite(range.hi) || !(range.hi > range.lo)) {
      return fail(std::string("box: ") + range.name +
                  " bounds must be finite with 0 < min < max");
    }
  }
  if (!(segmentation.max_distance_m > 0.0) ||
      !(segmentation.max_turn_rad > 0.0) ||
      std::isnan(segmentation.max_distance_m) ||
      std::isnan(segmentation.max_turn_rad)) {
    return fail("segmentation: max_distance_m and max_turn_rad must be > 0");
  }
  if (verbosity < 0) return fail("verbosity: must be >= 0");
  return true;
}

std::string RefinementResult::BriefReport() const {
  std::ostringstream out;
  out.precision(6);
  out << "refined: E_b " << e_b << " +- " << e_b_std << ", E_d " << e_d
      << " +- " << e_d_std;
  if (estimated_scale) out << ", E_s " << e_s << " +- " << e_s_std;
  out << "; cost " << initial_cost << " -> " << final_cost << " in "
      << iterations << " iterations, " << num_starts << " start(s)";
  if (grid_points > 0) out << ", " << grid_points << " grid points";
  out << (usable ? "; usable" : "; NOT usable: " + reason);
  if (ambiguous) {
    out << "; AMBIGUOUS: runner-up E_b " << runner_up.e_b << ", E_d "
        << runner_up.e_d << " (cost " << runner_up.cost << ")";
  }
  return out.str();
}

bool RefineCalibration(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       RefinementResult* result,
                       std::string* error) {
  CHECK(result != nullptr);
  std::string message;
  if (!options.IsValid(&message)) {
    if (error != nullptr) *error = "refinement options: " + message;
    return false;
  }
  if (!dataset.robot.IsValid(&message)) {
    if (error != nullptr) *error = "robot: " + message;
    return false;
  }
  for (double value : {start.e_b, start.e_d, start.e_s}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      if (error != nullptr)
        *error = "refinement start: E_b, E_d, E_s must be > 0";
      return false;
    }
  }
  Terms terms;
  if (!BuildTerms(dataset, options.segmentation, &terms, error)) return false;

  const ParameterBox& box = options.box;
  RefinementResult out;
  out.estimated_scale = terms.estimate_scale;
  const int num_parameters = terms.estimate_scale ? 3 : 2;
  double params[kNumErrorParams];
  double given[kNumErrorParams] = {
      Clamp(start.e_b, box.e_b_min, box.e_b_max),
      Clamp(start.e_d, box.e_d_min, box.e_d_max),
      terms.estimate_scale ? Clamp(start.e_s, box.e_s_min, box.e_s_max)
                           : start.e_s};
  out.e_b = given[0];
  out.e_d = given[1];
  out.e_s = given[2];
  out.num_residuals = NumResiduals(terms);
  out.num_residual_blocks = int(terms.end_terms.size() + terms.segments.size());
  out.covariance = Eigen::MatrixXd::Zero(num_parameters, num_parameters);
  out.corrected = ApplyErrors(dataset.robot, {out.e_b, out.e_d, out.e_s});

  const std::string deficiency = StructuralDeficiency(dataset, terms);
  if (!deficiency.empty()) {
    out.usable = false;
    out.reason = deficiency;
    out.message = "not solved";
    *result = std::move(out);
    return true;
  }

  Weights weights = InitialWeights(dataset, terms);
  const ceres::Solver::Options solver = SolverOptions(options);
  const auto make_problem = [&](const LossSpec& loss) {
    auto problem = std::make_unique<ceres::Problem>();
    AddResiduals(
        terms, weights, loss, dataset.robot, box, params, problem.get());
    return problem;
  };

  std::copy(given, given + kNumErrorParams, params);
  LossSpec loss =
      ResolveLoss(options, dataset, terms, weights, dataset.robot, given);
  std::unique_ptr<ceres::Problem> problem = make_problem(loss);
  std::vector<Minimum> minima;
  minima.push_back(
      SolveFrom(given, solver, options.verbosity, params, problem.get()));
  // Variance components: with more than one noise group and an unknown std
  // the relative weights move the optimum, so the unknown stds are
  // re-estimated from the residuals and the problem re-solved until they
  // settle. (One group alone: its scale does not move the optimum, and
  // sigma2 below scales the covariance.)
  double redundancy[kNumNoiseGroups] = {0.0, 0.0, 0.0, 0.0};
  const bool variance_components =
      weights.AnyUnknown() && weights.NumPresent() > 1;
  if (variance_components) {
    for (int pass = 0; pass < kMaxVarianceComponentPasses; ++pass) {
      const Minimum previous = minima.back();
      std::copy(previous.params, previous.params + kNumErrorParams, params);
      const double change = ReestimateNoiseGroups(terms,
                                                  dataset.robot,
                                                  previous.params,
                                                  problem.get(),
                                                  &weights,
                                                  redundancy);
      loss =
          ResolveLoss(options, dataset, terms, weights, dataset.robot, given);
      problem = make_problem(loss);
      minima.back() = SolveFrom(
          previous.params, solver, options.verbosity, params, problem.get());
      if (change < kVarianceComponentTolerance) break;
    }
  }
  {
    std::copy(given, given + kNumErrorParams, params);
    double cost = 0.0;
    problem->Evaluate(
        ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
    out.initial_cost = cost;
  }
  out.num_starts = 1;

  if (options.start_strategy == StartStrategy::kGlobal) {
    double step_b = 1.0, step_d = 1.0;
    const std::vector<GridMinimum> grid = ScreenGrid(terms,
                                                     weights,
                                                     loss,
                                                     dataset.robot,
                                                     box,
                                                     given,
                                                     &step_b,
                                                     &step_d,
                                                     &out.grid_points);
    int solved = 0;
    for (const GridMinimum& g : grid) {
      if (solved >= kMaxGridStarts) break;
      bool near_known = false;
      for (const Minimum& m : minima) {
        if (std::abs(m.params[kWheelbaseRatio] - g.e_b) <= 1.5 * step_b &&
            std::abs(m.params[kDiameterRatio] - g.e_d) <= 1.5 * step_d) {
          near_known = true;
          break;
        }
      }
      if (near_known) continue;
      const double grid_start[kNumErrorParams] = {g.e_b, g.e_d, given[kScale]};
      const Minimum found = SolveFrom(
          grid_start, solver, options.verbosity, params, problem.get());
      ++solved;
      ++out.num_starts;
      bool known = false;
      for (const Minimum& m : minima) known |= SameMinimum(m, found);
      if (!known) minima.push_back(found);
    }
  }

  std::sort(minima.begin(),
            minima.end(),
            [](const Minimum& a, const Minimum& b) { return a.cost < b.cost; });
  // Keep only distinct minima.
  std::vector<Minimum> distinct;
  for (const Minimum& m : minima) {
    bool known = false;
    for (const Minimum& d : distinct) known |= SameMinimum(d, m);
    if (!known) distinct.push_back(m);
  }
  const Minimum& best = distinct.front();
  std::copy(best.params, best.params + kNumErrorParams, params);
  out.e_b = best.params[kWheelbaseRatio];
  out.e_d = best.params[kDiameterRatio];
  out.e_s = best.params[kScale];
  out.final_cost = best.cost;
  out.iterations = best.iterations;
  out.termination = best.termination;
  out.message = best.message;
  out.corrected = ApplyErrors(dataset.robot, {out.e_b, out.e_d, out.e_s});

  const int dof = out.num_residuals - num_parameters;
  out.noise_estimated = !weights.noise_known;
  // Every present group unknown: the common scale of the weights is free and
  // is the residual variance (~1 after the variance components). A known
  // group fixes it at 1.
  if (out.noise_estimated && weights.AllUnknown()) {
    out.sigma2 = dof > 0 ? 2.0 * best.cost / dof : 0.0;
  }
  std::string no_redundancy;
  if (variance_components) {
    for (int g = 0; g < kNumNoiseGroups; ++g) {
      if (weights.present[g] && !weights.known[g] &&
          !(redundancy[g] > kMinGroupRedundancy)) {
        char buffer[200];
        std::snprintf(buffer,
                      sizeof(buffer),
                      "the %s residuals have redundancy %.3g (< %.3g): their "
                      "noise cannot be estimated",
                      kNoiseGroupNames[g],
                      redundancy[g],
                      kMinGroupRedundancy);
        no_redundancy = buffer;
        if (g == kEndYaw) no_redundancy += "; give measurement.yaw_std_rad";
        if (g == kEndPosition) {
          no_redundancy += "; give measurement.position_std_m";
        }
        break;
      }
    }
  }

  out.usable = true;
  if (best.termination != ceres::CONVERGENCE) {
    out.usable = false;
    out.reason = "the solver did not converge: " + best.message;
  } else if (const std::string bound =
                 ActiveBound(best.params, box, terms.estimate_scale);
             !bound.empty()) {
    out.usable = false;
    out.reason = "the optimum lies on the bound " + bound +
                 " of the parameter box: plausible parameters do not explain "
                 "the data (widen the box with --e_b_min ... only if the robot "
                 "really is that far off)";
  } else if (out.noise_estimated && dof <= 0) {
    out.usable = false;
    out.reason =
        "as many residuals as parameters: the noise cannot be estimated; give "
        "measurement.position_std_m";
  } else if (!no_redundancy.empty()) {
    out.usable = false;
    out.reason = no_redundancy;
  }

  // Singularity: J^T J in the tangent space at the answer.
  const Eigen::MatrixXd jacobian = WhitenedJacobian(problem.get());
  const Eigen::MatrixXd information = jacobian.transpose() * jacobian;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  const double max_eigen = eigen.eigenvalues().maxCoeff();
  const double min_eigen = eigen.eigenvalues().minCoeff();
  if (!(max_eigen > 0.0) || min_eigen < kMinReciprocalCondition * max_eigen) {
    out.usable = false;
    out.reason = "singular problem: J^T J has reciprocal condition number " +
                 std::to_string(max_eigen > 0.0 ? min_eigen / max_eigen : 0.0);
  } else {
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance covariance(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {params, params}};
    Eigen::Matrix<double, kNumErrorParams, kNumErrorParams, Eigen::RowMajor> c;
    if (covariance.Compute(blocks, problem.get()) &&
        covariance.GetCovarianceBlockInTangentSpace(params, params, c.data())) {
      // The tangent block is num_parameters x num_parameters, row-major.
      Eigen::Map<
          const Eigen::
              Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
          tangent(c.data(), num_parameters, num_parameters);
      out.covariance = out.sigma2 * Eigen::MatrixXd(tangent);
      out.e_b_std = std::sqrt(out.covariance(0, 0));
      out.e_d_std = std::sqrt(out.covariance(1, 1));
      if (terms.estimate_scale) out.e_s_std = std::sqrt(out.covariance(2, 2));
      // A 2-sigma interval wider than the whole plausible box: the data do
      // not determine the parameter.
      const struct {
        const char* name;
        double std, width;
      } spreads[] = {{"E_b", out.e_b_std, box.e_b_max - box.e_b_min},
                     {"E_d", out.e_d_std, box.e_d_max - box.e_d_min},
                     {"E_s", out.e_s_std, box.e_s_max - box.e_s_min}};
      for (int i = 0; i < num_parameters && out.usable; ++i) {
        if (4.0 * spreads[i].std > spreads[i].width) {
          out.usable = false;
          char buffer[200];
          std::snprintf(buffer,
                        sizeof(buffer),
                        "%s is not determined: its std %.3g is more than a "
                        "quarter of the parameter box (%.3g wide)",
                        spreads[i].name,
                        spreads[i].std,
                        spreads[i].width);
          out.reason = buffer;
        }
      }
    } else {
      out.usable = false;
      out.reason = "singular problem: ceres::Covariance failed";
    }
  }

  // Ambiguity: the lowest other minimum that is distinct also in units of
  // the uncertainty (a flat valley can stop two solves a few 1e-6 apart).
  const Minimum* runner_up = nullptr;
  for (size_t k = 1; k < distinct.size() && runner_up == nullptr; ++k) {
    if (out.usable) {
      Eigen::VectorXd d(num_parameters);
      for (int i = 0; i < num_parameters; ++i) {
        d(i) = distinct[k].params[i] - best.params[i];
      }
      if (d.dot(out.covariance.ldlt().solve(d)) < kSameMinimumMahalanobis2) {
        continue;
      }
    }
    runner_up = &distinct[k];
  }
  if (runner_up != nullptr) {
    const Minimum& second = *runner_up;
    out.has_runner_up = true;
    out.runner_up = {second.params[kWheelbaseRatio],
                     second.params[kDiameterRatio],
                     second.params[kScale],
                     second.cost};
    const double delta = second.cost - best.cost;
    const double chi2 =
        out.sigma2 > 0.0
            ? 2.0 * delta / out.sigma2
            : (delta > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    bool outside_confidence = true;
    if (out.usable) {
      Eigen::VectorXd d(num_parameters);
      for (int i = 0; i < num_parameters; ++i) {
        d(i) = second.params[i] - best.params[i];
      }
      const double mahalanobis2 = d.dot(out.covariance.ldlt().solve(d));
      outside_confidence = mahalanobis2 > kChi2Quantile95[num_parameters];
    }
    out.ambiguous =
        chi2 < kChi2Quantile95[num_parameters] && outside_confidence;
  }
  if (options.verbosity >= 1) VLOG(1) << out.BriefReport();
  *result = std::move(out);
  return true;
}

}  // namespace odocal
