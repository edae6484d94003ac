// The method flags shared by the commands that calibrate (`calibrate`,
// `batch`), so that both accept the same options with the same meaning.
#ifndef ODOCAL_APPS_CALIBRATION_FLAGS_H_
#define ODOCAL_APPS_CALIBRATION_FLAGS_H_

#include <string>

#include "apps/flags.h"
#include "odocal/calibration.h"

namespace odocal::apps {

struct MethodFlags {
  std::string methods;  // --methods=LIST
  // The "refined" method (docs/refinement.md).
  std::string loss = "none";             // --loss=none|huber|cauchy
  double loss_scale_m = 0.0;             // --loss_scale_m (<= 0: automatic)
  int max_iterations = 100;              // --max_iterations
  std::string start = "global";          // --start=global|given
  double e_b_min = 0.8, e_b_max = 1.25;  // --e_b_min, --e_b_max
  double e_d_min = 0.9, e_d_max = 1.1;   // --e_d_min, --e_d_max
  double e_s_min = 0.8, e_s_max = 1.25;  // --e_s_min, --e_s_max
  double segment_distance_m = 0.0;       // --segment_distance_m (0: run)
  double segment_turn_rad = 0.0;         // --segment_turn_rad (0: no limit)
  int verbosity = 0;                     // --v (glog verbosity)
};

// Registers --methods and the refinement flags on 'flags'.
void AddMethodFlags(FlagSet* flags, MethodFlags* values);

// Fills options->methods from the parsed flags (unset: empty = every method
// the dataset supports) and options->refinement; --v also sets glog's
// verbosity (Ceres logs per iteration under --v=1). Returns false and sets
// 'error' to a message that starts with the flag name ("--methods: unknown
// method ...") on bad input.
bool ApplyMethodFlags(const FlagSet& flags,
                      const MethodFlags& values,
                      CalibrationOptions* options,
                      std::string* error);

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_CALIBRATION_FLAGS_H_
