// Test-track design for UMBmark calibration: a Monte Carlo study of how well
// each calibration method recovers E_b and E_d on squares of several sides
// under a given non-systematic noise, the Cramer-Rao bound of (E_b, E_d) for
// each side, and the side that calibrates a validation square best.
//
// Units & frames: SI units (m, rad, s). Squares follow CONVENTIONS §4 (each
// run starts at the origin of its frame heading +x; CW in y <= 0, CCW in
// y >= 0). E_b = b_actual / b_n, E_d = D_R / D_L (types.h).
//
// The model of one (side, trial) pair (CONVENTIONS §7):
//   * runs_per_direction CW and as many CCW squares are simulated with
//     SimulateUmbmark: counts commanded from the nominal robot, truth from
//     the actual robot (with slip when slip_std > 0), measured final position
//     = true final position + N(0, sigma(L)^2) per axis, sigma(L) from the
//     noise model. The final yaw is not measured.
//   * every method estimates (E_b, E_d) from that dataset.
//   * validation: the controller drives a noise-free square of side
//     validation_side_m using the CORRECTED parameters to command counts
//     (CommandedSquareCounts(corrected, ...)); the true robot integrates those
//     counts; the validation error of a direction is the distance of the true
//     final position from the origin. validation_error_m is the mean over
//     trials of (error_cw + error_ccw) / 2.
// Every (side, trial) pair draws from its own std::mt19937_64 whose seed is
// derived from (seed, side_m, trial) alone, and the statistics are reduced in
// trial order, so the result is identical for any number of jobs.
#ifndef ODOCAL_TRACK_DESIGN_H_
#define ODOCAL_TRACK_DESIGN_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "odocal/types.h"

namespace odocal {

// Standard deviation of the measured final position, per axis, as a function
// of the square side L.
struct NoiseModel {
  enum class Type {
    kPaper,   // Table 1 of the paper (CONVENTIONS §7), interpolated as kTable.
    kLinear,  // sigma = std_per_m * L.
    kTable,   // 'table' interpolated (see EndpointStdM).
  };
  Type type = Type::kPaper;
  double std_per_m = 0.0;  // kLinear: metres of std per metre of side.
  // kTable: (side_m, std_m) points, sides strictly increasing and positive,
  // stds >= 0. kPaper fills it with Table 1.
  std::vector<std::pair<double, double>> table;
  // The spec it was parsed from ("paper", "linear:0.05", "table:FILE").
  std::string spec = "paper";

  // Table models: linear interpolation between the points; proportional to L
  // outside them (sigma = sigma_first * L / L_first below the first point,
  // sigma_last * L / L_last above the last). A model that is not IsValid()
  // (a kTable without points) gives NaN.
  double EndpointStdM(double side_m) const;
  bool IsValid(std::string* error) const;
};

// The paper's Table 1: 1 m 5.7 cm, 2 m 12.2 cm, 3 m 22.9 cm, 4 m 29.3 cm.
NoiseModel PaperNoiseModel();

// Parses "paper", "linear:STD_PER_M" (a finite number >= 0) or "table:FILE".
// FILE is a CSV with the header "side_m,std_m" and one point per line
// (blank lines and lines starting with '#' are skipped). Errors name the
// file and the line.
bool ParseNoiseModel(const std::string& spec,
                     NoiseModel* model,
                     std::string* error);

struct DesignOptions {
  RobotParams robot;  // Nominal robot; must be set (PaperRobot()).
  double speed_mps = 0.2;
  double dt_s = 0.1;
  // Candidate square sides, each positive, no repeats. Reported in this
  // order.
  std::vector<double> sides_m = {0.5, 1.0, 2.0, 3.0, 4.0};
  int runs_per_direction = 5;
  // True systematic errors (E_s = 1: the square cannot observe it) and how
  // E_d splits between the wheels. Default: the paper's Fig. 5 condition.
  ErrorParams errors = {0.96, 0.98, 1.0};
  DiameterModel diameter_model = DiameterModel::kAvg;
  NoiseModel noise;       // Final-position noise; Table 1 by default.
  double slip_std = 0.0;  // Per-sample multiplicative wheel slip.
  int trials = 400;       // Monte Carlo trials per side.
  uint64_t seed = 1;
  // Methods to evaluate; empty: KnownMethodNames() of methods.h.
  std::vector<std::string> methods;
  double validation_side_m = 4.0;
  int jobs = 1;  // Worker threads; the result does not depend on it.

