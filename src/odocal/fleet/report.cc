#include "odocal/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "odocal/odometry.h"

namespace odocal {
namespace {

constexpr double kPanelPx = 400.0;    // Width and height of a grid cell.
constexpr double kPlotPx = 320.0;     // Side of the square plot area.
constexpr double kPlotLeftPx = 58.0;  // Plot area offset inside a cell.
constexpr double kPlotTopPx = 34.0;
constexpr double kTitlePx = 50.0;        // Height of the title band.
constexpr int kMaxPolylinePoints = 400;  // Downsampling of long logs.
// Smallest half-range of an axis: keeps a panel whose points all coincide
// (e.g. noise-free errors after correction, ~1e-12 m) readable.
constexpr double kMinHalfRangeM = 1e-3;

const char kNominalColour[] = "#d62728";
const char kCorrectedColour[] = "#1f77b4";
const char kMeasuredColour[] = "#222222";

std::string Px(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  return buffer;
}

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string Escape(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 text.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') escaped += c;
    }
  }
  return escaped;
}

bool Finite(const Pose2& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m);
}

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

// Axis-aligned bounds of the points of a panel.
struct Bounds {
  bool empty = true;
  double min_x_m = 0.0, max_x_m = 0.0, min_y_m = 0.0, max_y_m = 0.0;
  void Add(double x_m, double y_m) {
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
};

// 1, 2 or 5 times a power of ten, close to 'raw'.
double NiceStep(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  if (fraction < 1.5) return power;
  if (fraction < 3.5) return 2.0 * power;
  if (fraction < 7.5) return 5.0 * power;
  return 10.0 * power;
}

// A square plot area with one scale for both axes: metres -> pixels, x to
// the right, y up.
class PlotArea {
 public:
  PlotArea(double left_px, double top_px, const Bounds& bounds) {
    left_px_ = left_px;
    top_px_ = top_px;
    double centre_x_m = 0.0, centre_y_m = 0.0, half_m = kMinHalfRangeM;
    if (!bounds.empty) {
      centre_x_m = 0.5 * (bounds.min_x_m + bounds.max_x_m);
      centre_y_m = 0.5 * (bounds.min_y_m + bounds.max_y_m);
      half_m = 0.5 * std::max(bounds.max_x_m - bounds.min_x_m,
                              bounds.max_y_m - bounds.min_y_m);
      half_m = std::max(half_m * 1.08, kMinHalfRangeM);  // 8 % margin.
    }
    min_x_m_ = centre_x_m - half_m;
    max_y_m_ = centre_y_m + half_m;
    span_m_ = 2.0 * half_m;
    scale_px_per_m_ = kPlotPx / span_m_;
  }

  double X(double x_m) const {
    return left_px_ + (x_m - min_x_m_) * scale_px_per_m_;
  }
  double Y(double y_m) const {
    return top_px_ + (max_y_m_ - y_m) * scale_px_per_m_;
  }

  // Frame, grid lines and tick labels.
  void DrawAxes(const std::string& x_label,
                const std::string& y_label,
                std::string* svg) const {
    const double step_m = NiceStep(span_m_ / 5.0);
    const int decimals =
        std::max(0, static_cast<int>(-std::floor(std::log10(step_m) + 1e-9)));
    std::string& out = *svg;
    out += "<g class=\"axes\">\n";
    out += "<rect x=\"" + Px(left_px_) + "\" y=\"" + Px(top_px_) +
           "\" width=\"" + Px(kPlotPx) + "\" height=\"" + Px(kPlotPx) +
           "\" fill=\"#ffffff\" stroke=\"#888888\"/>\n";
    const double min_y_m = max_y_m_ - span_m_;
    const double max_x_m = min_x_m_ + span_m_;
    for (double v = std::ceil(min_x_m_ / step_m) * step_m; v <= max_x_m;
         v += step_m) {
      const double x = X(v);
      out += "<line x1=\"" + Px(x) + "\" y1=\"" + Px(top_px_) + "\" x2=\"" +
             Px(x) + "\" y2=\"" + Px(top_px_ + kPlotPx) +
             "\" stroke=\"#e6e6e6\"/>\n";
      out += "<text x=\"" + Px(x) + "\" y=\"" + Px(top_px_ + kPlotPx + 14) +
             "\" text-anchor=\"middle\" font-size=\"10\">" +
             Fixed(std::abs(v) < 0.5 * step_m ? 0.0 : v, decimals) +
             "</text>\n";
    }
    for (double v = std::ceil(min_y_m / step_m) * step_m; v <= max_y_m_;
         v += step_m) {
      const double y = Y(v);
      out += "<line x1=\"" + Px(left_px_) + "\" y1=\"" + Px(y) + "\" x2=\"" +
             Px(left_px_ + kPlotPx) + "\" y2=\"" + Px(y) +
             "\" stroke=\"#e6e6e6\"/>\n";
      out += "<text x=\"" + Px(left_px_ - 4) + "\" y=\"" + Px(y + 3.5) +
             "\" text-anchor=\"end\" font-size=\"10\">" +
             Fixed(std::abs(v) < 0.5 * step_m ? 0.0 : v, decimals) +
             "</text>\n";
    }
    out += "<text x=\"" + Px(left_px_ + 0.5 * kPlotPx) + "\" y=\"" +
           Px(top_px_ + kPlotPx + 30) +
           "\" text-anchor=\"middle\" font-size=\"11\">" + Escape(x_label) +
           "</text>\n";
    const double label_x = left_px_ - 44, label_y = top_px_ + 0.5 * kPlotPx;
    out +=
        "<text x=\"" + Px(label_x) + "\" y=\"" + Px(label_y) +
        "\" text-anchor=\"middle\" font-size=\"11\" transform=\"rotate(-90 " +
        Px(label_x) + " " + Px(label_y) + ")\">" + Escape(y_label) +
        "</text>\n";
    out += "</g>\n";
  }

