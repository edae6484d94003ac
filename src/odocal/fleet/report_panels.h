// The panels of the calibration report (report.h): per run group the paths
// and the return-error scatter, and beside them the legend and the methods
// table. Each panel is one <g> element in a 400 x 400 px cell whose top
// left corner is (left_px, top_px).
#ifndef ODOCAL_FLEET_REPORT_PANELS_H_
#define ODOCAL_FLEET_REPORT_PANELS_H_

#include <string>

#include "odocal/calibration.h"
#include "odocal/fleet/report_runs.h"
#include "odocal/util/svg_plot.h"

namespace odocal::internal {

constexpr double kReportPanelPx = 400.0;  // Width and height of a cell.

// <g id="paths-KEY">: the runs' paths; the corrected ones when
// 'has_corrected'.
void DrawPathsPanel(const RunGroup& group,
                    double left_px,
                    double top_px,
                    bool has_corrected,
                    SvgWriter* svg);

// <g id="scatter-KEY">: the return errors before (and after, when
// 'has_corrected') and their centres of gravity.
void DrawScatterPanel(const RunGroup& group,
                      double left_px,
                      double top_px,
                      bool has_corrected,
                      SvgWriter* svg);

// <g id="legend">: the marks, the source, the robot, the experiment and
// Borenstein's measure before and after 'method' ("" if none).
void DrawLegend(const CalibrationResult& result,
                const std::string& dataset_path,
                const std::string& method,
                double left_px,
                double top_px,
                SvgWriter* svg);

// <g id="methods">: E_b, E_d and E_max,syst after of every method, 'method'
// highlighted, then the truth and the state before correction.
void DrawMethodsTable(const CalibrationResult& result,
                      const std::string& method,
                      double left_px,
                      double top_px,
                      SvgWriter* svg);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_PANELS_H_
