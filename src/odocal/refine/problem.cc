#include "odocal/refine/problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "glog/logging.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/refine/stopping_rule.h"

namespace odocal::internal {
namespace {

// Floor of the automatic loss scale's std (noise-free data).
constexpr double kMinLossStd_m = 1e-12;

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

SegmentPoseMeasurement Measurement(const Pose2& measured_T_b0_b1,
                                   bool use_yaw,
                                   double position_std_m,
                                   double yaw_std_rad) {
  SegmentPoseMeasurement measurement;
  // The stds come from validated options, datasets or re-estimation (floored
  // at kMinStd): a failure is a programmer error.
  CHECK(MakeSegmentPoseMeasurement(
      measured_T_b0_b1, use_yaw, position_std_m, yaw_std_rad, &measurement))
      << "position_std_m " << position_std_m << ", yaw_std_rad " << yaw_std_rad;
  return measurement;
}

void SetBounds(const ParameterBox& box,
               bool estimate_scale,
               double* params,
               ceres::Problem* problem) {
  problem->SetParameterLowerBound(params, kWheelbaseRatio, box.e_b_min);
  problem->SetParameterUpperBound(params, kWheelbaseRatio, box.e_b_max);
  problem->SetParameterLowerBound(params, kDiameterRatio, box.e_d_min);
  problem->SetParameterUpperBound(params, kDiameterRatio, box.e_d_max);
  if (estimate_scale) {
    problem->SetParameterLowerBound(params, kScale, box.e_s_min);
    problem->SetParameterUpperBound(params, kScale, box.e_s_max);
  } else {
    // A closed square does not observe the mean wheel scale (CONVENTIONS §3).
    problem->SetManifold(params,
                         new ceres::SubsetManifold(kNumErrorParams, {kScale}));
  }
}

void SetMarkerOffsetBounds(const SensorMountBox& box,
                           double* marker_offset,
                           ceres::Problem* problem) {
  const double limits[kNumMarkerOffsetParams] = {
      box.max_lever_arm_m, box.max_lever_arm_m, box.max_yaw_rad};
  for (int i = 0; i < kNumMarkerOffsetParams; ++i) {
    problem->SetParameterLowerBound(marker_offset, i, -limits[i]);
    problem->SetParameterUpperBound(marker_offset, i, limits[i]);
  }
}

double Clamp(double value, double lo, double hi) {
  return std::min(hi, std::max(lo, value));
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

}  // namespace

int NumErrorParameters(const SolveMode& mode) {
  return mode.estimate_scale ? 3 : 2;
}

int NumEstimatedParameters(const SolveMode& mode) {
  return NumErrorParameters(mode) +
         (mode.estimate_sensor_mount ? kNumMarkerOffsetParams : 0);
}

RefinementProblem::RefinementProblem(const Terms& terms,
                                     const SolveMode& mode,
                                     const Weights& weights,
                                     const LossSpec& loss,
                                     const RobotParams& nominal,
                                     const ParameterBox& box,
                                     double* params)
    : predictions_(
          std::make_unique<SegmentPredictions>(terms.logs, nominal, params)),
      screen_logs_(terms.logs, nominal),
      params_(params) {
  ceres::Problem::Options options;
  options.evaluation_callback = predictions_.get();
  problem_ = std::make_unique<ceres::Problem>(options);
  raw_problem_ = std::make_unique<ceres::Problem>(options);
  const auto add = [&](int log,
                       const Pose2& measured_T_b0_b1,
                       bool use_yaw,
                       double position_std_m,
                       double yaw_std_rad,
                       double loss_scale,
                       bool through_marker_offset) {
    const SegmentPrediction* prediction = predictions_->prediction(log);
    ScreenBlock block;
    block.log = log;
    block.measurement =
        Measurement(measured_T_b0_b1, use_yaw, position_std_m, yaw_std_rad);
    ceres::LossFunction* loss_function = MakeLoss(loss.type, loss_scale);
    block.loss = loss_function;
    // The grid screen evaluates every block at a zero marker offset, where
    // the offset's conjugation is the identity (SolveFrom starts from zero).
    screen_blocks_.push_back(block);
    ceres::CostFunction* cost =
        new SharedSegmentPoseCostFunction(prediction, block.measurement);
    ceres::CostFunction* raw_cost = new SharedSegmentPoseCostFunction(
        prediction, Measurement(measured_T_b0_b1, use_yaw, 1.0, 1.0));
    if (!through_marker_offset) {
      problem_->AddResidualBlock(cost, loss_function, params);
      raw_problem_->AddResidualBlock(raw_cost, nullptr, params);
      return;
    }
    // measured_T_b0_b1 is the marker motion T_m0_m1 here.
    problem_->AddResidualBlock(
        new MarkerOffsetSegmentCostFunction(
            cost, measured_T_b0_b1, 1.0 / position_std_m),
        loss_function,
        params,
        marker_offset_);
    raw_problem_->AddResidualBlock(
        new MarkerOffsetSegmentCostFunction(raw_cost, measured_T_b0_b1, 1.0),
        nullptr,
        params,
        marker_offset_);
  };
  for (const EndTerm& term : terms.end_terms) {
    add(term.log,
        term.measured_T_o_b,
        term.use_yaw,
        weights.end_position_std_m,
        weights.end_yaw_std_rad,
        loss.end_scale,
        /*through_marker_offset=*/false);
  }
  for (const SegmentTerm& term : terms.segments) {
    add(term.log,
        term.measured_T_b0_b1,
        /*use_yaw=*/true,
        weights.segment_position_std_m,
        weights.segment_yaw_std_rad,
        loss.segment_scale,
        mode.estimate_sensor_mount);
  }
  SetBounds(box, mode.estimate_scale, params, problem_.get());
  has_marker_offset_ = mode.estimate_sensor_mount && !terms.segments.empty();
  if (has_marker_offset_) {
    SetMarkerOffsetBounds(mode.mount_box, marker_offset_, problem_.get());
  }
}

bool RefinementProblem::EvaluateCost(double* cost) {
  return problem_->Evaluate(
      ceres::Problem::EvaluateOptions(), cost, nullptr, nullptr, nullptr);
}

bool RefinementProblem::ScreenCost(const double* at, double* cost) {
  predictions_->IntegrateValues(at, &screen_poses_);
  *cost = ScreenCostOf(screen_poses_.data(), nullptr, nullptr);
  return std::isfinite(*cost);
}

void RefinementProblem::ScreenCostsWithBound(
    const std::vector<const double*>& points,
    std::vector<double>* costs,
    std::vector<double>* bounds) {
  screen_logs_.Integrate(points, &screen_poses_, &screen_bounds_m_);
  const size_t num_logs = predictions_->num_logs();
  costs->resize(points.size());
  bounds->resize(points.size());
  for (size_t p = 0; p < points.size(); ++p) {
    double& cost = (*costs)[p];
    cost = ScreenCostOf(&screen_poses_[p * num_logs],
                        &screen_bounds_m_[p * num_logs],
                        &(*bounds)[p]);
    if (!std::isfinite(cost)) cost = std::numeric_limits<double>::quiet_NaN();
  }
}

double RefinementProblem::ScreenCostOf(const Pose2T<double>* poses,
                                       const double* bounds_m,
                                       double* bound) const {
  // Rounding of either pass, relative to a block's cost, and the distance
  // to the yaw wrap under which the bound gives up.
  constexpr double kRoundingSlack = 1e-10;
  constexpr double kYawWrapMargin_rad = 1e-6;
  double total = 0.0;
  if (bound != nullptr) *bound = 0.0;
  for (const ScreenBlock& block : screen_blocks_) {
    const Pose2T<double>& pose = poses[size_t(block.log)];
    double residuals[3];
    ComputeSegmentPoseError(pose, block.measurement, residuals);
    double squared_norm = 0.0;
    for (int i = 0; i < block.measurement.num_residuals(); ++i) {
      squared_norm += residuals[i] * residuals[i];
    }
    // As ceres::ResidualBlock: 0.5 rho(|r|^2), rho(s) = s without a loss.
    double rho[3] = {squared_norm, 1.0, 0.0};
    if (block.loss != nullptr) block.loss->Evaluate(squared_norm, rho);
    total += 0.5 * rho[0];
    if (bound == nullptr) continue;
    // The position rows move by at most delta (whitened), the yaw row not
    // at all (the heading is exact): |r|^2 by 2 |r_xy| delta + delta^2, and
    // rho' <= 1 (Huber, Cauchy) passes that on to rho.
    const double delta = block.measurement.sqrt_information_position *
                         bounds_m[size_t(block.log)];
    const double r_xy = std::hypot(residuals[0], residuals[1]);
    *bound += 0.5 * (2.0 * r_xy * delta + delta * delta) +
              kRoundingSlack * (1.0 + 0.5 * rho[0]);
    if (block.measurement.use_yaw &&
        M_PI - std::abs(NormalizeAngle(
                   pose.yaw_rad - block.measurement.measured_T_b0_b1.yaw_rad)) <
            kYawWrapMargin_rad) {
      *bound = std::numeric_limits<double>::infinity();
    }
  }
  return total;
}

bool RefinementProblem::EvaluateRawResiduals(std::vector<double>* raw) {
  double cost = 0.0;
  return raw_problem_->Evaluate(
      ceres::Problem::EvaluateOptions(), &cost, raw, nullptr, nullptr);
}

bool RefinementProblem::EvaluateJacobian(Eigen::MatrixXd* jacobian) {
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem_->Evaluate(
          ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) {
    return false;
  }
  *jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) {
      (*jacobian)(row, crs.cols[k]) = crs.values[k];
    }
  }
  return true;
}

