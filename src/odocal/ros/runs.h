// A continuous recording cut into runs: rests (both wheels still for a
// while) separate the runs; each UMBmark run gets its direction from its
// own turning and its end from the ground truth or a measured-ends file;
// the result is an odocal Dataset (docs/ros.md, "Runs").
//
// Units & frames: counts cumulative; times t_s in seconds on the wheel
// log's clock; ground-truth poses T_w_b in the truth's parent frame w,
// re-expressed in each run's frame (the base at the run's start).
#ifndef ODOCAL_ROS_RUNS_H_
#define ODOCAL_ROS_RUNS_H_

#include <cstddef>
#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/ros_import.h"
#include "odocal/types.h"

namespace odocal::internal {

// The samples [begin, end] of one motion: 'begin' is the last sample of the
// rest before it (or 0), 'end' the first sample of the rest after it (or
// the last sample).
struct Motion {
  size_t begin = 0;
  size_t end = 0;
};

// The motions of 'log' between rests: stretches of at least rules.rest_s in
// which each wheel's counts stay within a band of rules.still_m of wheel
// arc (the nominal robot's). Without a rest the whole log is one motion.
std::vector<Motion> FindMotions(const std::vector<EncoderSample>& log,
                                const RobotParams& robot,
                                const RunRules& rules);

// A tape-measured end of one run (row 'line' of the ends file).
struct MeasuredEnd {
  int line = 0;
  Pose2 end;
  bool has_yaw = false;
};

// Reads the measured-ends file "run,x_m,y_m[,yaw_rad]" (run = 1, 2, ... in
// recording order; columns by name).
bool ReadMeasuredEnds(const std::string& path,
                      std::vector<MeasuredEnd>* ends,
                      std::string* error);

// Builds the dataset from the wheel log and the world poses of the ground
// truth (empty without one) on the same clock: the runs, their direction
// (UMBmark: the sign of the nominal odometry's total turn, which must be
// within [pi, 3 pi] in magnitude) and their end (from 'ends' when not null,
// else from the ground truth at rest at the run's start and end).
// Trajectory runs carry the ground truth inside the run, in the run frame.
bool AssembleDataset(const ImportConfig& config,
                     const std::vector<EncoderSample>& log,
                     const std::vector<TrajectorySample>& truth_w,
                     const std::vector<MeasuredEnd>* ends,
                     Dataset* dataset,
                     ImportReport* report,
                     std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_RUNS_H_
