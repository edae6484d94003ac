// RenderCalibrationReportSvg: the report's page layout (report.h); the
// panels are in report_panels.cc, the run data in report_runs.cc.
#include "odocal/report.h"

#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/fleet/report_legend.h"
#include "odocal/fleet/report_panels.h"
#include "odocal/fleet/report_runs.h"
#include "odocal/fleet/text_format.h"
#include "odocal/util/fail.h"
#include "odocal/util/svg_plot.h"

namespace odocal {
namespace {

using internal::Fail;

using internal::kReportPanelPx;
using internal::RunGroup;
using internal::SvgPx;
using internal::SvgWriter;

constexpr double kTitlePx = 50.0;  // Height of the title band.

// The columns: CW and CCW (also when empty, unless the dataset only has
// trajectories), then the trajectories.
std::vector<const RunGroup*> Columns(const internal::RunGroups& groups) {
  std::vector<const RunGroup*> columns;
  if (!groups.cw.runs.empty() || !groups.ccw.runs.empty() ||
      groups.trajectories.runs.empty()) {
    columns.push_back(&groups.cw);
    columns.push_back(&groups.ccw);
  }
  if (!groups.trajectories.runs.empty()) {
    columns.push_back(&groups.trajectories);
  }
  return columns;
}

void StartDocument(const std::string& dataset_name,
                   double width_px,
                   double height_px,
                   SvgWriter* svg) {
  svg->Open("svg",
            {{"xmlns", "http://www.w3.org/2000/svg"},
             {"version", "1.1"},
             {"width", SvgPx(width_px)},
             {"height", SvgPx(height_px)},
             {"viewBox", "0 0 " + SvgPx(width_px) + " " + SvgPx(height_px)},
             {"font-family", "DejaVu Sans, Arial, sans-serif"}});
  svg->Element("rect",
               {{"x", "0"},
                {"y", "0"},
                {"width", SvgPx(width_px)},
                {"height", SvgPx(height_px)},
                {"fill", "#fafafa"}});
  svg->Open("g", {{"id", "title"}});
  svg->Text(
      {{"x", "20"}, {"y", "32"}, {"font-size", "20"}, {"font-weight", "bold"}},
      "odocal calibration report: " + PrintableText(dataset_name));
  svg->Close("g");
}

}  // namespace

std::string ReportMethod(const CalibrationResult& result,
                         const ReportOptions& options) {
  if (!options.method.empty()) {
    const MethodEstimate* estimate = result.Find(options.method);
    return estimate != nullptr && estimate->usable ? options.method : "";
  }
  const MethodEstimate* ros =
      result.ros_method.empty() ? nullptr : result.Find(result.ros_method);
  if (ros != nullptr && ros->usable) return result.ros_method;
  for (const MethodEstimate& estimate : result.estimates) {
    if (estimate.usable) return estimate.method;
  }
  return "";
}

bool RenderCalibrationReportSvg(const Dataset& dataset,
                                const CalibrationResult& result,
                                const ReportOptions& options,
                                std::string* svg,
                                std::string* error) {
  CHECK(svg != nullptr) << "RenderCalibrationReportSvg: null svg";
  const std::string method = ReportMethod(result, options);
  if (!options.method.empty() && method.empty()) {
    return Fail(error,
                "report: method \"" + options.method +
                    "\" was not estimated or is not usable");
  }
  const bool has_corrected = !method.empty();
  const internal::RunGroups groups =
      internal::GroupRuns(dataset, result, method);
  if (groups.empty()) {
    return Fail(error,
                dataset.source_path +
                    ": report: no run with an encoder log or a commanded "
                    "square");
  }
  const std::vector<const RunGroup*> columns = Columns(groups);

  const double width_px =
      kReportPanelPx * static_cast<double>(columns.size() + 1);
  const double height_px = kTitlePx + 2.0 * kReportPanelPx + 50.0;
  SvgWriter writer;
  StartDocument(result.dataset_name, width_px, height_px, &writer);
  for (size_t i = 0; i < columns.size(); ++i) {
    const double left_px = kReportPanelPx * static_cast<double>(i);
    DrawPathsPanel(*columns[i], left_px, kTitlePx, has_corrected, &writer);
    DrawScatterPanel(*columns[i], left_px, kTitlePx + kReportPanelPx, &writer);
  }
  const double right_px = kReportPanelPx * static_cast<double>(columns.size());
  DrawLegend(result,
             dataset.source_path,
             method,
             internal::MarksOf(groups, has_corrected),
             right_px,
             kTitlePx,
             &writer);
  DrawMethodsTable(
      result, method, right_px, kTitlePx + kReportPanelPx, &writer);
  writer.Text({{"x", "20"},
               {"y", SvgPx(height_px - 16)},
               {"font-size", "10"},
               {"fill", "#555555"}},
              "Positions in metres in each run's frame (start pose at the "
              "origin heading +x, y left, seen from above); both axes of a "
              "panel share one scale.");
  writer.Close("svg");
  *svg = writer.svg();
  return true;
}

bool RenderCalibrationReportSvg(const Dataset& dataset,
                                const CalibrationResult& result,
                                std::string* svg,
                                std::string* error) {
  return RenderCalibrationReportSvg(
      dataset, result, ReportOptions(), svg, error);
}

}  // namespace odocal
