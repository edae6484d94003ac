// The per-run CSV logs of an odocal dataset (CONTRACT): encoder counts
// "t_s,left_ticks,right_ticks" and ground-truth trajectories
// "t_s,x_m,y_m,yaw_rad". Every failure is one line "<file>:<line>: <column>:
// <what>".
//
// Units & frames: seconds, cumulative encoder counts, metres and radians in
// the run frame.
#ifndef ODOCAL_IO_RUN_LOGS_H_
#define ODOCAL_IO_RUN_LOGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/types.h"

namespace odocal::internal {

// Reads an encoder log "t_s,left_ticks,right_ticks" (cumulative counts).
// counter_bits > 0: the counters wrap at 2^counter_bits; every per-sample
// delta is unwrapped into [-2^(bits-1), 2^(bits-1)).
bool ReadEncoderLog(const std::string& path,
                    int counter_bits,
                    std::vector<EncoderSample>* log,
                    std::string* error);

// Reads a ground-truth trajectory "t_s,x_m,y_m,yaw_rad".
bool ReadTrajectoryLog(const std::string& path,
                       std::vector<TrajectorySample>* trajectory,
                       std::string* error);

// The per-sample delta of a counter of 'counter_bits' bits (2..64) that went
// from 'previous' to 'current', in [-2^(bits-1), 2^(bits-1)).
int64_t UnwrapCounterDelta(int64_t previous, int64_t current, int counter_bits);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_RUN_LOGS_H_
