// The flags that several odocal commands share, defined once (gflags) so that
// each means the same everywhere: --jobs, --methods and the refinement
// flags, the nominal robot and motion flags, the simulated errors, the
// outputs --json and --report, and --progress. A command lists the ones it
// accepts in its CommandSpec (apps/command_flags.h); defaults come from the
// library's options structs.
//
// Units: as the flag names say (_m metres, _rad radians, _s seconds, _mps
// metres per second).
#ifndef ODOCAL_APPS_COMMON_FLAGS_H_
#define ODOCAL_APPS_COMMON_FLAGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "gflags/gflags.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/refinement_options.h"
#include "odocal/types.h"

DECLARE_bool(allow_outside);
DECLARE_int32(jobs);
DECLARE_string(methods);
DECLARE_string(loss);
DECLARE_double(loss_scale_m);
DECLARE_int32(max_iterations);
DECLARE_string(start);
DECLARE_double(e_b_min);
DECLARE_double(e_b_max);
DECLARE_double(e_d_min);
DECLARE_double(e_d_max);
DECLARE_double(e_s_min);
DECLARE_double(e_s_max);
DECLARE_double(segment_distance_m);
DECLARE_double(segment_turn_rad);
DECLARE_double(wheel_diameter_m);
DECLARE_double(wheelbase_m);
DECLARE_double(counts_per_rev);
DECLARE_double(speed_mps);
DECLARE_double(dt_s);
DECLARE_double(e_b);
DECLARE_double(e_d);
DECLARE_string(diameter_model);
DECLARE_int32(runs_per_direction);
DECLARE_double(slip_std);
DECLARE_uint64(seed);
DECLARE_string(json);
DECLARE_string(report);
DECLARE_bool(progress);

namespace odocal::apps {

// Upper bounds of the count and size flags, checked as usage errors before
// anything is allocated (docs/cli.md, "Limits").
constexpr int kMaxJobs = 256;
constexpr int kMaxRunsPerDirection = 1000;
constexpr int kMaxIterations = odocal::kMaxRefinementIterations;
constexpr double kMaxSideM = 1000.0;

// The flag names of a group, for a CommandSpec.
// The LoadOptions of --allow_outside.
odocal::LoadOptions LoadOptionsFromFlags();

std::vector<std::string> MethodFlagNames();  // --methods, refinement, --v.
std::vector<std::string> RobotFlagNames();   // Robot and motion flags.
// Appends 'more' to 'names'.
std::vector<std::string> Concat(std::vector<std::string> names,
                                const std::vector<std::string>& more);

// Fills options->methods (unset: empty = every method the dataset supports)
// and options->refinement from the method flags; --v is glog's own. Returns
// false with 'error' starting with the flag name on bad input.
bool ApplyMethodFlags(CalibrationOptions* options, std::string* error);

// Sets 'robot', 'speed_mps' and 'dt_s' from the robot flags.
void ApplyRobotFlags(RobotParams* robot, double* speed_mps, double* dt_s);

// --jobs: 0 means one per hardware thread; returns false with 'error' when
// outside [0, kMaxJobs].
bool ResolveJobs(int* jobs, std::string* error);

// Checks 0 < value <= max for a count flag; 'error' names the flag.
bool CheckCount(const std::string& flag,
                int64_t value,
                int64_t max,
                std::string* error);

// Progress on stderr: --progress / --noprogress when given, else only when
// stderr is a terminal.
bool ShowProgress();

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_COMMON_FLAGS_H_
