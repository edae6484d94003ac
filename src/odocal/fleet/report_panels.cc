#include "odocal/fleet/report_panels.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/fleet/text_format.h"

namespace odocal::internal {
namespace {

constexpr double kPlotLeftPx = 58.0;  // Plot area offset inside a cell.
constexpr double kPlotTopPx = 34.0;

// Run-id labels beside the scatter points: 9 px text, about 5.5 px per
// character (DejaVu Sans averages 0.6 em), 5 px right of the point.
constexpr double kLabelFontPx = 9.0;
constexpr double kLabelCharPx = 5.5;
constexpr double kLabelGapPx = 5.0;

std::string Fixed(double value, int decimals) {
  return FormatFixed(value, decimals, "n/a");
}

// Opens the panel's <g> and writes its title.
void StartPanel(const std::string& id,
                double left_px,
                double top_px,
                const std::string& title,
                SvgWriter* svg) {
  svg->Open("g", {{"id", id}, {"class", "panel"}});
  svg->Text({{"x", SvgPx(left_px + kPlotLeftPx)},
             {"y", SvgPx(top_px + 20)},
             {"font-size", "14"},
             {"font-weight", "bold"}},
            title);
}

// A note in the middle of an empty plot area, 'dy_px' below the centre.
void EmptyNote(double left_px,
               double top_px,
               double dy_px,
               const std::string& text,
               SvgWriter* svg) {
  svg->Text({{"x", SvgPx(left_px + kPlotLeftPx + 0.5 * kReportPlotPx)},
             {"y", SvgPx(top_px + kPlotTopPx + 0.5 * kReportPlotPx + dy_px)},
             {"text-anchor", "middle"},
             {"font-size", "12"}},
            text);
}

// "ID: before: eps = (x, y) m", a point's tooltip.
std::string PointTitle(const ErrorPoint& point, bool after) {
  const Point& eps = after ? point.after : point.before;
  return PrintableText(point.id) + (after ? ": after" : ": before") +
         ": eps = (" + Fixed(eps.x_m, 4) + ", " + Fixed(eps.y_m, 4) + ") m";
}

// The distance r_cg of a centre, as Borenstein's measure computes it.
double Distance(const Point& centre) {
  return CentreOfGravity{centre.x_m, centre.y_m}.RadiusM();
}

// The centres as thick crosses and their distances r_cg, written above the
// plot area, right-aligned beside the panel title, so that the text never
// hides a point. For CW and CCW these are the centres of the result's
// measures: the larger r_cg is the E_max,syst the tables print.
void DrawCentres(const Centres& centres,
                 const PlotArea& area,
                 double left_px,
                 double top_px,
                 SvgWriter* svg) {
  const std::string text_x = SvgPx(left_px + kPlotLeftPx + kReportPlotPx);
  const auto draw =
      [&](const char* when, const Point& centre, const char* colour, double y) {
        area.Cross(centre, 7.0, colour, 2.4, svg);
        svg->Text({{"x", text_x},
                   {"y", SvgPx(y)},
                   {"font-size", "10"},
                   {"text-anchor", "end"},
                   {"fill", colour}},
                  std::string(when) + ": r_cg = " +
                      Fixed(Distance(centre), kErrorMeasureDecimals) + " m");
      };
  if (centres.has_before) {
    draw("before", centres.before, kNominalColour, top_px + 12);
  }
  if (centres.has_after) {
    draw("after", centres.after, kCorrectedColour, top_px + 25);
  }
}

struct LabelBox {
  double left_px, top_px, right_px, bottom_px;
  bool Overlaps(const LabelBox& o) const {
    return left_px < o.right_px && o.left_px < right_px &&
           top_px < o.bottom_px && o.top_px < bottom_px;
  }
};

// The run ids beside the 'before' points, the point farthest from the
// centre first; a label that would overlap one already placed is left out
// (the point keeps its tooltip), so an outlier, alone in its corner, always
// shows its id and a tight cluster shows one.
void DrawErrorLabels(const RunGroup& group,
                     const PlotArea& area,
                     SvgWriter* svg) {
  const std::vector<ErrorPoint>& points = group.errors;
  const auto distance = [&](size_t i) {
    return std::hypot(points[i].before.x_m - group.centres.before.x_m,
                      points[i].before.y_m - group.centres.before.y_m);
  };
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return distance(a) > distance(b);
  });
  std::vector<LabelBox> placed;
  for (size_t i : order) {
    const std::string text = PrintableText(points[i].id);
    const double x_px = area.X(points[i].before.x_m);
    const double y_px = area.Y(points[i].before.y_m);
    const double width_px = kLabelCharPx * static_cast<double>(text.size());
    // Right of the point, or left of it where the plot area ends.
    const bool left = x_px + kLabelGapPx + width_px > area.right_px();
    const double start_px =
        left ? x_px - kLabelGapPx - width_px : x_px + kLabelGapPx;
    const LabelBox box{start_px,
                       y_px - kLabelFontPx,
                       start_px + width_px,
                       y_px + 0.25 * kLabelFontPx};
    if (std::any_of(placed.begin(), placed.end(), [&](const LabelBox& o) {
          return box.Overlaps(o);
        })) {
      continue;
    }
    placed.push_back(box);
    SvgWriter::Attributes attributes = {
        {"x", SvgPx(left ? x_px - kLabelGapPx : x_px + kLabelGapPx)},
        {"y", SvgPx(y_px + 3)},
        {"font-size", "9"},
        {"fill", "#555555"}};
    if (left) attributes.push_back({"text-anchor", "end"});
    svg->Text(attributes, text);
  }
}

}  // namespace