bool ResolveLoss(const RefinementOptions& options,
                 const Dataset& dataset,
                 const Terms& terms,
                 const SolveMode& mode,
                 const Weights& weights,
                 const double* start,
                 LossSpec* loss,
                 std::string* reason) {
  *loss = LossSpec();
  loss->type = options.loss;
  if (options.loss == LossType::kNone) return true;
  double scale_m = options.loss_scale_m;
  if (!(scale_m > 0.0)) {
    // Automatic: a multiple of the position noise (95 % efficiency at the
    // Gaussian: Huber 1.345 sigma, Cauchy 2.385 sigma).
    double sigma_m = 0.0;
    if (dataset.has_measurement && dataset.measurement.position_std_m > 0.0 &&
        terms.segments.empty()) {
      sigma_m = dataset.measurement.position_std_m;
    } else {
      double params[kNumErrorParams];
      std::copy(start, start + kNumErrorParams, params);
      RefinementProblem problem(
          terms, mode, weights, LossSpec(), dataset.robot, options.box, params);
      std::vector<double> raw;
      if (!problem.EvaluateRawResiduals(&raw)) {
        if (reason != nullptr) {
          *reason = "the residuals cannot be evaluated at the start";
        }
        return false;
      }
      const std::vector<int> groups = RowGroups(terms);
      std::vector<double> abs_errors;
      for (size_t i = 0; i < raw.size(); ++i) {
        if (groups[i] == kEndPosition || groups[i] == kSegmentPosition) {
          abs_errors.push_back(std::abs(raw[i]));
        }
      }
      sigma_m = 1.4826 * Median(abs_errors);
    }
    scale_m = (options.loss == LossType::kHuber ? 1.345 : 2.385) *
              std::max(sigma_m, kMinLossStd_m);
  }
  loss->end_scale = scale_m / weights.end_position_std_m;
  loss->segment_scale = scale_m / weights.segment_position_std_m;
  return true;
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

Minimum SolveFrom(const double* start,
                  const ceres::Solver::Options& solver,
                  int verbosity,
                  RefinementProblem* problem) {
  double* params = problem->params();
  std::copy(start, start + kNumErrorParams, params);
  std::fill_n(problem->marker_offset(), kNumMarkerOffsetParams, 0.0);
  double x_norm = 0.0;
  for (int i = 0; i < kNumErrorParams; ++i) x_norm += start[i] * start[i];
  StoppingRule rule(std::sqrt(x_norm));
  ceres::Solver::Options options = solver;
  options.callbacks.push_back(&rule);
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem->problem(), &summary);
  if (rule.stopped()) {
    summary.termination_type = ceres::CONVERGENCE;
    summary.message = rule.message();
  }
  if (verbosity >= 2) {
    VLOG(2) << summary.FullReport();
  } else if (verbosity >= 1) {
    VLOG(1) << "refinement from (" << start[0] << ", " << start[1] << ", "
            << start[2] << "): " << summary.BriefReport();
  }
  Minimum minimum;
  std::copy(params, params + kNumErrorParams, minimum.params);
  std::copy(problem->marker_offset(),
            problem->marker_offset() + kNumMarkerOffsetParams,
            minimum.marker_offset);
  minimum.cost = summary.final_cost;
  minimum.initial_cost = summary.initial_cost;
  minimum.iterations = int(summary.iterations.size()) - 1;
  minimum.termination = summary.termination_type;
  minimum.message = summary.message;
  return minimum;
}

