// The calibration methods: the typed list of every method odocal knows, which
// of them a dataset supports, and one Estimate() that runs any of them. The
// part between the estimators (closed forms, refinement) and what uses them
// (calibrate and batch, track design).
//
// Units & frames: E_b = b_actual / b_n, E_d = D_R / D_L and E_s =
// D_a,actual / D_a,n are dimensionless (types.h); the corrected robot is in
// metres. Return errors are in each run's frame (closed_form.h).
#ifndef ODOCAL_METHODS_H_
#define ODOCAL_METHODS_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal {
namespace internal {
struct RunArcs;  // src/odocal/closed/run_arcs.h
}  // namespace internal

// Every method, in report order: the six closed forms, then the refinement.
enum class Method {
  kUmbmark,
  kUmbmarkY,
  kUmbmarkXy,
  kCoupled,
  kCoupledY,
  kCoupledXy,
  kRefined,
};

std::vector<Method> AllMethods();
// "umbmark", "umbmark_y", ..., "refined".
const char* MethodName(Method method);
bool ParseMethod(const std::string& name, Method* method);

// The names of AllMethods(), in report order.
std::vector<std::string> KnownMethodNames();
bool IsKnownMethod(const std::string& name);

// The methods 'dataset' can be calibrated with, in report order: the six
// closed forms need CW and CCW UMBmark runs with measured ends; the
// refinement needs those or, for trajectories, ground truth or measured ends.
std::vector<std::string> SupportedMethods(const Dataset& dataset);

// Parses a comma-separated method list ("umbmark,coupled"). Rejects unknown
// and repeated names and an empty list; fills 'error' (may be null) with
// what is wrong.
bool ParseMethodList(const std::string& list,
                     std::vector<std::string>* methods,
                     std::string* error);

// What the refinement adds to a MethodEstimate.
struct RefinementRecord {
  ErrorParams start;        // Where the solve started.
  RefinementResult result;  // E_s, stds, covariance, cost, solver verdict.
};

// One method's estimate. Every record carries E_b, E_d and the corrected
// robot; a closed form adds its record, the refinement its own.
struct MethodEstimate {
  std::string method;  // MethodName(): "umbmark", "coupled_y", ...
  // False when the method failed; 'reason' says why.
  bool usable = true;
  std::string reason;

  double e_b = 1.0;
  double e_d = 1.0;
  RobotParams corrected;  // b = E_b b_n; diameters from E_d (avg), E_s.

  // Closed forms: alpha, beta and R of CONVENTIONS §5.
  std::optional<ClosedFormEstimate> closed_form;
  // The refinement, when RefineCalibration ran (also when not usable).
  std::optional<RefinementRecord> refinement;

  // Borenstein's measure predicted after correction: each UMBmark run's
  // encoder log re-integrated with 'corrected', compared with its measured
  // end. Set by Calibrate (calibration.h) when the dataset has CW and CCW
  // runs and the estimate is usable.
  std::optional<SystematicErrorMeasure> after;

  // E_s when the method estimated it (a refinement with estimated_scale).
  std::optional<double> EstimatedScale() const;
};

// What every method of one dataset shares, computed once: the dataset's
// return errors, or why it has none, and each run's odometry arcs (opaque:
// the return errors after each method's correction integrate them instead
// of the samples).
struct MethodInputs {
  const Dataset* dataset = nullptr;
  std::optional<ReturnErrors> return_errors;
  std::string no_return_errors_reason;  // Set when return_errors is not.
  std::shared_ptr<const internal::RunArcs> run_arcs;
};
MethodInputs PrepareMethodInputs(const Dataset& dataset);

// The refinement's default start: the umbmark_xy closed form for UMBmark
// datasets, the nominal robot (1, 1, 1) for trajectory datasets. Returns
// false (and fills 'error', may be null) when the closed form fails (e.g. no
// CCW run).
bool DefaultRefinementStart(const Dataset& dataset,
                            ErrorParams* start,
                            std::string* error);

// Runs 'method' on inputs.dataset ('refinement' configures kRefined; the
// refinement starts from DefaultRefinementStart, or the nominal robot when
// that fails) and returns its estimate, 'after' unset. A method that cannot
// estimate from this data returns usable = false and the reason.
MethodEstimate Estimate(Method method,
                        const MethodInputs& inputs,
                        const RefinementOptions& refinement);

}  // namespace odocal

#endif  // ODOCAL_METHODS_H_
