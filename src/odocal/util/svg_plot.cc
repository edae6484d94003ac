#include "odocal/util/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace odocal::internal {
namespace {

constexpr double kPanelWidth = 500.0;
constexpr double kPanelHeight = 340.0;
constexpr double kMarginLeft = 72.0;
constexpr double kMarginRight = 140.0;  // Room for the legend.
constexpr double kMarginTop = 34.0;
constexpr double kMarginBottom = 48.0;
constexpr double kTitleHeight = 30.0;

const char* const kPalette[] = {"#1f77b4",
                                "#d62728",
                                "#2ca02c",
                                "#ff7f0e",
                                "#9467bd",
                                "#8c564b",
                                "#e377c2",
                                "#7f7f7f",
                                "#bcbd22",
                                "#17becf"};

std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  return buffer;
}

std::string TickLabel(double value) {
  char buffer[32];
  if (value == 0.0) return "0";
  const double magnitude = std::abs(value);
  if (magnitude >= 1e4 || magnitude < 1e-3) {
    std::snprintf(buffer, sizeof(buffer), "%.0e", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%g", value);
  }
  return buffer;
}

bool Usable(double value, bool log_axis) {
  return std::isfinite(value) && (!log_axis || value > 0.0);
}

// Axis range and ticks in data units.
struct Axis {
  bool log = false;
  double lo = 0.0;  // In transformed units (log10 for log axes).
  double hi = 1.0;
  std::vector<double> ticks;  // Data units.

  double Transform(double v) const { return log ? std::log10(v) : v; }
  double Fraction(double v) const { return (Transform(v) - lo) / (hi - lo); }
};

Axis MakeAxis(double min_value, double max_value, bool log_axis) {
  Axis axis;
  axis.log = log_axis;
  if (!(min_value <= max_value)) {  // No data.
    min_value = log_axis ? 1.0 : 0.0;
    max_value = log_axis ? 10.0 : 1.0;
  }
  if (log_axis) {
    double lo = std::floor(std::log10(min_value));
    double hi = std::ceil(std::log10(max_value));
    if (hi <= lo) hi = lo + 1.0;
    axis.lo = lo;
    axis.hi = hi;
    const int step = std::max(1, static_cast<int>(std::ceil((hi - lo) / 8.0)));
    for (double e = lo; e <= hi + 1e-9; e += step) {
      axis.ticks.push_back(std::pow(10.0, e));
      // Few decades: label 2 and 5 times each decade too.
      if (hi - lo <= 3.0 && e < hi - 1e-9) {
        axis.ticks.push_back(2.0 * std::pow(10.0, e));
        axis.ticks.push_back(5.0 * std::pow(10.0, e));
      }
    }
    return axis;
  }
  if (min_value > 0.0 && min_value < 0.5 * max_value) min_value = 0.0;
  if (max_value == min_value) {
    const double pad = min_value == 0.0 ? 1.0 : 0.1 * std::abs(min_value);
    min_value -= pad;
    max_value += pad;
  }
  const double raw_step = (max_value - min_value) / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = magnitude;
  for (double candidate : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (candidate * magnitude >= raw_step) {
      step = candidate * magnitude;
      break;
    }
  }
  axis.lo = std::floor(min_value / step) * step;
  axis.hi = std::ceil(max_value / step) * step;
  for (double t = axis.lo; t <= axis.hi + 0.5 * step; t += step) {
    axis.ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return axis;
}

void RenderPanel(const SvgPanel& panel,
                 double x0,
                 double y0,
                 std::ostringstream& svg) {
  double min_x = std::numeric_limits<double>::infinity();
  double max_x = -min_x;
  double min_y = min_x;
  double max_y = -min_x;
  for (const SvgSeries& series : panel.series) {
    for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      if (!Usable(series.x[i], panel.log_x) ||
          !Usable(series.y[i], panel.log_y)) {
        continue;
      }
      min_x = std::min(min_x, series.x[i]);
      max_x = std::max(max_x, series.x[i]);
      min_y = std::min(min_y, series.y[i]);
      max_y = std::max(max_y, series.y[i]);
    }
  }
  const Axis ax = MakeAxis(min_x, max_x, panel.log_x);
  const Axis ay = MakeAxis(min_y, max_y, panel.log_y);
  const double left = x0 + kMarginLeft;
  const double top = y0 + kMarginTop;
  const double width = kPanelWidth - kMarginLeft - kMarginRight;
  const double height = kPanelHeight - kMarginTop - kMarginBottom;
  const auto px = [&](double v) { return left + ax.Fraction(v) * width; };
  const auto py = [&](double v) {
    return top + height - ay.Fraction(v) * height;
  };

  svg << "<text x=\"" << Num(left + 0.5 * width) << "\" y=\"" << Num(y0 + 20)
      << "\" text-anchor=\"middle\" font-size=\"13\">" << SvgEscape(panel.title)
      << "</text>\n";
  svg << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\""
      << Num(width) << "\" height=\"" << Num(height)
      << "\" fill=\"none\" stroke=\"#000\"/>\n";
  for (double t : ax.ticks) {
    const double x = px(t);
    svg << "<line x1=\"" << Num(x) << "\" y1=\"" << Num(top) << "\" x2=\""
        << Num(x) << "\" y2=\"" << Num(top + height)
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << Num(x) << "\" y=\"" << Num(top + height + 15)
        << "\" text-anchor=\"middle\" font-size=\"10\">" << TickLabel(t)
        << "</text>\n";
  }
  for (double t : ay.ticks) {
    const double y = py(t);
    svg << "<line x1=\"" << Num(left) << "\" y1=\"" << Num(y) << "\" x2=\""
        << Num(left + width) << "\" y2=\"" << Num(y)
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << Num(left - 4) << "\" y=\"" << Num(y + 3)
        << "\" text-anchor=\"end\" font-size=\"10\">" << TickLabel(t)
        << "</text>\n";
  }
  svg << "<text x=\"" << Num(left + 0.5 * width) << "\" y=\""
      << Num(top + height + 36) << "\" text-anchor=\"middle\" font-size=\"11\">"
      << SvgEscape(panel.x_label) << "</text>\n";
  const double label_x = x0 + 14;
  const double label_y = top + 0.5 * height;
  svg << "<text x=\"" << Num(label_x) << "\" y=\"" << Num(label_y)
      << "\" text-anchor=\"middle\" font-size=\"11\" transform=\"rotate(-90 "
      << Num(label_x) << " " << Num(label_y) << ")\">"
      << SvgEscape(panel.y_label) << "</text>\n";

  for (size_t s = 0; s < panel.series.size(); ++s) {
    const SvgSeries& series = panel.series[s];
    const std::string color =
        series.color.empty()
            ? kPalette[s % (sizeof(kPalette) / sizeof(*kPalette))]
            : series.color;
    const std::string dash =
        series.dashed ? " stroke-dasharray=\"6,4\"" : std::string();
    std::vector<std::string> pieces;
    std::string current;
    for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      if (!Usable(series.x[i], panel.log_x) ||
          !Usable(series.y[i], panel.log_y)) {
        if (!current.empty()) pieces.push_back(current);
        current.clear();
        continue;
      }
      const double x = px(series.x[i]);
      const double y = py(series.y[i]);
      current += Num(x) + "," + Num(y) + " ";
      svg << "<circle cx=\"" << Num(x) << "\" cy=\"" << Num(y)
          << "\" r=\"2.5\" fill=\"" << color << "\"/>\n";
    }
    if (!current.empty()) pieces.push_back(current);
    for (const std::string& points : pieces) {
      svg << "<polyline fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.5\"" << dash << " points=\"" << points
          << "\"/>\n";
    }
    const double ly = top + 10 + 16.0 * double(s);
    const double lx = left + width + 10;
    svg << "<line x1=\"" << Num(lx) << "\" y1=\"" << Num(ly) << "\" x2=\""
        << Num(lx + 20) << "\" y2=\"" << Num(ly) << "\" stroke=\"" << color
        << "\" stroke-width=\"1.5\"" << dash << "/>\n";
    svg << "<text x=\"" << Num(lx + 24) << "\" y=\"" << Num(ly + 4)
        << "\" font-size=\"10\">" << SvgEscape(series.name) << "</text>\n";
  }
}

}  // namespace

