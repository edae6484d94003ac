// The per-run CSV logs of an odocal dataset (CONTRACT): encoder counts
// "t_s,left_ticks,right_ticks" or wheel angles "t_s,left_rad,right_rad", and
// ground-truth trajectories "t_s,x_m,y_m,yaw_rad". Columns are matched by
// header name in any order; unknown extra columns are ignored with one
// warning. Every failure is one line "<file>:<line>: <column>: <what>".
//
// Units & frames: seconds, cumulative encoder counts (or wheel angles in
// radians, increasing when the wheel drives the robot forward), metres and
// radians in the run frame.
#ifndef ODOCAL_IO_RUN_LOGS_H_
#define ODOCAL_IO_RUN_LOGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/types.h"

namespace odocal::internal {

struct RunLogOptions {
  // counter_bits > 0: tick counters wrap at 2^counter_bits; every per-sample
  // delta is unwrapped into [-2^(bits-1), 2^(bits-1)). Wheel angles never
  // wrap.
  int counter_bits = 0;
  // Converts wheel angles to counts: ticks = round(rad / (2 pi) *
  // counts_per_rev). Must be > 0 to read a left_rad/right_rad log.
  double counts_per_rev = 0.0;
  // False for a file outside the dataset directory: messages quote nothing
  // of it.
  bool show_excerpts = true;
};

// Reads an encoder log into cumulative counts. Unknown columns add one line
// to '*warnings' (which may be null).
bool ReadEncoderLog(const std::string& path,
                    const RunLogOptions& options,
                    std::vector<EncoderSample>* log,
                    std::vector<std::string>* warnings,
                    std::string* error);

// Reads a ground-truth trajectory "t_s,x_m,y_m,yaw_rad".
bool ReadTrajectoryLog(const std::string& path,
                       const RunLogOptions& options,
                       std::vector<TrajectorySample>* trajectory,
                       std::vector<std::string>* warnings,
                       std::string* error);

// The per-sample delta of a counter of 'counter_bits' bits (2..64) that went
// from 'previous' to 'current', in [-2^(bits-1), 2^(bits-1)).
int64_t UnwrapCounterDelta(int64_t previous, int64_t current, int counter_bits);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_RUN_LOGS_H_
