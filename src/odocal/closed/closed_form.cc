#include "odocal/closed_form.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "glog/logging.h"
#include "odocal/closed/run_arcs.h"
#include "odocal/core/odometry_arcs.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

// alpha and beta of one form before E_b and E_d are derived from them.
struct AlphaBeta {
  double alpha_rad;
  double beta_rad;
};

// UMBmark x form (CONVENTIONS §5).
AlphaBeta UmbmarkX(const ReturnErrors& e, double side_m) {
  return {(e.x_cw_m + e.x_ccw_m) / (-4.0 * side_m),
          (e.x_cw_m - e.x_ccw_m) / (-4.0 * side_m)};
}

// UMBmark y form (CONVENTIONS §5).
AlphaBeta UmbmarkY(const ReturnErrors& e, double side_m) {
  return {(e.y_cw_m - e.y_ccw_m) / (-4.0 * side_m),
          (e.y_cw_m + e.y_ccw_m) / (-4.0 * side_m)};
}

// The paper's coupled equations: the UMBmark alpha plus
// pi b_n (x_cw - x_ccw) / (16 L^2) (Eq. 1) or pi b_n (y_cw + y_ccw) / (16 L^2)
// (Eq. 2); beta as in UMBmark's form of the same axis.
AlphaBeta CoupledX(const ReturnErrors& e, double side_m, double wheelbase_m) {
  AlphaBeta ab = UmbmarkX(e, side_m);
  ab.alpha_rad +=
      M_PI * wheelbase_m * (e.x_cw_m - e.x_ccw_m) / (16.0 * side_m * side_m);
  return ab;
}

AlphaBeta CoupledY(const ReturnErrors& e, double side_m, double wheelbase_m) {
  AlphaBeta ab = UmbmarkY(e, side_m);
  ab.alpha_rad +=
      M_PI * wheelbase_m * (e.y_cw_m + e.y_ccw_m) / (16.0 * side_m * side_m);
  return ab;
}

AlphaBeta Mean(const AlphaBeta& a, const AlphaBeta& b) {
  return {0.5 * (a.alpha_rad + b.alpha_rad), 0.5 * (a.beta_rad + b.beta_rad)};
}

std::string Num(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// alpha and beta of 'method' (CONVENTIONS §5).
AlphaBeta ComputeAlphaBeta(ClosedFormMethod method,
                           const ReturnErrors& errors,
                           double side_m,
                           double b_n) {
  switch (method) {
    case ClosedFormMethod::kUmbmark:
      return UmbmarkX(errors, side_m);
    case ClosedFormMethod::kUmbmarkY:
      return UmbmarkY(errors, side_m);
    case ClosedFormMethod::kUmbmarkXy:
      return Mean(UmbmarkX(errors, side_m), UmbmarkY(errors, side_m));
    case ClosedFormMethod::kCoupled:
      return CoupledX(errors, side_m, b_n);
    case ClosedFormMethod::kCoupledY:
      return CoupledY(errors, side_m, b_n);
    case ClosedFormMethod::kCoupledXy:
      return Mean(CoupledX(errors, side_m, b_n), CoupledY(errors, side_m, b_n));
  }
  return {0.0, 0.0};
}

// The curvature radius of a straight side from beta, and E_d from it
// (CONVENTIONS §5): R = (L/2) / sin(beta/2), E_d = (R + b/2) / (R - b/2).
// Returns "" or why no positive E_d explains beta.
std::string DiameterRatioFromBeta(double beta_rad,
                                  double side_m,
                                  double b_n,
                                  ClosedFormEstimate* out) {
  if (beta_rad == 0.0) {
    // A straight side is straight: no curvature, equal wheels.
    out->radius_m = std::numeric_limits<double>::infinity();
    out->e_d = 1.0;
    return "";
  }
  const double sin_half_beta = std::sin(0.5 * beta_rad);
  if (sin_half_beta == 0.0) {
    // beta a non-zero multiple of 2 pi: a full circle per side.
    return "beta = " + Num(beta_rad) + " rad is a multiple of 2 pi";
  }
  out->radius_m = (0.5 * side_m) / sin_half_beta;
  if (std::abs(out->radius_m) <= 0.5 * b_n) {
    return "curvature radius |R| = " + Num(std::abs(out->radius_m)) +
           " m <= b/2 = " + Num(0.5 * b_n) + " m (beta = " + Num(beta_rad) +
           " rad): no positive E_d explains it";
  }
  out->e_d = (out->radius_m + 0.5 * b_n) / (out->radius_m - 0.5 * b_n);
  return "";
}

// A UMBmark square run (CW or CCW), not a general trajectory.
bool IsSquareRun(const DatasetRun& run) {
  return run.direction == Direction::kCw || run.direction == Direction::kCcw;
}

}  // namespace

