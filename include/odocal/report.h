// A calibration report people can look at: one self-contained SVG image
// (hand-written, no dependencies) with
//   - per direction (CW, CCW; trajectory runs in a third panel) the paths of
//     every run: the odometry with the NOMINAL parameters, the odometry with
//     the parameters corrected by the chosen method, and what was measured
//     (the measured end pose, or the ground-truth trajectory);
//   - per direction the scatter of the return errors before and after
//     correction (like Fig. 7 of the seed paper: how close each run's end
//     comes to the truth), with their centres of gravity;
//   - the table of the methods' estimates (E_b, E_d, E_max,syst after).
//
// Units & frames: every plotted position is in metres in its run's frame
// (start pose (0, 0, 0), x forward = to the right of a panel, y left = up,
// seen from above, REP-103). Return errors are eps = p_measured - p_odometry
// (CONVENTIONS §4), "before" with the nominal robot, "after" with the
// corrected robot of the chosen method. Both axes of a panel share one scale.
#ifndef ODOCAL_REPORT_H_
#define ODOCAL_REPORT_H_

#include <string>

#include "odocal/calibration.h"
#include "odocal/dataset.h"

namespace odocal {

struct ReportOptions {
  // The method whose corrected parameters are drawn; empty: the result's
  // ros_method when it was estimated and is usable, else the first usable
  // estimate. When no usable estimate exists only the nominal odometry and
  // the measurements are drawn.
  std::string method;
};

// The method RenderCalibrationReportSvg draws for 'options' ("" if none).
std::string ReportMethod(const CalibrationResult& result,
                         const ReportOptions& options);

// Renders the report of 'result' (computed from 'dataset') as an SVG
// document 900 px high with one 400 px column per run group (CW and CCW;
// trajectory runs) plus one for the legend and the methods table: 1200 px
// wide for a UMBmark dataset. The panels are <g> elements with the ids
// "title", "paths-cw", "paths-ccw", "paths-trajectories" (only with
// trajectory runs), "scatter-cw", "scatter-ccw", "legend" and "methods".
// Returns false and fills 'error' when the dataset has no run with an
// encoder log, or 'options.method' names a method that is not in 'result'
// or not usable.
bool RenderCalibrationReportSvg(const Dataset& dataset,
                                const CalibrationResult& result,
                                const ReportOptions& options,
                                std::string* svg,
                                std::string* error);

// The same with default options.
bool RenderCalibrationReportSvg(const Dataset& dataset,
                                const CalibrationResult& result,
                                std::string* svg,
                                std::string* error);

}  // namespace odocal

#endif  // ODOCAL_REPORT_H_