  void Polyline(const std::vector<Point>& points,
                const char* colour,
                double width_px,
                const char* dash,
                std::string* svg) const {
    if (points.size() < 2) return;
    std::string& out = *svg;
    out += "<polyline fill=\"none\" stroke=\"";
    out += colour;
    out += "\" stroke-width=\"" + Px(width_px) + "\"";
    if (dash != nullptr)
      out += std::string(" stroke-dasharray=\"") + dash + "\"";
    out += " points=\"";
    for (size_t i = 0; i < points.size(); ++i) {
      if (i > 0) out += ' ';
      out += Px(X(points[i].x_m)) + "," + Px(Y(points[i].y_m));
    }
    out += "\"/>\n";
  }

  void Circle(const Point& p,
              double radius_px,
              const char* colour,
              bool filled,
              std::string* svg) const {
    *svg += "<circle cx=\"" + Px(X(p.x_m)) + "\" cy=\"" + Px(Y(p.y_m)) +
            "\" r=\"" + Px(radius_px) + "\" fill=\"" +
            (filled ? std::string(colour) : std::string("none")) +
            "\" stroke=\"" + colour + "\" stroke-width=\"1.2\"/>\n";
  }

  void Cross(const Point& p,
             double half_px,
             const char* colour,
             double width_px,
             std::string* svg) const {
    const double x = X(p.x_m), y = Y(p.y_m);
    *svg += "<path d=\"M" + Px(x - half_px) + "," + Px(y - half_px) + " L" +
            Px(x + half_px) + "," + Px(y + half_px) + " M" + Px(x - half_px) +
            "," + Px(y + half_px) + " L" + Px(x + half_px) + "," +
            Px(y - half_px) + "\" stroke=\"" + colour + "\" stroke-width=\"" +
            Px(width_px) + "\" fill=\"none\"/>\n";
  }