bool ComputeReturnErrors(const Dataset& dataset,
                         ReturnErrors* errors,
                         std::string* error) {
  return ComputeReturnErrors(dataset, dataset.robot, errors, error);
}

bool ComputeReturnErrors(const Dataset& dataset,
                         const RobotParams& odometry_robot,
                         ReturnErrors* errors,
                         std::string* error) {
  return internal::ComputeReturnErrors(
      dataset, nullptr, odometry_robot, errors, error);
}

namespace internal {

RunArcs MakeRunArcs(const Dataset& dataset) {
  RunArcs arcs;
  arcs.of_run.resize(dataset.runs.size());
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    const DatasetRun& run = dataset.runs[i];
    if (!IsSquareRun(run) || !run.has_end) continue;
    std::vector<EncoderSample> commanded;
    const std::vector<EncoderSample>* counts =
        RunCounts(dataset, run, &commanded, nullptr);
    if (counts != nullptr) arcs.of_run[i] = OdometryArcs(*counts);
  }
  return arcs;
}

bool ComputeReturnErrors(const Dataset& dataset,
                         const RunArcs* arcs,
                         const RobotParams& odometry_robot,
                         ReturnErrors* errors,
                         std::string* error) {
  CHECK(errors != nullptr) << "ComputeReturnErrors: null output";
  CHECK(arcs == nullptr || arcs->of_run.size() == dataset.runs.size())
      << "ComputeReturnErrors: arcs of another dataset";
  std::string robot_error;
  if (!dataset.robot.IsValid(&robot_error)) {
    return Fail(error, "robot: " + robot_error);
  }
  if (!odometry_robot.IsValid(&robot_error)) {
    return Fail(error, "odometry robot: " + robot_error);
  }
  ReturnErrors out;
  out.runs.reserve(dataset.runs.size());
  double sum_x_cw = 0.0, sum_y_cw = 0.0, sum_x_ccw = 0.0, sum_y_ccw = 0.0;
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    const DatasetRun& run = dataset.runs[i];
    if (!IsSquareRun(run)) continue;
    if (!run.has_end) {
      return Fail(error, "run " + run.id + ": no measured end pose");
    }
    Pose2 odometry_end;
    if (arcs != nullptr && arcs->of_run[i]) {
      odometry_end = IntegrateOdometryArcs(odometry_robot, *arcs->of_run[i]);
    } else {
      // A run without a log drove the commanded square exactly in encoder
      // space (CONTRACT, CONVENTIONS §6-7).
      std::vector<EncoderSample> commanded;
      const std::vector<EncoderSample>* counts =
          RunCounts(dataset, run, &commanded, error);
      if (counts == nullptr) return false;
      odometry_end = IntegrateOdometry(odometry_robot, *counts);
    }
    RunReturnError run_error;
    run_error.id = run.id;
    run_error.direction = run.direction;
    run_error.x_m = run.end.x_m - odometry_end.x_m;
    run_error.y_m = run.end.y_m - odometry_end.y_m;
    if (!std::isfinite(run_error.x_m) || !std::isfinite(run_error.y_m)) {
      return Fail(error, "run " + run.id + ": return error is not finite");
    }
    if (run.direction == Direction::kCw) {
      ++out.num_cw;
      sum_x_cw += run_error.x_m;
      sum_y_cw += run_error.y_m;
    } else {
      ++out.num_ccw;
      sum_x_ccw += run_error.x_m;
      sum_y_ccw += run_error.y_m;
    }
    out.runs.push_back(std::move(run_error));
  }
  if (out.num_cw == 0) return Fail(error, "no CW runs (UMBmark needs both)");
  if (out.num_ccw == 0) return Fail(error, "no CCW runs (UMBmark needs both)");
  out.x_cw_m = sum_x_cw / out.num_cw;
  out.y_cw_m = sum_y_cw / out.num_cw;
  out.x_ccw_m = sum_x_ccw / out.num_ccw;
  out.y_ccw_m = sum_y_ccw / out.num_ccw;
  *errors = std::move(out);
  return true;
}

}  // namespace internal

