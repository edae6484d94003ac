// The motions log of a relative-motions run (CONTRACT, "Relative motions";
// docs/datasets.md): one row per interval, header
// "dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad" with an optional "t_s"
// column, or without dx_m and dy_m for a sensor that measures yaw alone (an
// integrated gyro). Columns are matched by header name in any order; a name
// the header gives that is none of these is refused (a misspelt dx_m would
// otherwise turn a lidar's log into a yaw-only one). Every failure is one
// line "<file>:<line>: <column>: <what>".
//
// Units & frames: seconds; wheel rotations in radians over the interval,
// forward positive (fractional); the sensor's motion over the interval in
// the sensor's frame at its start (metres, x forward, y left; yaw radians,
// counter-clockwise).
#ifndef ODOCAL_IO_MOTION_LOG_H_
#define ODOCAL_IO_MOTION_LOG_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"

namespace odocal::internal {

// Reads the motions log at 'path' into '*motions' (in file order).
// '*yaw_only' is true when the header has neither dx_m nor dy_m (their
// sensor_motion x_m, y_m are then 0). Refused: a missing dt_s, left_rad,
// right_rad or dyaw_rad column, dx_m without dy_m (or the reverse), an
// unknown column, a field that is not a finite number, dt_s <= 0, t_s that
// does not increase, and a log without intervals. 'show_excerpts' false: a
// file outside the dataset directory, whose content messages never quote.
bool ReadMotionLog(const std::string& path,
                   bool show_excerpts,
                   std::vector<RelativeMotion>* motions,
                   bool* yaw_only,
                   std::string* error);

// The text of a motions log (the writer's, WriteDataset): the header
// [t_s,]dt_s,left_rad,right_rad[,dx_m,dy_m],dyaw_rad and every interval,
// each number the shortest text that reads back to it (FormatDouble). t_s
// is written when the intervals' t_s increase strictly (a log read without
// a t_s column holds zeros there), dx_m, dy_m unless 'yaw_only'.
std::string MotionLogCsv(const std::vector<RelativeMotion>& motions,
                         bool yaw_only);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_MOTION_LOG_H_