  bool IsValid(std::string* error) const;
};

// The Cramer-Rao bound of (E_b, E_d) for one square side: the Fisher
// information F = J^T J / sigma^2, J the Jacobian of the predicted final
// positions (x and y of each of the 2 runs_per_direction runs, integrated
// from the commanded counts with WheelScalesFromErrors) with respect to
// (E_b, E_d) at the truth, sigma the per-axis endpoint std. The truth is the
// actual robot expressed in the avg parameterisation (E_b, E_d, E_s);
// E_s is held at its true value. Rows and columns are (E_b, E_d).
struct CramerRaoBound {
  Eigen::Matrix2d fisher = Eigen::Matrix2d::Zero();      // F, 1/unit^2.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // F^-1.
  double e_b_std = 0.0;  // sqrt(covariance(0, 0)); 0 when sigma = 0.
  double e_d_std = 0.0;  // sqrt(covariance(1, 1)).
};

// Fails when the inputs are invalid (non-positive robot, truth, side, runs,
// speed or dt; negative or non-finite endpoint std) or F is singular (its
// reciprocal condition number is below 1e-12). endpoint_std_m = 0 gives a
// zero bound (and a zero Fisher matrix: information is unbounded).
bool ComputeCramerRaoBound(const RobotParams& nominal,
                           const ErrorParams& truth,
                           DiameterModel diameter_model,
                           double side_m,
                           int runs_per_direction,
                           double speed_mps,
                           double dt_s,
                           double endpoint_std_m,
                           CramerRaoBound* bound,
                           std::string* error);

// The noise-free validation errors (distance of the true final position from
// the origin) of a square of side 'side_m' driven by a controller that uses
// 'controller' to command counts, on the actual robot that 'truth' and
// 'diameter_model' make of 'nominal'.
struct ValidationError {
  double cw_m = 0.0;
  double ccw_m = 0.0;
  double MeanM() const { return 0.5 * (cw_m + ccw_m); }
};

// Fails when a robot, the truth, the side, the speed or dt is not positive
// and finite.
bool ComputeValidationError(const RobotParams& nominal,
                            const ErrorParams& truth,
                            DiameterModel diameter_model,
                            const RobotParams& controller,
                            double side_m,
                            double speed_mps,
                            double dt_s,
                            ValidationError* validation,
                            std::string* error);

// Monte Carlo statistics of one method on one side, over the trials in which
// the method succeeded.
struct MethodStats {
  std::string method;
  int failures = 0;  // Trials in which the method returned an error.
  double e_b_rmse = 0.0;
  double e_d_rmse = 0.0;
  double e_b_bias = 0.0;  // Mean of (estimate - truth).
  double e_d_bias = 0.0;
  double validation_error_m = 0.0;  // Mean over trials of (cw + ccw) / 2.
  double validation_error_cw_m = 0.0;
  double validation_error_ccw_m = 0.0;
  std::string first_failure;  // The first failing trial's message.

  bool HasStats(int trials) const { return failures < trials; }
};

struct SideResult {
  double side_m = 0.0;
  double endpoint_std_m = 0.0;
  CramerRaoBound crlb;
  std::vector<MethodStats> methods;  // In DesignResult::methods order.
};

struct DesignResult {
  int trials = 0;
  double validation_side_m = 0.0;
  std::vector<std::string> methods;
  std::vector<SideResult> sides;  // In DesignOptions::sides_m order.
  // Per method, the side with the smallest validation_error_m (ties: the
  // smaller side); methods that failed in every trial of every side are
  // absent. In 'methods' order.
  std::vector<std::pair<std::string, double>> recommended;
  // The validation square driven with the nominal parameters.
  ValidationError uncalibrated;
};

// Fills 'recommended' from 'sides' (see DesignResult::recommended). A side
// without stats for a method (side.methods shorter than 'methods') does not
// count for that method.
std::vector<std::pair<std::string, double>> RecommendSides(
    const std::vector<std::string>& methods,
    const std::vector<SideResult>& sides,
    int trials);

// Called on the calling thread of DesignTrack with the number of finished
// (side, trial) pairs and the total, once per pair, in order.
using DesignProgress = std::function<void(int done, int total)>;

// Runs the study of 'options'. Returns false and fills 'error' when the
// options are invalid or a Cramer-Rao bound cannot be computed. A method
// failing in some trials is not an error: MethodStats::failures counts them.
bool DesignTrack(const DesignOptions& options,
                 DesignResult* result,
                 std::string* error,
                 const DesignProgress& progress = nullptr);

// The result as JSON, format "odocal-design/1" (docs/track_design.md). No
// trailing newline.
std::string DesignResultToJson(const DesignResult& result,
                               const DesignOptions& options);

// A self-contained SVG: validation error and E_b / E_d RMSE (with the CRLB)
// against the side, one line per method.
std::string DesignReportSvg(const DesignResult& result);

// The result as a text table: per side the CRLB and one line per method
// (RMSE, bias, validation error, failures), then the uncalibrated validation
// error and the recommended sides. Ends with a newline.
std::string FormatDesignTable(const DesignResult& result);

// One line per (side, method) that failed in some trials: how often and the
// first failure's message. No trailing newlines.
std::vector<std::string> DesignFailureWarnings(const DesignResult& result);

}  // namespace odocal

#endif  // ODOCAL_TRACK_DESIGN_H_
