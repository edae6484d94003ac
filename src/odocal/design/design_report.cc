// The human-readable outputs of the track-design study (odocal/track_design.h):
// the SVG report, the text table and the failure warnings.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "odocal/track_design.h"
#include "odocal/util/svg_plot.h"

namespace odocal {
namespace {

using internal::SvgPanel;
using internal::SvgSeries;

// printf into a std::string; lines of the table are far below the buffer.
template <typename... Args>
std::string Format(const char* format, Args... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, args...);
  return buffer;
}

std::vector<double> Sides(const DesignResult& result) {
  std::vector<double> sides;
  for (const SideResult& side : result.sides) sides.push_back(side.side_m);
  return sides;
}

// A log x axis when the sides span a decade or more.
bool SidesSpanADecade(const std::vector<double>& sides) {
  return !sides.empty() &&
         *std::max_element(sides.begin(), sides.end()) >=
             10.0 * *std::min_element(sides.begin(), sides.end());
}

// One series per method of 'field' against the side: NaN (a gap) where the
// method failed in every trial.
void AddMethodSeries(const DesignResult& result,
                     const std::vector<double>& sides,
                     double MethodStats::*field,
                     SvgPanel* panel) {
  for (size_t m = 0; m < result.methods.size(); ++m) {
    SvgSeries series{result.methods[m], sides, {}, false, ""};
    for (const SideResult& side : result.sides) {
      const bool has_stats =
          m < side.methods.size() && side.methods[m].HasStats(result.trials);
      series.y.push_back(has_stats ? side.methods[m].*field
                                   : std::numeric_limits<double>::quiet_NaN());
    }
    panel->series.push_back(series);
  }
}

// The RMSE panel of E_b or E_d: one line per method and the dashed CRLB.
SvgPanel RmsePanel(const DesignResult& result,
                   const std::string& parameter,
                   double MethodStats::*rmse,
                   double CramerRaoBound::*crlb_std) {
  const std::vector<double> sides = Sides(result);
  SvgPanel panel{parameter + " RMSE (dashed: Cramer-Rao bound)",
                 "square side L (m)",
                 "RMSE of " + parameter,
                 SidesSpanADecade(sides),
                 true,
                 {}};
  AddMethodSeries(result, sides, rmse, &panel);
  SvgSeries crlb{"CRLB", sides, {}, true, "#000"};
  for (const SideResult& side : result.sides) {
    crlb.y.push_back(side.crlb.*crlb_std);
  }
  panel.series.push_back(crlb);
  return panel;
}

// The validation error per method, with the uncalibrated robot's as a
// dashed line.
SvgPanel ValidationPanel(const DesignResult& result) {
  const std::vector<double> sides = Sides(result);
  SvgPanel panel{"Validation error on the " +
                     Format("%g", result.validation_side_m) + " m square",
                 "calibration square side L (m)",
                 "mean CW/CCW final position error (m)",
                 SidesSpanADecade(sides),
                 true,
                 {}};
  AddMethodSeries(result, sides, &MethodStats::validation_error_m, &panel);
  panel.series.push_back(
      {"uncalibrated",
       sides,
       std::vector<double>(sides.size(), result.uncalibrated.MeanM()),
       true,
       "#888"});
  return panel;
}

std::string TableRow(const SideResult& side,
                     const MethodStats& stats,
                     int trials) {
  if (!stats.HasStats(trials)) {
    return Format("%-8g %-11s %-10s %10s %10s %10s %10s %12s %7d\n",
                  side.side_m,
                  stats.method.c_str(),
                  "",
                  "-",
                  "-",
                  "-",
                  "-",
                  "-",
                  stats.failures);
  }
  return Format("%-8g %-11s %-10s %10.3e %10.3e %10.2e %10.2e %12.4f %7d\n",
                side.side_m,
                stats.method.c_str(),
                "",
                stats.e_b_rmse,
                stats.e_d_rmse,
                stats.e_b_bias,
                stats.e_d_bias,
                stats.validation_error_m,
                stats.failures);
}

}  // namespace

std::string DesignReportSvg(const DesignResult& result) {
  return internal::RenderSvgFigure(
      "odocal design-track: " + std::to_string(result.trials) +
          " trials per side",
      {ValidationPanel(result),
       RmsePanel(
           result, "E_b", &MethodStats::e_b_rmse, &CramerRaoBound::e_b_std),
       RmsePanel(
           result, "E_d", &MethodStats::e_d_rmse, &CramerRaoBound::e_d_std)});
}

std::string FormatDesignTable(const DesignResult& result) {
  std::ostringstream out;
  out << Format("%-8s %-11s %-10s %10s %10s %10s %10s %12s %7s\n",
                "side_m",
                "method",
                "",
                "E_b_rmse",
                "E_d_rmse",
                "E_b_bias",
                "E_d_bias",
                "validation_m",
                "failed");
  for (const SideResult& side : result.sides) {
    out << Format("%-8g %-11s %-10s %10.3e %10.3e %10s %10s %12s %7s\n",
                  side.side_m,
                  "crlb",
                  "",
                  side.crlb.e_b_std,
                  side.crlb.e_d_std,
                  "",
                  "",
                  "",
                  "");
    for (const MethodStats& stats : side.methods) {
      out << TableRow(side, stats, result.trials);
    }
  }
  out << Format(
      "uncalibrated validation error on the %g m square: %.4f m "
      "(CW %.4f, CCW %.4f)\n",
      result.validation_side_m,
      result.uncalibrated.MeanM(),
      result.uncalibrated.cw_m,
      result.uncalibrated.ccw_m);
  out << "recommended side:\n";
  for (const auto& [method, side_m] : result.recommended) {
    out << Format("  %-11s %g m\n", method.c_str(), side_m);
  }
  return out.str();
}

std::vector<std::string> DesignFailureWarnings(const DesignResult& result) {
  std::vector<std::string> warnings;
  for (const SideResult& side : result.sides) {
    for (const MethodStats& stats : side.methods) {
      if (stats.failures == 0) continue;
      std::ostringstream line;
      line << stats.method << " failed in " << stats.failures << " of "
           << result.trials << " trials at side " << side.side_m
           << " m (first: " << stats.first_failure << ")";
      warnings.push_back(line.str());
    }
  }
  return warnings;
}

}  // namespace odocal