void DrawPathsPanel(const RunGroup& group,
                    double left_px,
                    double top_px,
                    bool has_corrected,
                    SvgWriter* svg) {
  StartPanel(
      "paths-" + group.key, left_px, top_px, group.label + " runs: paths", svg);
  Bounds bounds;
  for (const RunPlot& run : group.runs) {
    for (const Point& p : run.nominal) bounds.Add(p.x_m, p.y_m);
    for (const Point& p : run.corrected) bounds.Add(p.x_m, p.y_m);
    for (const Point& p : run.truth) bounds.Add(p.x_m, p.y_m);
    if (run.has_end) bounds.Add(run.end.x_m, run.end.y_m);
  }
  const PlotArea area(left_px + kPlotLeftPx, top_px + kPlotTopPx, bounds);
  area.DrawAxes("x (m)", "y (m)", svg);
  if (group.runs.empty()) {
    EmptyNote(left_px, top_px, 0.0, "no " + group.label + " runs", svg);
  }
  svg->Open("g", {{"class", "nominal"}});
  for (const RunPlot& run : group.runs) {
    area.Polyline(run.nominal,
                  kNominalColour,
                  1.2,
                  "5 3",
                  PrintableText(run.id) + ": odometry, nominal parameters",
                  svg);
  }
  svg->Close("g");
  svg->Open("g", {{"class", "corrected"}});
  if (has_corrected) {
    for (const RunPlot& run : group.runs) {
      area.Polyline(run.corrected,
                    kCorrectedColour,
                    1.2,
                    nullptr,
                    PrintableText(run.id) + ": odometry, corrected",
                    svg);
    }
  }
  svg->Close("g");
  svg->Open("g", {{"class", "measured"}});
  for (const RunPlot& run : group.runs) {
    area.Polyline(run.truth,
                  kMeasuredColour,
                  1.0,
                  nullptr,
                  PrintableText(run.id) + ": ground truth",
                  svg);
    if (run.has_end) area.Cross(run.end, 4.0, kMeasuredColour, 1.4, svg);
  }
  svg->Close("g");
  // The start pose: every run starts at the origin heading +x.
  area.Circle(Point(), 3.0, kMeasuredColour, true, "", svg);
  svg->Close("g");
}

void DrawScatterPanel(const RunGroup& group,
                      double left_px,
                      double top_px,
                      SvgWriter* svg) {
  StartPanel("scatter-" + group.key,
             left_px,
             top_px,
             group.label + " return errors",
             svg);
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  for (const ErrorPoint& point : group.errors) {
    bounds.Add(point.before.x_m, point.before.y_m);
    if (point.has_after) bounds.Add(point.after.x_m, point.after.y_m);
  }
  const PlotArea area(left_px + kPlotLeftPx, top_px + kPlotTopPx, bounds);
  area.DrawAxes("eps_x = x_measured - x_odometry (m)", "eps_y (m)", svg);
  area.Cross(Point(), 6.0, "#999999", 1.0, svg);
  if (group.errors.empty()) {
    EmptyNote(left_px, top_px, -12.0, "no measured ends", svg);
  }
  svg->Open("g", {{"class", "before"}});
  for (const ErrorPoint& point : group.errors) {
    area.Circle(point.before,
                4.0,
                kNominalColour,
                false,
                PointTitle(point, false),
                svg);
  }
  svg->Close("g");
  svg->Open("g", {{"class", "after"}});
  for (const ErrorPoint& point : group.errors) {
    if (!point.has_after) continue;
    area.Circle(
        point.after, 3.0, kCorrectedColour, true, PointTitle(point, true), svg);
  }
  svg->Close("g");
  svg->Open("g", {{"class", "labels"}});
  DrawErrorLabels(group, area, svg);
  svg->Close("g");
  svg->Open("g", {{"class", "centres"}});
  DrawCentres(group.centres, area, left_px, top_px, svg);
  svg->Close("g");
  svg->Close("g");
}

}  // namespace odocal::internal