const char* ClosedFormMethodName(ClosedFormMethod method) {
  switch (method) {
    case ClosedFormMethod::kUmbmark:
      return "umbmark";
    case ClosedFormMethod::kUmbmarkY:
      return "umbmark_y";
    case ClosedFormMethod::kUmbmarkXy:
      return "umbmark_xy";
    case ClosedFormMethod::kCoupled:
      return "coupled";
    case ClosedFormMethod::kCoupledY:
      return "coupled_y";
    case ClosedFormMethod::kCoupledXy:
      return "coupled_xy";
  }
  return "umbmark";
}

bool ParseClosedFormMethod(const std::string& name, ClosedFormMethod* method) {
  for (ClosedFormMethod candidate : AllClosedFormMethods()) {
    if (name == ClosedFormMethodName(candidate)) {
      *method = candidate;
      return true;
    }
  }
  return false;
}

std::vector<ClosedFormMethod> AllClosedFormMethods() {
  return {ClosedFormMethod::kUmbmark,
          ClosedFormMethod::kUmbmarkY,
          ClosedFormMethod::kUmbmarkXy,
          ClosedFormMethod::kCoupled,
          ClosedFormMethod::kCoupledY,
          ClosedFormMethod::kCoupledXy};
}

bool EstimateClosedForm(ClosedFormMethod method,
                        const ReturnErrors& errors,
                        double side_m,
                        const RobotParams& nominal,
                        ClosedFormEstimate* estimate,
                        std::string* error) {
  const std::string name = ClosedFormMethodName(method);
  CHECK(estimate != nullptr) << "EstimateClosedForm: null output";
  if (errors.num_cw == 0) return Fail(error, name + ": no CW runs");
  if (errors.num_ccw == 0) return Fail(error, name + ": no CCW runs");
  if (!(side_m > 0.0) || !std::isfinite(side_m)) {
    return Fail(error, name + ": side_m must be a positive finite number");
  }
  std::string robot_error;
  if (!nominal.IsValid(&robot_error)) {
    return Fail(error, name + ": nominal robot: " + robot_error);
  }
  const double b_n = nominal.wheelbase_m;
  const AlphaBeta ab = ComputeAlphaBeta(method, errors, side_m, b_n);
  if (!std::isfinite(ab.alpha_rad) || !std::isfinite(ab.beta_rad)) {
    return Fail(error, name + ": return errors are not finite");
  }
  ClosedFormEstimate out;
  out.alpha_rad = ab.alpha_rad;
  out.beta_rad = ab.beta_rad;
  if (std::abs(ab.alpha_rad) >= 0.5 * M_PI) {
    out.reason = "|alpha| = " + Num(std::abs(ab.alpha_rad)) +
                 " rad >= pi/2: the return errors are too large for the "
                 "closed form (E_b would be undefined)";
  } else {
    out.e_b = (0.5 * M_PI) / (0.5 * M_PI - ab.alpha_rad);
    out.reason = DiameterRatioFromBeta(ab.beta_rad, side_m, b_n, &out);
  }
  if (out.reason.empty() &&
      (!std::isfinite(out.e_b) || !std::isfinite(out.e_d) || out.e_b <= 0.0 ||
       out.e_d <= 0.0)) {
    out.reason = "E_b or E_d is not a positive finite number";
  }
  if (!out.reason.empty()) {
    out.usable = false;
    out.e_b = 1.0;
    out.e_d = 1.0;
    out.radius_m = 0.0;
    out.corrected = nominal;
    *estimate = std::move(out);
    return true;
  }
  ErrorParams corrected_errors;
  corrected_errors.e_b = out.e_b;
  corrected_errors.e_d = out.e_d;
  out.corrected = ApplyErrors(nominal, corrected_errors, DiameterModel::kAvg);
  *estimate = std::move(out);
  return true;
}

double CentreOfGravity::RadiusM() const { return std::hypot(x_m, y_m); }

SystematicErrorMeasure MeasureFromReturnErrors(const ReturnErrors& errors) {
  SystematicErrorMeasure measure;
  measure.cw = {errors.x_cw_m, errors.y_cw_m};
  measure.ccw = {errors.x_ccw_m, errors.y_ccw_m};
  measure.e_max_syst_m = std::max(measure.cw.RadiusM(), measure.ccw.RadiusM());
  return measure;
}

}  // namespace odocal