 private:
  double left_px_ = 0.0, top_px_ = 0.0;
  double min_x_m_ = 0.0, max_y_m_ = 0.0, span_m_ = 1.0;
  double scale_px_per_m_ = 1.0;
};

// What the report shows of one run.
struct RunPlot {
  std::string id;
  std::vector<Point> nominal;    // Odometry with the nominal robot.
  std::vector<Point> corrected;  // Odometry with the corrected robot.
  std::vector<Point> truth;      // Ground-truth trajectory, if recorded.
  bool has_end = false;
  Point end;  // Measured end (or last ground-truth pose).
  bool has_errors = false;
  Point error_before;  // eps with the nominal robot.
  Point error_after;   // eps with the corrected robot.
};

std::vector<Point> Downsample(const std::vector<Pose2>& poses) {
  std::vector<Point> points;
  if (poses.empty()) return points;
  const size_t stride = std::max<size_t>(
      1, (poses.size() + kMaxPolylinePoints - 1) / kMaxPolylinePoints);
  for (size_t i = 0; i < poses.size(); i += stride) {
    if (Finite(poses[i])) points.push_back({poses[i].x_m, poses[i].y_m});
  }
  if ((poses.size() - 1) % stride != 0 && Finite(poses.back())) {
    points.push_back({poses.back().x_m, poses.back().y_m});
  }
  return points;
}

RunPlot MakeRunPlot(const DatasetRun& run,
                    const RobotParams& nominal,
                    const RobotParams* corrected) {
  RunPlot plot;
  plot.id = run.id;
  const std::vector<Pose2> nominal_poses =
      OdometryTrajectory(nominal, run.encoders);
  plot.nominal = Downsample(nominal_poses);
  std::vector<Pose2> corrected_poses;
  if (corrected != nullptr) {
    corrected_poses = OdometryTrajectory(*corrected, run.encoders);
    plot.corrected = Downsample(corrected_poses);
  }
  std::vector<Pose2> truth_poses;
  for (const TrajectorySample& sample : run.ground_truth) {
    truth_poses.push_back(sample.T_o_b);
  }
  plot.truth = Downsample(truth_poses);
  if (run.has_end && Finite(run.end)) {
    plot.has_end = true;
    plot.end = {run.end.x_m, run.end.y_m};
  } else if (!truth_poses.empty() && Finite(truth_poses.back())) {
    plot.has_end = true;
    plot.end = {truth_poses.back().x_m, truth_poses.back().y_m};
  }
  if (plot.has_end && !nominal_poses.empty() && Finite(nominal_poses.back())) {
    plot.has_errors = true;
    plot.error_before = {plot.end.x_m - nominal_poses.back().x_m,
                         plot.end.y_m - nominal_poses.back().y_m};
    plot.error_after = plot.error_before;
    if (!corrected_poses.empty() && Finite(corrected_poses.back())) {
      plot.error_after = {plot.end.x_m - corrected_poses.back().x_m,
                          plot.end.y_m - corrected_poses.back().y_m};
    } else {
      plot.has_errors = corrected == nullptr;
    }
  }
  return plot;
}

struct Group {
  Direction direction = Direction::kNone;
  std::string key;    // "cw", "ccw", "trajectories".
  std::string label;  // "CW", "CCW", "Trajectory".
  std::vector<RunPlot> runs;
};

std::string GroupStart(const std::string& id,
                       double left_px,
                       double top_px,
                       const std::string& title) {
  return "<g id=\"" + id + "\" class=\"panel\">\n<text x=\"" +
         Px(left_px + kPlotLeftPx) + "\" y=\"" + Px(top_px + 20) +
         "\" font-size=\"14\" font-weight=\"bold\">" + Escape(title) +
         "</text>\n";
}

void DrawPathsPanel(const Group& group,
                    double left_px,
                    double top_px,
                    bool has_corrected,
                    std::string* svg) {
  *svg += GroupStart(
      "paths-" + group.key, left_px, top_px, group.label + " runs: paths");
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
    *svg += "<text x=\"" + Px(left_px + kPlotLeftPx + 0.5 * kPlotPx) +
            "\" y=\"" + Px(top_px + kPlotTopPx + 0.5 * kPlotPx) +
            "\" text-anchor=\"middle\" font-size=\"12\">no " + group.label +
            " runs</text>\n";
  }
  *svg += "<g class=\"nominal\">\n";
  for (const RunPlot& run : group.runs) {
    area.Polyline(run.nominal, kNominalColour, 1.2, "5 3", svg);
  }
  *svg += "</g>\n<g class=\"corrected\">\n";
  if (has_corrected) {
    for (const RunPlot& run : group.runs) {
      area.Polyline(run.corrected, kCorrectedColour, 1.2, nullptr, svg);
    }
  }
  *svg += "</g>\n<g class=\"measured\">\n";
  for (const RunPlot& run : group.runs) {
    area.Polyline(run.truth, kMeasuredColour, 1.0, nullptr, svg);
    if (run.has_end) area.Cross(run.end, 4.0, kMeasuredColour, 1.4, svg);
  }
  *svg += "</g>\n";
  // The start pose: every run starts at the origin heading +x.
  const Point origin;
  area.Circle(origin, 3.0, kMeasuredColour, true, svg);
  *svg += "</g>\n";
}

