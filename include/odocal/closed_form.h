// Closed-form calibration from UMBmark return errors: Borenstein & Feng's
// UMBmark and the coupled equations of the seed paper (CONVENTIONS §4-5).
//
// Units & frames: metres, radians. Return errors are eps = p_measured -
// p_odometry (true final position minus the final position the odometry
// computes with the NOMINAL parameters), in each run's frame (x forward,
// y left, start heading +x).
#ifndef ODOCAL_CLOSED_FORM_H_
#define ODOCAL_CLOSED_FORM_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal {

// The return error of one run.
struct RunReturnError {
  std::string id;
  Direction direction = Direction::kNone;
  double x_m = 0.0;
  double y_m = 0.0;
};

// Per-run return errors and their centres of gravity per direction.
struct ReturnErrors {
  std::vector<RunReturnError> runs;
  int num_cw = 0;
  int num_ccw = 0;
  double x_cw_m = 0.0, y_cw_m = 0.0;    // Mean over CW runs.
  double x_ccw_m = 0.0, y_ccw_m = 0.0;  // Mean over CCW runs.
};

// Computes the return errors of every UMBmark run of 'dataset' (each needs a
// measured end). Returns false when a run has no end or no CW or no CCW run
// exists. 'errors' must not be null.
bool ComputeReturnErrors(const Dataset& dataset,
                         ReturnErrors* errors,
                         std::string* error);

// The same with each run's counts (its log, or the commanded square of
// dataset.robot: RunCounts) integrated by 'odometry_robot' instead of the
// nominal robot: the residual return errors after a correction (Borenstein's
// E_max,syst of the corrected robot).
bool ComputeReturnErrors(const Dataset& dataset,
                         const RobotParams& odometry_robot,
                         ReturnErrors* errors,
                         std::string* error);

// Centre of gravity of one direction's return errors (or of the residual
// errors after correction).
struct CentreOfGravity {
  double x_m = 0.0;
  double y_m = 0.0;
  // r = sqrt(x^2 + y^2).
  double RadiusM() const;
};

// Borenstein's measure of systematic odometry error: the larger of the two
// directions' centre-of-gravity distances, E_max,syst = max(r_cw, r_ccw).
struct SystematicErrorMeasure {
  CentreOfGravity cw;
  CentreOfGravity ccw;
  double e_max_syst_m = 0.0;
};

// The measure of 'errors' (their CW and CCW means).
SystematicErrorMeasure MeasureFromReturnErrors(const ReturnErrors& errors);

enum class ClosedFormMethod {
  kUmbmark,    // UMBmark, x form (what Borenstein and OptiOdom report).
  kUmbmarkY,   // UMBmark, y form.
  kUmbmarkXy,  // Mean of the x and y forms' alpha and beta.
  kCoupled,    // Coupled equations (paper Eq. 1), x form.
  kCoupledY,   // Coupled equations (paper Eq. 2), y form.
  kCoupledXy,  // Mean of the coupled x and y forms' alpha and beta.
};
// "umbmark", "umbmark_y", "umbmark_xy", "coupled", "coupled_y", "coupled_xy".
const char* ClosedFormMethodName(ClosedFormMethod method);
bool ParseClosedFormMethod(const std::string& name, ClosedFormMethod* method);
// All six, in the order above.
std::vector<ClosedFormMethod> AllClosedFormMethods();

struct ClosedFormEstimate {
  double alpha_rad = 0.0;  // Under-turn per 90-degree turn.
  double beta_rad = 0.0;   // Heading change over one straight side.
  double radius_m = 0.0;   // Curvature radius of a straight; inf if beta = 0.
  double e_b = 1.0;
  double e_d = 1.0;
  RobotParams corrected;  // b = E_b b_n; diameters from E_d (avg model).
  // False when the return errors admit no estimate (the error contract's
  // "cannot estimate", odocal.h): |alpha| >= pi/2 (E_b undefined), beta a
  // multiple of 2 pi or a curvature radius |R| <= b_n/2 (no positive E_d).
  // Then 'reason' says which, E_b = E_d = 1, 'corrected' is the nominal
  // robot, and alpha_rad, beta_rad hold what the return errors gave.
  bool usable = true;
  std::string reason;
};

// Estimates E_b and E_d with 'method' from return errors of squares of side
// 'side_m' driven with 'nominal'. Returns false with 'error' (may be null;
// "<method>: <what>") on invalid input: no CW or no CCW runs (return errors
// that ComputeReturnErrors cannot give), return errors that are not finite,
// a side_m that is not positive and finite, or an invalid nominal robot.
// Valid return errors that admit no estimate return true with
// estimate->usable = false and the reason (never NaN). 'estimate' must not
// be null.
bool EstimateClosedForm(ClosedFormMethod method,
                        const ReturnErrors& errors,
                        double side_m,
                        const RobotParams& nominal,
                        ClosedFormEstimate* estimate,
                        std::string* error);

}  // namespace odocal

#endif  // ODOCAL_CLOSED_FORM_H_
