// The right-hand column of the calibration report (report.h): the legend
// (the marks the panels use, the source, the robot, the experiment and
// Borenstein's measure) and the methods table. Each is one <g> element in a
// 400 x 400 px cell whose top left corner is (left_px, top_px).
#ifndef ODOCAL_FLEET_REPORT_LEGEND_H_
#define ODOCAL_FLEET_REPORT_LEGEND_H_

#include <string>

#include "odocal/calibration.h"
#include "odocal/fleet/report_runs.h"
#include "odocal/util/svg_plot.h"

namespace odocal::internal {

// Which marks the panels drew, so that the legend explains only those.
struct LegendMarks {
  bool corrected = false;    // Paths and errors after correction.
  bool truth_paths = false;  // A ground-truth trajectory.
  bool ends = false;         // A measured end (or last ground-truth pose).
  bool errors = false;       // A return-error point.
};
LegendMarks MarksOf(const RunGroups& groups, bool has_corrected);

// <g id="legend">: the marks, the source, the robot, the experiment and
// Borenstein's measure before and after 'method' ("" if none).
void DrawLegend(const CalibrationResult& result,
                const std::string& dataset_path,
                const std::string& method,
                const LegendMarks& marks,
                double left_px,
                double top_px,
                SvgWriter* svg);

// <g id="methods">: per method E_b, E_d and, for a UMBmark dataset, its
// E_max,syst after (for trajectories: its E_s), with a line of std ("+-")
// under a method that has them; 'method' highlighted; then the truth and the
// state before correction.
void DrawMethodsTable(const CalibrationResult& result,
                      const std::string& method,
                      double left_px,
                      double top_px,
                      SvgWriter* svg);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_LEGEND_H_