void DrawScatterPanel(const Group& group,
                      double left_px,
                      double top_px,
                      bool has_corrected,
                      std::string* svg) {
  *svg += GroupStart(
      "scatter-" + group.key, left_px, top_px, group.label + " return errors");
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  Point before_cog, after_cog;
  int count = 0;
  for (const RunPlot& run : group.runs) {
    if (!run.has_errors) continue;
    bounds.Add(run.error_before.x_m, run.error_before.y_m);
    bounds.Add(run.error_after.x_m, run.error_after.y_m);
    before_cog.x_m += run.error_before.x_m;
    before_cog.y_m += run.error_before.y_m;
    after_cog.x_m += run.error_after.x_m;
    after_cog.y_m += run.error_after.y_m;
    ++count;
  }
  const PlotArea area(left_px + kPlotLeftPx, top_px + kPlotTopPx, bounds);
  area.DrawAxes("eps_x = x_measured - x_odometry (m)", "eps_y (m)", svg);
  const Point origin;
  area.Cross(origin, 6.0, "#999999", 1.0, svg);
  if (count == 0) {
    *svg +=
        "<text x=\"" + Px(left_px + kPlotLeftPx + 0.5 * kPlotPx) + "\" y=\"" +
        Px(top_px + kPlotTopPx + 0.5 * kPlotPx - 12) +
        "\" text-anchor=\"middle\" font-size=\"12\">no measured ends</text>\n";
  }
  *svg += "<g class=\"before\">\n";
  for (const RunPlot& run : group.runs) {
    if (run.has_errors) {
      area.Circle(run.error_before, 4.0, kNominalColour, false, svg);
    }
  }
  *svg += "</g>\n<g class=\"after\">\n";
  if (has_corrected) {
    for (const RunPlot& run : group.runs) {
      if (run.has_errors) {
        area.Circle(run.error_after, 3.0, kCorrectedColour, true, svg);
      }
    }
  }
  *svg += "</g>\n<g class=\"centres\">\n";
  if (count > 0) {
    before_cog = {before_cog.x_m / count, before_cog.y_m / count};
    after_cog = {after_cog.x_m / count, after_cog.y_m / count};
    area.Cross(before_cog, 7.0, kNominalColour, 2.4, svg);
    if (has_corrected) area.Cross(after_cog, 7.0, kCorrectedColour, 2.4, svg);
    // Above the plot area, right-aligned beside the panel title, so that
    // the text never hides a point.
    const double text_x = left_px + kPlotLeftPx + kPlotPx;
    const double text_y = top_px + 12;
    *svg += "<text x=\"" + Px(text_x) + "\" y=\"" + Px(text_y) +
            "\" font-size=\"10\" text-anchor=\"end\" fill=\"" + kNominalColour +
            "\">before: r_cg = " +
            Fixed(std::hypot(before_cog.x_m, before_cog.y_m), 4) +
            " m</text>\n";
    if (has_corrected) {
      *svg += "<text x=\"" + Px(text_x) + "\" y=\"" + Px(text_y + 13) +
              "\" font-size=\"10\" text-anchor=\"end\" fill=\"" +
              kCorrectedColour + "\">after: r_cg = " +
              Fixed(std::hypot(after_cog.x_m, after_cog.y_m), 4) +
              " m</text>\n";
    }
  }
  *svg += "</g>\n</g>\n";
}

void LegendLine(double x,
                double y,
                const char* colour,
                const char* dash,
                const std::string& label,
                std::string* svg) {
  *svg += "<line x1=\"" + Px(x) + "\" y1=\"" + Px(y) + "\" x2=\"" + Px(x + 28) +
          "\" y2=\"" + Px(y) + "\" stroke=\"" + colour +
          "\" stroke-width=\"1.6\"" +
          (dash != nullptr ? std::string(" stroke-dasharray=\"") + dash + "\""
                           : std::string()) +
          "/>\n<text x=\"" + Px(x + 36) + "\" y=\"" + Px(y + 4) +
          "\" font-size=\"12\">" + Escape(label) + "</text>\n";
}