RefinementState::RefinementState(const Dataset& dataset,
                                 const RefinementOptions& options,
                                 const Terms& terms,
                                 const SolveMode& mode,
                                 const ErrorParams& start)
    : dataset(dataset),
      options(options),
      terms(terms),
      mode(mode),
      solver(SolverOptions(options)),
      given{Clamp(start.e_b, options.box.e_b_min, options.box.e_b_max),
            Clamp(start.e_d, options.box.e_d_min, options.box.e_d_max),
            mode.estimate_scale
                ? Clamp(start.e_s, options.box.e_s_min, options.box.e_s_max)
                : start.e_s},
      weights(InitialWeights(dataset, terms)) {
  std::copy(given, given + kNumErrorParams, params);
}

int RefinementState::NumPasses() const {
  return replaced_passes + (problem ? problem->num_passes() : 0);
}

bool RefinementState::Rebuild(std::string* reason) {
  if (!ResolveLoss(
          options, dataset, terms, mode, weights, given, &loss, reason)) {
    return false;
  }
  if (problem) replaced_passes += problem->num_passes();
  problem.reset();
  problem = std::make_unique<RefinementProblem>(
      terms, mode, weights, loss, dataset.robot, options.box, params);
  ++num_builds;
  return true;
}

}  // namespace odocal::internal
