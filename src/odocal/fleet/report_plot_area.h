// The square plot area of a report panel: metres -> pixels with one scale
// for both axes (x to the right, y up), its axes, and the marks the report
// draws in it.
#ifndef ODOCAL_FLEET_REPORT_PLOT_AREA_H_
#define ODOCAL_FLEET_REPORT_PLOT_AREA_H_

#include <string>
#include <vector>

#include "odocal/util/svg_plot.h"

namespace odocal::internal {

constexpr double kReportPlotPx = 320.0;  // Side of the square plot area.

// Smallest half-range of an axis: keeps a panel whose points all coincide
// (e.g. noise-free errors after correction, ~1e-12 m) readable.
constexpr double kReportMinHalfRangeM = 1e-3;

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

// Axis-aligned bounds of the points of a panel; non-finite points are
// ignored.
struct Bounds {
  bool empty = true;
  double min_x_m = 0.0, max_x_m = 0.0, min_y_m = 0.0, max_y_m = 0.0;
  void Add(double x_m, double y_m);
};

// 1, 2 or 5 times a power of ten, close to 'raw'.
double NiceStep(double raw);

class PlotArea {
 public:
  // The area at (left_px, top_px) showing 'bounds' centred, with an 8 %
  // margin, at least kReportMinHalfRangeM either side of the centre.
  PlotArea(double left_px, double top_px, const Bounds& bounds);

  double X(double x_m) const;
  double Y(double y_m) const;
  double right_px() const { return left_px_ + kReportPlotPx; }

  // Frame, grid lines and tick labels.
  void DrawAxes(const std::string& x_label,
                const std::string& y_label,
                SvgWriter* svg) const;
  // Nothing for fewer than two points; 'dash' may be null (solid). A
  // non-empty 'title' becomes the line's <title> (its tooltip).
  void Polyline(const std::vector<Point>& points,
                const char* colour,
                double width_px,
                const char* dash,
                const std::string& title,
                SvgWriter* svg) const;
  // A non-empty 'title' becomes the circle's <title>.
  void Circle(const Point& p,
              double radius_px,
              const char* colour,
              bool filled,
              const std::string& title,
              SvgWriter* svg) const;
  void Cross(const Point& p,
             double half_px,
             const char* colour,
             double width_px,
             SvgWriter* svg) const;

 private:
  double left_px_ = 0.0, top_px_ = 0.0;
  double min_x_m_ = 0.0, max_y_m_ = 0.0, span_m_ = 1.0;
  double scale_px_per_m_ = 1.0;
};

// The path data of an x of half-size half_px centred at (x_px, y_px).
std::string CrossPath(double x_px, double y_px, double half_px);

}  // namespace odocal::internal

#endif  // ODOCAL_FLEET_REPORT_PLOT_AREA_H_
