#include "odocal/fleet/report_plot_area.h"

#include <algorithm>
#include <cmath>

#include "odocal/fleet/text_format.h"

namespace odocal::internal {
namespace {

// A tick label: 'decimals' digits, and exactly 0 for a tick at the origin.
std::string TickLabel(double value, double step_m, int decimals) {
  return FormatFixed(
      std::abs(value) < 0.5 * step_m ? 0.0 : value, decimals, "n/a");
}

// <tag .../>, or <tag ...><title>title</title></tag> when 'title' is set.
void WithTitle(const std::string& tag,
               const SvgWriter::Attributes& attributes,
               const std::string& title,
               SvgWriter* svg) {
  if (title.empty()) {
    svg->Element(tag, attributes);
    return;
  }
  svg->Open(tag, attributes);
  svg->Title(title);
  svg->Close(tag);
}

}  // namespace

void Bounds::Add(double x_m, double y_m) {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return;
  if (empty) {
    min_x_m = max_x_m = x_m;
    min_y_m = max_y_m = y_m;
    empty = false;
    return;
  }
  min_x_m = std::min(min_x_m, x_m);
  max_x_m = std::max(max_x_m, x_m);
  min_y_m = std::min(min_y_m, y_m);
  max_y_m = std::max(max_y_m, y_m);
}

double NiceStep(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  if (fraction < 1.5) return power;
  if (fraction < 3.5) return 2.0 * power;
  if (fraction < 7.5) return 5.0 * power;
  return 10.0 * power;
}

PlotArea::PlotArea(double left_px, double top_px, const Bounds& bounds)
    : left_px_(left_px), top_px_(top_px) {
  double centre_x_m = 0.0, centre_y_m = 0.0, half_m = kReportMinHalfRangeM;
  if (!bounds.empty) {
    centre_x_m = 0.5 * (bounds.min_x_m + bounds.max_x_m);
    centre_y_m = 0.5 * (bounds.min_y_m + bounds.max_y_m);
    half_m = 0.5 * std::max(bounds.max_x_m - bounds.min_x_m,
                            bounds.max_y_m - bounds.min_y_m);
    half_m = std::max(half_m * 1.08, kReportMinHalfRangeM);  // 8 % margin.
  }
  min_x_m_ = centre_x_m - half_m;
  max_y_m_ = centre_y_m + half_m;
  span_m_ = 2.0 * half_m;
  scale_px_per_m_ = kReportPlotPx / span_m_;
}

double PlotArea::X(double x_m) const {
  return left_px_ + (x_m - min_x_m_) * scale_px_per_m_;
}

double PlotArea::Y(double y_m) const {
  return top_px_ + (max_y_m_ - y_m) * scale_px_per_m_;
}

void PlotArea::DrawAxes(const std::string& x_label,
                        const std::string& y_label,
                        SvgWriter* svg) const {
  const double step_m = NiceStep(span_m_ / 5.0);
  const int decimals =
      std::max(0, static_cast<int>(-std::floor(std::log10(step_m) + 1e-9)));
  const double bottom_px = top_px_ + kReportPlotPx;
  const double right_px = left_px_ + kReportPlotPx;
  svg->Open("g", {{"class", "axes"}});
  svg->Element("rect",
               {{"x", SvgPx(left_px_)},
                {"y", SvgPx(top_px_)},
                {"width", SvgPx(kReportPlotPx)},
                {"height", SvgPx(kReportPlotPx)},
                {"fill", "#ffffff"},
                {"stroke", "#888888"}});
  const double min_y_m = max_y_m_ - span_m_;
  const double max_x_m = min_x_m_ + span_m_;
  for (double v = std::ceil(min_x_m_ / step_m) * step_m; v <= max_x_m;
       v += step_m) {
    const std::string x = SvgPx(X(v));
    svg->Element("line",
                 {{"x1", x},
                  {"y1", SvgPx(top_px_)},
                  {"x2", x},
                  {"y2", SvgPx(bottom_px)},
                  {"stroke", "#e6e6e6"}});
    svg->Text({{"x", x},
               {"y", SvgPx(bottom_px + 14)},
               {"text-anchor", "middle"},
               {"font-size", "10"}},
              TickLabel(v, step_m, decimals));
  }
  for (double v = std::ceil(min_y_m / step_m) * step_m; v <= max_y_m_;
       v += step_m) {
    const double y = Y(v);
    svg->Element("line",
                 {{"x1", SvgPx(left_px_)},
                  {"y1", SvgPx(y)},
                  {"x2", SvgPx(right_px)},
                  {"y2", SvgPx(y)},
                  {"stroke", "#e6e6e6"}});
    svg->Text({{"x", SvgPx(left_px_ - 4)},
               {"y", SvgPx(y + 3.5)},
               {"text-anchor", "end"},
               {"font-size", "10"}},
              TickLabel(v, step_m, decimals));
  }
  svg->Text({{"x", SvgPx(left_px_ + 0.5 * kReportPlotPx)},
             {"y", SvgPx(bottom_px + 30)},
             {"text-anchor", "middle"},
             {"font-size", "11"}},
            x_label);
  const std::string label_x = SvgPx(left_px_ - 44);
  const std::string label_y = SvgPx(top_px_ + 0.5 * kReportPlotPx);
  svg->Text({{"x", label_x},
             {"y", label_y},
             {"text-anchor", "middle"},
             {"font-size", "11"},
             {"transform", "rotate(-90 " + label_x + " " + label_y + ")"}},
            y_label);
  svg->Close("g");
}

void PlotArea::Polyline(const std::vector<Point>& points,
                        const char* colour,
                        double width_px,
                        const char* dash,
                        const std::string& title,
                        SvgWriter* svg) const {
  if (points.size() < 2) return;
  std::string coordinates;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) coordinates += ' ';
    coordinates += SvgPx(X(points[i].x_m)) + "," + SvgPx(Y(points[i].y_m));
  }
  SvgWriter::Attributes attributes = {
      {"fill", "none"}, {"stroke", colour}, {"stroke-width", SvgPx(width_px)}};
  if (dash != nullptr) attributes.push_back({"stroke-dasharray", dash});
  attributes.push_back({"points", coordinates});
  WithTitle("polyline", attributes, title, svg);
}

void PlotArea::Circle(const Point& p,
                      double radius_px,
                      const char* colour,
                      bool filled,
                      const std::string& title,
                      SvgWriter* svg) const {
  WithTitle("circle",
            {{"cx", SvgPx(X(p.x_m))},
             {"cy", SvgPx(Y(p.y_m))},
             {"r", SvgPx(radius_px)},
             {"fill", filled ? colour : "none"},
             {"stroke", colour},
             {"stroke-width", "1.2"}},
            title,
            svg);
}

void PlotArea::Cross(const Point& p,
                     double half_px,
                     const char* colour,
                     double width_px,
                     SvgWriter* svg) const {
  svg->Element("path",
               {{"d", CrossPath(X(p.x_m), Y(p.y_m), half_px)},
                {"stroke", colour},
                {"stroke-width", SvgPx(width_px)},
                {"fill", "none"}});
}

std::string CrossPath(double x_px, double y_px, double half_px) {
  return "M" + SvgPx(x_px - half_px) + "," + SvgPx(y_px - half_px) + " L" +
         SvgPx(x_px + half_px) + "," + SvgPx(y_px + half_px) + " M" +
         SvgPx(x_px - half_px) + "," + SvgPx(y_px + half_px) + " L" +
         SvgPx(x_px + half_px) + "," + SvgPx(y_px - half_px);
}

}  // namespace odocal::internal
