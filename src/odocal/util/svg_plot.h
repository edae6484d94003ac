// A minimal hand-written SVG line-plot renderer for reports and the paper's
// figures: panels side by side, each with linear or log axes, tick labels,
// a legend and one polyline (with point markers) per series.
#ifndef ODOCAL_UTIL_SVG_PLOT_H_
#define ODOCAL_UTIL_SVG_PLOT_H_

#include <string>
#include <vector>

namespace odocal::internal {

struct SvgSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // Same length as x. Non-finite points (and
                          // non-positive ones on a log axis) are skipped
                          // and break the line.
  bool dashed = false;
  std::string color;  // Empty: the palette colour of the series index.
};

struct SvgPanel {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  std::vector<SvgSeries> series;
};

// One figure: 'title' above, the panels in rows of 'columns' (<= 0: one row).
std::string RenderSvgFigure(const std::string& title,
                            const std::vector<SvgPanel>& panels,
                            int columns = 0);

// Escapes &, <, >, " for SVG text.
std::string SvgEscape(const std::string& text);

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_SVG_PLOT_H_
