// The plot panels of the calibration report (report.h): per run group the
// paths and the return-error scatter. Each panel is one <g> element in a
// 400 x 400 px cell whose top left corner is (left_px, top_px). Every run's
// marks carry its id: a <title> (tooltip) on each path and point, and the
// id as text beside the points that have room for it, outliers first.
#ifndef ODOCAL_FLEET_REPORT_PANELS_H_
#define ODOCAL_FLEET_REPORT_PANELS_H_

#include <string>

#include "odocal/fleet/report_runs.h"
#include "odocal/util/svg_plot.h"

namespace odocal::internal {

constexpr double kReportPanelPx = 400.0;  // Width and height of a cell.

// The colours of the report: odometry with the nominal parameters, with the
// corrected ones, and what was measured.
inline constexpr char kNominalColour[] = "#d62728";
inline constexpr char kCorrectedColour[] = "#1f77b4";
inline constexpr char kMeasuredColour[] = "#222222";

// Borenstein's E_max,syst and the r_cg of the centres, everywhere in the
// report and in the text table: metres with this many decimals.
constexpr int kErrorMeasureDecimals = 6;

// <g id="paths-KEY">: the runs' paths; the corrected ones when
// 'has_corrected'.
void DrawPathsPanel(const RunGroup& group,
                    double left_px,
                    double top_px,
                    bool has_corrected,
                    SvgWriter* svg);

// <g id="scatter-KEY">: the return errors before (and after, where the
// points have them), the run ids beside them, and the group's centres of
// gravity with their distances r_cg.
void DrawScatterPanel(const RunGroup& group,
                      double left_px,
                      double top_px,
                      SvgWriter* svg);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_PANELS_H_