void DrawLegend(const CalibrationResult& result,
                const std::string& dataset_path,
                const std::string& method,
                double left_px,
                double top_px,
                std::string* svg) {
  *svg += "<g id=\"legend\">\n<text x=\"" + Px(left_px + 10) + "\" y=\"" +
          Px(top_px + 20) +
          "\" font-size=\"14\" font-weight=\"bold\">Legend</text>\n";
  double y = top_px + 44;
  const double x = left_px + 10;
  LegendLine(x, y, kNominalColour, "5 3", "odometry, nominal parameters", svg);
  y += 20;
  LegendLine(x,
             y,
             kCorrectedColour,
             nullptr,
             method.empty() ? "odometry, corrected (no usable method)"
                            : "odometry, corrected by " + method,
             svg);
  y += 20;
  LegendLine(x, y, kMeasuredColour, nullptr, "ground truth", svg);
  y += 20;
  *svg += "<path d=\"M" + Px(x + 10) + "," + Px(y - 4) + " L" + Px(x + 18) +
          "," + Px(y + 4) + " M" + Px(x + 10) + "," + Px(y + 4) + " L" +
          Px(x + 18) + "," + Px(y - 4) + "\" stroke=\"" + kMeasuredColour +
          "\" stroke-width=\"1.4\"/>\n<text x=\"" + Px(x + 36) + "\" y=\"" +
          Px(y + 4) + "\" font-size=\"12\">measured end pose</text>\n";
  y += 20;
  *svg += "<circle cx=\"" + Px(x + 14) + "\" cy=\"" + Px(y) +
          "\" r=\"4\" fill=\"none\" stroke=\"" + kNominalColour +
          "\"/>\n<circle cx=\"" + Px(x + 24) + "\" cy=\"" + Px(y) +
          "\" r=\"3\" fill=\"" + kCorrectedColour + "\" stroke=\"" +
          kCorrectedColour + "\"/>\n<text x=\"" + Px(x + 36) + "\" y=\"" +
          Px(y + 4) +
          "\" font-size=\"12\">return error before / after; thick x: "
          "centre of gravity</text>\n";
  y += 30;
  auto line = [&](const std::string& text) {
    *svg += "<text x=\"" + Px(x) + "\" y=\"" + Px(y) + "\" font-size=\"12\">" +
            Escape(text) + "</text>\n";
    y += 17;
  };
  if (!dataset_path.empty()) {
    // Long paths keep their end, which names the dataset.
    line("source: " +
         (dataset_path.size() > 52
              ? "..." + dataset_path.substr(dataset_path.size() - 49)
              : dataset_path));
  }
  line("robot: D_L = " + Fixed(result.nominal.wheel_diameter_left_m, 4) +
       " m, D_R = " + Fixed(result.nominal.wheel_diameter_right_m, 4) +
       " m, b = " + Fixed(result.nominal.wheelbase_m, 4) + " m");
  if (result.type == ExperimentType::kUmbmark) {
    line("UMBmark square, side " + Fixed(result.side_m, 3) +
         " m: " + std::to_string(result.num_cw) + " CW + " +
         std::to_string(result.num_ccw) + " CCW runs");
  } else {
    line(std::to_string(result.num_trajectories) + " trajectory runs");
  }
  if (result.before.has_value()) {
    line("E_max,syst before: " + Fixed(result.before->e_max_syst_m, 4) + " m");
  }
  const MethodEstimate* chosen = result.Find(method);
  if (chosen != nullptr && chosen->after.has_value()) {
    line("E_max,syst after " + method + ": " +
         Fixed(chosen->after->e_max_syst_m, 4) + " m");
  }
  *svg += "</g>\n";
}