std::string SvgEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') out += c;
    }
  }
  return out;
}

std::string SvgPx(double value_px) { return Num(value_px); }

SvgWriter::SvgWriter() : svg_("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n") {}

void SvgWriter::StartTag(const std::string& tag, const Attributes& attributes) {
  svg_ += '<';
  svg_ += tag;
  for (const auto& [name, value] : attributes) {
    svg_ += ' ' + name + "=\"" + SvgEscape(value) + '"';
  }
}

void SvgWriter::Open(const std::string& tag, const Attributes& attributes) {
  StartTag(tag, attributes);
  svg_ += ">\n";
}

void SvgWriter::Close(const std::string& tag) { svg_ += "</" + tag + ">\n"; }

void SvgWriter::Element(const std::string& tag, const Attributes& attributes) {
  StartTag(tag, attributes);
  svg_ += "/>\n";
}

void SvgWriter::Text(const Attributes& attributes, const std::string& text) {
  StartTag("text", attributes);
  svg_ += '>' + SvgEscape(text) + "</text>\n";
}

std::string RenderSvgFigure(const std::string& title,
                            const std::vector<SvgPanel>& panels,
                            int columns) {
  const int num_panels = std::max<int>(1, static_cast<int>(panels.size()));
  if (columns <= 0) columns = num_panels;
  const int rows = (num_panels + columns - 1) / columns;
  const double width = kPanelWidth * std::min(columns, num_panels);
  const double height = kTitleHeight + kPanelHeight * rows;
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Num(width)
      << "\" height=\"" << Num(height) << "\" viewBox=\"0 0 " << Num(width)
      << " " << Num(height) << "\" font-family=\"sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
      << "<text x=\"" << Num(0.5 * width)
      << "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">"
      << SvgEscape(title) << "</text>\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    const double x0 = kPanelWidth * double(int(i) % columns);
    const double y0 = kTitleHeight + kPanelHeight * double(int(i) / columns);
    RenderPanel(panels[i], x0, y0, svg);
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace odocal::internal
