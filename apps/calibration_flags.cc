#include "apps/calibration_flags.h"

#include <limits>
#include <string>

#include "glog/logging.h"

namespace odocal::apps {

void AddMethodFlags(FlagSet* flags, MethodFlags* values) {
  flags->AddString("methods",
                   &values->methods,
                   "comma-separated methods to run (default: all that the "
                   "dataset supports)");
  flags->AddString(
      "loss", &values->loss, "refined: robust loss none|huber|cauchy");
  flags->AddDouble("loss_scale_m",
                   &values->loss_scale_m,
                   "refined: scale of the robust loss in metres (<= 0: "
                   "automatic from the position std)");
  flags->AddInt("max_iterations",
                &values->max_iterations,
                "refined: maximum Ceres iterations per solve");
  flags->AddString("start",
                   &values->start,
                   "refined: start strategy global (grid over the box, then "
                   "the best minima) or given (the closed-form start only)");
  flags->AddDouble("e_b_min", &values->e_b_min, "refined: lower bound of E_b");
  flags->AddDouble("e_b_max", &values->e_b_max, "refined: upper bound of E_b");
  flags->AddDouble("e_d_min", &values->e_d_min, "refined: lower bound of E_d");
  flags->AddDouble("e_d_max", &values->e_d_max, "refined: upper bound of E_d");
  flags->AddDouble("e_s_min",
                   &values->e_s_min,
                   "refined: lower bound of E_s (trajectories)");
  flags->AddDouble("e_s_max",
                   &values->e_s_max,
                   "refined: upper bound of E_s (trajectories)");
  flags->AddDouble("segment_distance_m",
                   &values->segment_distance_m,
                   "refined: trajectory segments end at the first rest after "
                   "this distance (0: one segment per run, rest to rest)");
  flags->AddDouble("segment_turn_rad",
                   &values->segment_turn_rad,
                   "refined: ... or after this absolute turn (0: no limit)");
  flags->AddInt("v",
                &values->verbosity,
                "verbosity of the log (glog --v); 1: Ceres iterations");
}

bool ApplyMethodFlags(const FlagSet& flags,
                      const MethodFlags& values,
                      CalibrationOptions* options,
                      std::string* error) {
  options->methods.clear();
  if (flags.WasSet("methods") &&
      !ParseMethodList(values.methods, &options->methods, error)) {
    *error = "--methods: " + *error;
    return false;
  }
  RefinementOptions& refinement = options->refinement;
  if (!ParseLossType(values.loss, &refinement.loss)) {
    *error =
        "--loss: expected none, huber or cauchy, got \"" + values.loss + "\"";
    return false;
  }
  if (!ParseStartStrategy(values.start, &refinement.start_strategy)) {
    *error = "--start: expected global or given, got \"" + values.start + "\"";
    return false;
  }
  refinement.loss_scale_m = values.loss_scale_m;
  refinement.max_iterations = values.max_iterations;
  refinement.box = {values.e_b_min,
                    values.e_b_max,
                    values.e_d_min,
                    values.e_d_max,
                    values.e_s_min,
                    values.e_s_max};
  if (values.segment_distance_m < 0.0) {
    *error = "--segment_distance_m: must be >= 0 (0: one segment per run)";
    return false;
  }
  refinement.segmentation.max_distance_m =
      values.segment_distance_m > 0.0 ? values.segment_distance_m
                                      : std::numeric_limits<double>::infinity();
  refinement.segmentation.max_turn_rad =
      values.segment_turn_rad > 0.0 ? values.segment_turn_rad
                                    : std::numeric_limits<double>::infinity();
  if (values.segment_turn_rad < 0.0) {
    *error = "--segment_turn_rad: must be >= 0 (0: no limit)";
    return false;
  }
  if (values.verbosity < 0) {
    *error = "--v: must be >= 0";
    return false;
  }
  refinement.verbosity = values.verbosity;
  std::string message;
  if (!refinement.IsValid(&message)) {
    // Name the flag: the option names match the flags.
    const std::string prefix =
        message.rfind("box: ", 0) == 0
            ? "--" + message.substr(5, 3) + "_min/max"
        : message.rfind("segmentation", 0) == 0
            ? "--segment_distance_m"
            : "--" + message.substr(0, message.find(':'));
    *error = prefix + ": " + message;
    return false;
  }
  FLAGS_v = values.verbosity;
  return true;
}

}  // namespace odocal::apps
