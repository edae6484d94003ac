#include "odocal/fleet/report_panels.h"

#include <cmath>
#include <vector>

#include "odocal/fleet/text_format.h"

namespace odocal::internal {
namespace {

constexpr double kPlotLeftPx = 58.0;  // Plot area offset inside a cell.
constexpr double kPlotTopPx = 34.0;

const char kNominalColour[] = "#d62728";
const char kCorrectedColour[] = "#1f77b4";
const char kMeasuredColour[] = "#222222";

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

// The centres of gravity of the group's return errors before and after.
struct Centres {
  int count = 0;
  Point before;
  Point after;
};

Centres CentresOfGravity(const RunGroup& group) {
  Centres centres;
  for (const RunPlot& run : group.runs) {
    if (!run.has_errors) continue;
    centres.before.x_m += run.error_before.x_m;
    centres.before.y_m += run.error_before.y_m;
    centres.after.x_m += run.error_after.x_m;
    centres.after.y_m += run.error_after.y_m;
    ++centres.count;
  }
  if (centres.count > 0) {
    const double n = centres.count;
    centres.before = {centres.before.x_m / n, centres.before.y_m / n};
    centres.after = {centres.after.x_m / n, centres.after.y_m / n};
  }
  return centres;
}

// The centres as thick crosses and their distances r_cg, written above the
// plot area, right-aligned beside the panel title, so that the text never
// hides a point.
void DrawCentres(const Centres& centres,
                 const PlotArea& area,
                 double left_px,
                 double top_px,
                 bool has_corrected,
                 SvgWriter* svg) {
  area.Cross(centres.before, 7.0, kNominalColour, 2.4, svg);
  if (has_corrected) area.Cross(centres.after, 7.0, kCorrectedColour, 2.4, svg);
  const std::string text_x = SvgPx(left_px + kPlotLeftPx + kReportPlotPx);
  const double text_y = top_px + 12;
  const auto distance =
      [&](const char* when, const Point& centre, const char* colour, double y) {
        svg->Text({{"x", text_x},
                   {"y", SvgPx(y)},
                   {"font-size", "10"},
                   {"text-anchor", "end"},
                   {"fill", colour}},
                  std::string(when) + ": r_cg = " +
                      Fixed(std::hypot(centre.x_m, centre.y_m), 4) + " m");
      };
  distance("before", centres.before, kNominalColour, text_y);
  if (has_corrected) {
    distance("after", centres.after, kCorrectedColour, text_y + 13);
  }
}

// A legend entry: a short line and its label.
void LegendLine(double x,
                double y,
                const char* colour,
                const char* dash,
                const std::string& label,
                SvgWriter* svg) {
  SvgWriter::Attributes attributes = {{"x1", SvgPx(x)},
                                      {"y1", SvgPx(y)},
                                      {"x2", SvgPx(x + 28)},
                                      {"y2", SvgPx(y)},
                                      {"stroke", colour},
                                      {"stroke-width", "1.6"}};
  if (dash != nullptr) attributes.push_back({"stroke-dasharray", dash});
  svg->Element("line", attributes);
  svg->Text({{"x", SvgPx(x + 36)}, {"y", SvgPx(y + 4)}, {"font-size", "12"}},
            label);
}

// The legend's marks: the three paths, the end cross, the error circles.
void DrawLegendMarks(const std::string& method,
                     double x,
                     double* y,
                     SvgWriter* svg) {
  LegendLine(x, *y, kNominalColour, "5 3", "odometry, nominal parameters", svg);
  *y += 20;
  LegendLine(x,
             *y,
             kCorrectedColour,
             nullptr,
             method.empty() ? "odometry, corrected (no usable method)"
                            : "odometry, corrected by " + method,
             svg);
  *y += 20;
  LegendLine(x, *y, kMeasuredColour, nullptr, "ground truth", svg);
  *y += 20;
  const SvgWriter::Attributes label = {
      {"x", SvgPx(x + 36)}, {"y", SvgPx(*y + 4)}, {"font-size", "12"}};
  svg->Element("path",
               {{"d", CrossPath(x + 14, *y, 4)},
                {"stroke", kMeasuredColour},
                {"stroke-width", "1.4"}});
  svg->Text(label, "measured end pose");
  *y += 20;
  svg->Element("circle",
               {{"cx", SvgPx(x + 14)},
                {"cy", SvgPx(*y)},
                {"r", "4"},
                {"fill", "none"},
                {"stroke", kNominalColour}});
  svg->Element("circle",
               {{"cx", SvgPx(x + 24)},
                {"cy", SvgPx(*y)},
                {"r", "3"},
                {"fill", kCorrectedColour},
                {"stroke", kCorrectedColour}});
  svg->Text({{"x", SvgPx(x + 36)}, {"y", SvgPx(*y + 4)}, {"font-size", "12"}},
            "return error before / after; thick x: centre of gravity");
  *y += 30;
}

// The legend's text lines: source, robot, experiment, E_max before/after.
std::vector<std::string> LegendFacts(const CalibrationResult& result,
                                     const std::string& dataset_path,
                                     const std::string& method) {
  std::vector<std::string> lines;
  if (!dataset_path.empty()) {
    // Long paths keep their end, which names the dataset.
    lines.push_back("source: " +
                    (dataset_path.size() > 52
                         ? "..." + dataset_path.substr(dataset_path.size() - 49)
                         : dataset_path));
  }
  lines.push_back(
      "robot: D_L = " + Fixed(result.nominal.wheel_diameter_left_m, 4) +
      " m, D_R = " + Fixed(result.nominal.wheel_diameter_right_m, 4) +
      " m, b = " + Fixed(result.nominal.wheelbase_m, 4) + " m");
  if (result.type == ExperimentType::kUmbmark) {
    lines.push_back("UMBmark square, side " + Fixed(result.side_m, 3) +
                    " m: " + std::to_string(result.num_cw) + " CW + " +
                    std::to_string(result.num_ccw) + " CCW runs");
  } else {
    lines.push_back(std::to_string(result.num_trajectories) +
                    " trajectory runs");
  }
  if (result.before.has_value()) {
    lines.push_back(
        "E_max,syst before: " + Fixed(result.before->e_max_syst_m, 4) + " m");
  }
  const MethodEstimate* chosen = result.Find(method);
  if (chosen != nullptr && chosen->after.has_value()) {
    lines.push_back("E_max,syst after " + method + ": " +
                    Fixed(chosen->after->e_max_syst_m, 4) + " m");
  }
  return lines;
}

// One row of the methods table.
struct MethodRow {
  std::vector<std::string> cells;  // method, E_b, E_d, E_max after.
  bool bold = false;
  const char* colour = "#000000";
};

std::vector<MethodRow> MethodRows(const CalibrationResult& result,
                                  const std::string& method) {
  std::vector<MethodRow> rows;
  for (const MethodEstimate& estimate : result.estimates) {
    const bool chosen = estimate.method == method;
    if (!estimate.usable) {
      rows.push_back(
          {{estimate.method, "not usable", "", ""}, chosen, "#999999"});
      continue;
    }
    rows.push_back({{estimate.method,
                     Fixed(estimate.e_b, 6),
                     Fixed(estimate.e_d, 6),
                     estimate.after.has_value()
                         ? Fixed(estimate.after->e_max_syst_m, 4) + " m"
                         : std::string("-")},
                    chosen,
                    chosen ? kCorrectedColour : "#000000"});
  }
  if (result.has_truth) {
    rows.push_back(
        {{"truth", Fixed(result.truth.e_b, 6), Fixed(result.truth.e_d, 6), ""},
         false,
         "#555555"});
  }
  if (result.before.has_value()) {
    rows.push_back(
        {{"(before)", "1", "1", Fixed(result.before->e_max_syst_m, 4) + " m"},
         false,
         kNominalColour});
  }
  return rows;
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
    area.Polyline(run.nominal, kNominalColour, 1.2, "5 3", svg);
  }
  svg->Close("g");
  svg->Open("g", {{"class", "corrected"}});
  if (has_corrected) {
    for (const RunPlot& run : group.runs) {
      area.Polyline(run.corrected, kCorrectedColour, 1.2, nullptr, svg);
    }
  }
  svg->Close("g");
  svg->Open("g", {{"class", "measured"}});
  for (const RunPlot& run : group.runs) {
    area.Polyline(run.truth, kMeasuredColour, 1.0, nullptr, svg);
    if (run.has_end) area.Cross(run.end, 4.0, kMeasuredColour, 1.4, svg);
  }
  svg->Close("g");
  // The start pose: every run starts at the origin heading +x.
  area.Circle(Point(), 3.0, kMeasuredColour, true, svg);
  svg->Close("g");
}

void DrawScatterPanel(const RunGroup& group,
                      double left_px,
                      double top_px,
                      bool has_corrected,
                      SvgWriter* svg) {
  StartPanel("scatter-" + group.key,
             left_px,
             top_px,
             group.label + " return errors",
             svg);
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  for (const RunPlot& run : group.runs) {
    if (!run.has_errors) continue;
    bounds.Add(run.error_before.x_m, run.error_before.y_m);
    bounds.Add(run.error_after.x_m, run.error_after.y_m);
  }
  const Centres centres = CentresOfGravity(group);
  const PlotArea area(left_px + kPlotLeftPx, top_px + kPlotTopPx, bounds);
  area.DrawAxes("eps_x = x_measured - x_odometry (m)", "eps_y (m)", svg);
  area.Cross(Point(), 6.0, "#999999", 1.0, svg);
  if (centres.count == 0) {
    EmptyNote(left_px, top_px, -12.0, "no measured ends", svg);
  }
  svg->Open("g", {{"class", "before"}});
  for (const RunPlot& run : group.runs) {
    if (run.has_errors) {
      area.Circle(run.error_before, 4.0, kNominalColour, false, svg);
    }
  }
  svg->Close("g");
  svg->Open("g", {{"class", "after"}});
  for (const RunPlot& run : group.runs) {
    if (has_corrected && run.has_errors) {
      area.Circle(run.error_after, 3.0, kCorrectedColour, true, svg);
    }
  }
  svg->Close("g");
  svg->Open("g", {{"class", "centres"}});
  if (centres.count > 0) {
    DrawCentres(centres, area, left_px, top_px, has_corrected, svg);
  }
  svg->Close("g");
  svg->Close("g");
}

void DrawLegend(const CalibrationResult& result,
                const std::string& dataset_path,
                const std::string& method,
                double left_px,
                double top_px,
                SvgWriter* svg) {
  const double x = left_px + 10;
  svg->Open("g", {{"id", "legend"}});
  svg->Text({{"x", SvgPx(x)},
             {"y", SvgPx(top_px + 20)},
             {"font-size", "14"},
             {"font-weight", "bold"}},
            "Legend");
  double y = top_px + 44;
  DrawLegendMarks(method, x, &y, svg);
  for (const std::string& line : LegendFacts(result, dataset_path, method)) {
    svg->Text({{"x", SvgPx(x)}, {"y", SvgPx(y)}, {"font-size", "12"}}, line);
    y += 17;
  }
  svg->Close("g");
}

void DrawMethodsTable(const CalibrationResult& result,
                      const std::string& method,
                      double left_px,
                      double top_px,
                      SvgWriter* svg) {
  svg->Open("g", {{"id", "methods"}});
  svg->Text({{"x", SvgPx(left_px + 10)},
             {"y", SvgPx(top_px + 20)},
             {"font-size", "14"},
             {"font-weight", "bold"}},
            "Methods");
  const double columns_px[] = {
      left_px + 10, left_px + 118, left_px + 208, left_px + 298};
  double y = top_px + 44;
  const auto draw_row = [&](const MethodRow& row) {
    for (size_t i = 0; i < row.cells.size() && i < 4; ++i) {
      SvgWriter::Attributes attributes = {
          {"x", SvgPx(columns_px[i])},
          {"y", SvgPx(y)},
          {"font-size", "12"},
          {"font-family", "DejaVu Sans Mono, monospace"},
          {"fill", row.colour}};
      if (row.bold) attributes.push_back({"font-weight", "bold"});
      svg->Text(attributes, row.cells[i]);
    }
    y += 20;
  };
  draw_row({{"method", "E_b", "E_d", "E_max after"}, true, "#000000"});
  svg->Element("line",
               {{"x1", SvgPx(left_px + 10)},
                {"y1", SvgPx(y - 14)},
                {"x2", SvgPx(left_px + 390)},
                {"y2", SvgPx(y - 14)},
                {"stroke", "#888888"}});
  for (const MethodRow& row : MethodRows(result, method)) draw_row(row);
  y += 6;
  svg->Text({{"x", SvgPx(left_px + 10)},
             {"y", SvgPx(y)},
             {"font-size", "10"},
             {"fill", "#555555"}},
            "E_b = b/b_n, E_d = D_R/D_L; E_max,syst = max(r_cg,cw, r_cg,ccw)");
  svg->Close("g");
}

}  // namespace odocal::internal
