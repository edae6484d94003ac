// A calibration report people can look at: one self-contained SVG image
// (hand-written, no dependencies) with
//   - per direction (CW, CCW; trajectory runs in a third panel) the paths of
//     every run: the odometry with the NOMINAL parameters, the odometry with
//     the parameters corrected by the chosen method, and what was measured
//     (the measured end pose, or the ground-truth trajectory);
//   - per direction the scatter of the return errors before and after
//     correction (like Fig. 7 of the seed paper: how close each run's end
//     comes to the truth), with their centres of gravity;
//   - a legend that explains only the marks drawn ("ground truth" only with
//     a ground-truth trajectory);
//   - the table of the methods' estimates: E_b, E_d and E_max,syst after
//     (for a trajectory dataset E_s instead), with the refinement's std
//     ("+-", 1 sigma) under its row.
// Every path and return-error point carries its run's id (a <title>, which
// browsers show as a tooltip), and the points that have room show it as
// text, those farthest from their centre first: an outlier can be traced.
// The return errors, their centres and every E_max,syst are those of
// 'result' (CalibrationResult::return_errors, return_errors_after, before,
// MethodEstimate::after): the numbers FormatResultTable and the JSON print,
// with the same 6 decimals as the table. Names and ids pass through
// SvgEscape: any bytes give valid XML (invalid UTF-8 becomes U+FFFD).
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
// A square run without a log is drawn with its commanded counts (RunCounts).
// Returns false and fills 'error' when the dataset has no run with an
// encoder log or a commanded square, or 'options.method' names a method
// that is not in 'result' or not usable. 'svg' must not be null.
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