void DrawMethodsTable(const CalibrationResult& result,
                      const std::string& method,
                      double left_px,
                      double top_px,
                      std::string* svg) {
  *svg += "<g id=\"methods\">\n<text x=\"" + Px(left_px + 10) + "\" y=\"" +
          Px(top_px + 20) +
          "\" font-size=\"14\" font-weight=\"bold\">Methods</text>\n";
  const double columns_px[] = {
      left_px + 10, left_px + 118, left_px + 208, left_px + 298};
  double y = top_px + 44;
  auto row = [&](const std::vector<std::string>& cells,
                 bool bold,
                 const char* colour) {
    for (size_t i = 0; i < cells.size() && i < 4; ++i) {
      *svg += "<text x=\"" + Px(columns_px[i]) + "\" y=\"" + Px(y) +
              "\" font-size=\"12\" font-family=\"DejaVu Sans Mono, "
              "monospace\" fill=\"" +
              colour + "\"" + (bold ? " font-weight=\"bold\"" : "") + ">" +
              Escape(cells[i]) + "</text>\n";
    }
    y += 20;
  };
  row({"method", "E_b", "E_d", "E_max after"}, true, "#000000");
  *svg += "<line x1=\"" + Px(left_px + 10) + "\" y1=\"" + Px(y - 14) +
          "\" x2=\"" + Px(left_px + 390) + "\" y2=\"" + Px(y - 14) +
          "\" stroke=\"#888888\"/>\n";
  for (const MethodEstimate& estimate : result.estimates) {
    const bool chosen = estimate.method == method;
    if (!estimate.usable) {
      row({estimate.method, "not usable", "", ""}, chosen, "#999999");
      continue;
    }
    row({estimate.method,
         Fixed(estimate.e_b, 6),
         Fixed(estimate.e_d, 6),
         estimate.after.has_value()
             ? Fixed(estimate.after->e_max_syst_m, 4) + " m"
             : std::string("-")},
        chosen,
        chosen ? kCorrectedColour : "#000000");
  }
  if (result.has_truth) {
    row({"truth", Fixed(result.truth.e_b, 6), Fixed(result.truth.e_d, 6), ""},
        false,
        "#555555");
  }
  if (result.before.has_value()) {
    row({"(before)", "1", "1", Fixed(result.before->e_max_syst_m, 4) + " m"},
        false,
        kNominalColour);
  }
  y += 6;
  *svg += "<text x=\"" + Px(left_px + 10) + "\" y=\"" + Px(y) +
          "\" font-size=\"10\" fill=\"#555555\">E_b = b/b_n, E_d = D_R/D_L; "
          "E_max,syst = max(r_cg,cw, r_cg,ccw)</text>\n";
  *svg += "</g>\n";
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
  const std::string method = ReportMethod(result, options);
  if (!options.method.empty() && method.empty()) {
    *error = "report: method \"" + options.method +
             "\" was not estimated or is not usable";
    return false;
  }
  const MethodEstimate* chosen = method.empty() ? nullptr : result.Find(method);
  const RobotParams* corrected =
      chosen != nullptr ? &chosen->corrected : nullptr;

  Group cw{Direction::kCw, "cw", "CW", {}};
  Group ccw{Direction::kCcw, "ccw", "CCW", {}};
  Group trajectories{Direction::kNone, "trajectories", "Trajectory", {}};
  for (const DatasetRun& run : dataset.runs) {
    if (run.encoders.empty()) continue;
    RunPlot plot = MakeRunPlot(run, dataset.robot, corrected);
    switch (run.direction) {
      case Direction::kCw:
        cw.runs.push_back(std::move(plot));
        break;
      case Direction::kCcw:
        ccw.runs.push_back(std::move(plot));
        break;
      case Direction::kNone:
        trajectories.runs.push_back(std::move(plot));
        break;
    }
  }
  if (cw.runs.empty() && ccw.runs.empty() && trajectories.runs.empty()) {
    *error = dataset.source_path + ": report: no run with an encoder log";
    return false;
  }
  std::vector<const Group*> groups;
  if (!cw.runs.empty() || !ccw.runs.empty() || trajectories.runs.empty()) {
    groups.push_back(&cw);
    groups.push_back(&ccw);
  }
  if (!trajectories.runs.empty()) groups.push_back(&trajectories);

  const double width_px = kPanelPx * static_cast<double>(groups.size() + 1);
  const double height_px = kTitlePx + 2.0 * kPanelPx + 50.0;
  std::string& out = *svg;
  out.clear();
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         Px(width_px) + "\" height=\"" + Px(height_px) + "\" viewBox=\"0 0 " +
         Px(width_px) + " " + Px(height_px) +
         "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"" + Px(width_px) + "\" height=\"" +
         Px(height_px) + "\" fill=\"#fafafa\"/>\n";
  out +=
      "<g id=\"title\">\n<text x=\"20\" y=\"32\" font-size=\"20\" "
      "font-weight=\"bold\">odocal calibration report: " +
      Escape(result.dataset_name) + "</text>\n";
  out += "</g>\n";
  for (size_t i = 0; i < groups.size(); ++i) {
    const double left_px = kPanelPx * static_cast<double>(i);
    DrawPathsPanel(*groups[i], left_px, kTitlePx, corrected != nullptr, &out);
    DrawScatterPanel(
        *groups[i], left_px, kTitlePx + kPanelPx, corrected != nullptr, &out);
  }
  const double right_px = kPanelPx * static_cast<double>(groups.size());
  DrawLegend(result, dataset.source_path, method, right_px, kTitlePx, &out);
  DrawMethodsTable(result, method, right_px, kTitlePx + kPanelPx, &out);
  out += "<text x=\"20\" y=\"" + Px(height_px - 16) +
         "\" font-size=\"10\" fill=\"#555555\">Positions in metres in each "
         "run's frame (start pose at the origin heading +x, y left, seen from "
         "above); both axes of a panel share one scale.</text>\n";
  out += "</svg>\n";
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
