#include "odocal/fleet/report_legend.h"

#include <vector>

#include "odocal/fleet/report_panels.h"
#include "odocal/fleet/text_format.h"

namespace odocal::internal {
namespace {

std::string Fixed(double value, int decimals) {
  return FormatFixed(value, decimals, "n/a");
}

std::string Metres(double value_m) {
  return Fixed(value_m, kErrorMeasureDecimals) + " m";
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

// The legend's marks: the paths drawn, the end cross, the error circles.
void DrawLegendMarks(const std::string& method,
                     const LegendMarks& marks,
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
  if (marks.truth_paths) {
    LegendLine(x, *y, kMeasuredColour, nullptr, "ground truth", svg);
    *y += 20;
  }
  const SvgWriter::Attributes label = {
      {"x", SvgPx(x + 36)}, {"y", SvgPx(*y + 4)}, {"font-size", "12"}};
  if (marks.ends) {
    svg->Element("path",
                 {{"d", CrossPath(x + 14, *y, 4)},
                  {"stroke", kMeasuredColour},
                  {"stroke-width", "1.4"}});
    svg->Text(label, "measured end pose");
    *y += 20;
  }
  if (marks.errors) {
    svg->Element("circle",
                 {{"cx", SvgPx(x + 14)},
                  {"cy", SvgPx(*y)},
                  {"r", "4"},
                  {"fill", "none"},
                  {"stroke", kNominalColour}});
    if (marks.corrected) {
      svg->Element("circle",
                   {{"cx", SvgPx(x + 24)},
                    {"cy", SvgPx(*y)},
                    {"r", "3"},
                    {"fill", kCorrectedColour},
                    {"stroke", kCorrectedColour}});
    }
    svg->Text({{"x", SvgPx(x + 36)}, {"y", SvgPx(*y + 4)}, {"font-size", "12"}},
              marks.corrected ? "return error before / after, run id beside"
                              : "return error, run id beside");
    *y += 20;
  }
  *y += 10;
}

// The legend's text lines: source, robot, experiment, E_max before/after.
std::vector<std::string> LegendFacts(const CalibrationResult& result,
                                     const std::string& dataset_path,
                                     const std::string& method) {
  std::vector<std::string> lines;
  if (!dataset_path.empty()) {
    // Long paths keep their end, which names the dataset.
    const std::string path = PrintableText(dataset_path);
    lines.push_back("source: " + (path.size() > 52
                                      ? "..." + path.substr(path.size() - 49)
                                      : path));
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
    lines.push_back("E_max,syst before: " +
                    Metres(result.before->e_max_syst_m));
  }
  const MethodEstimate* chosen = result.Find(method);
  if (chosen != nullptr && chosen->after.has_value()) {
    lines.push_back("E_max,syst after " + method + ": " +
                    Metres(chosen->after->e_max_syst_m));
  }
  return lines;
}

// One row of the methods table.
struct MethodRow {
  std::vector<std::string> cells;  // method, E_b, E_d, E_max after / E_s.
  bool bold = false;
  const char* colour = "#000000";
  bool detail = false;  // A smaller line of std under its method's row.
};

// "+- 1.2e-05", or "" without a std.
std::string PlusMinus(double std) {
  return std > 0.0 ? "\u00b1 " + FormatSignificant(std, 2) : "";
}

// An estimate's row and, when it has std, the line of std under it.
void AddEstimateRows(const MethodEstimate& estimate,
                     const CalibrationResult& result,
                     bool chosen,
                     std::vector<MethodRow>* rows) {
  if (!estimate.usable) {
    rows->push_back(
        {{estimate.method, "not usable", "", ""}, chosen, "#999999", false});
    return;
  }
  const bool trajectories = result.type == ExperimentType::kTrajectories;
  const std::optional<double> e_s = estimate.EstimatedScale();
  std::string last = "-";
  if (trajectories && e_s) last = Fixed(*e_s, 6);
  if (!trajectories && estimate.after) {
    last = Metres(estimate.after->e_max_syst_m);
  }
  rows->push_back(
      {{estimate.method, Fixed(estimate.e_b, 6), Fixed(estimate.e_d, 6), last},
       chosen,
       chosen ? kCorrectedColour : "#000000",
       false});
  if (estimate.refinement && estimate.refinement->result.usable) {
    const RefinementResult& r = estimate.refinement->result;
    rows->push_back({{"",
                      PlusMinus(r.e_b_std),
                      PlusMinus(r.e_d_std),
                      trajectories && e_s ? PlusMinus(r.e_s_std) : ""},
                     false,
                     "#555555",
                     true});
  }
}

std::vector<MethodRow> MethodRows(const CalibrationResult& result,
                                  const std::string& method) {
  std::vector<MethodRow> rows;
  for (const MethodEstimate& estimate : result.estimates) {
    AddEstimateRows(estimate, result, estimate.method == method, &rows);
  }
  const bool trajectories = result.type == ExperimentType::kTrajectories;
  if (result.has_truth) {
    rows.push_back({{"truth",
                     Fixed(result.truth.e_b, 6),
                     Fixed(result.truth.e_d, 6),
                     trajectories ? Fixed(result.truth.e_s, 6) : ""},
                    false,
                    "#555555",
                    false});
  }
  if (result.before.has_value()) {
    rows.push_back({{"(before)", "1", "1", Metres(result.before->e_max_syst_m)},
                    false,
                    kNominalColour,
                    false});
  }
  return rows;
}

}  // namespace

LegendMarks MarksOf(const RunGroups& groups, bool has_corrected) {
  LegendMarks marks;
  marks.corrected = has_corrected;
  for (const RunGroup* group :
       {&groups.cw, &groups.ccw, &groups.trajectories}) {
    for (const RunPlot& run : group->runs) {
      marks.truth_paths |= run.truth.size() >= 2;  // Drawn as a polyline.
      marks.ends |= run.has_end;
    }
    marks.errors |= !group->errors.empty();
  }
  return marks;
}

void DrawLegend(const CalibrationResult& result,
                const std::string& dataset_path,
                const std::string& method,
                const LegendMarks& marks,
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
  DrawLegendMarks(method, marks, x, &y, svg);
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
    if (row.detail) y -= 6;  // Close under its method's row.
    for (size_t i = 0; i < row.cells.size() && i < 4; ++i) {
      if (row.cells[i].empty()) continue;
      SvgWriter::Attributes attributes = {
          {"x", SvgPx(columns_px[i])},
          {"y", SvgPx(y)},
          {"font-size", row.detail ? "10" : "12"},
          {"font-family", "DejaVu Sans Mono, monospace"},
          {"fill", row.colour}};
      if (row.bold) attributes.push_back({"font-weight", "bold"});
      svg->Text(attributes, row.cells[i]);
    }
    y += row.detail ? 18 : 20;
  };
  const bool trajectories = result.type == ExperimentType::kTrajectories;
  draw_row({{"method", "E_b", "E_d", trajectories ? "E_s" : "E_max after"},
            true,
            "#000000",
            false});
  svg->Element("line",
               {{"x1", SvgPx(left_px + 10)},
                {"y1", SvgPx(y - 14)},
                {"x2", SvgPx(left_px + 390)},
                {"y2", SvgPx(y - 14)},
                {"stroke", "#888888"}});
  for (const MethodRow& row : MethodRows(result, method)) draw_row(row);
  y += 6;
  for (const char* note :
       {"E_b = b/b_n, E_d = D_R/D_L; E_max,syst = max(r_cg,cw, r_cg,ccw)",
        "E_s = D_a/D_a,n (trajectories); \u00b1: 1 sigma of the refinement"}) {
    svg->Text({{"x", SvgPx(left_px + 10)},
               {"y", SvgPx(y)},
               {"font-size", "10"},
               {"fill", "#555555"}},
              note);
    y += 13;
  }
  svg->Close("g");
}

}  // namespace odocal::internal
