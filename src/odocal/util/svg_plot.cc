#include "odocal/util/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "odocal/util/utf8.h"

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

// Where a panel's plot area lies and how data map into it.
struct PanelFrame {
  Axis x_axis;
  Axis y_axis;
  double left = 0.0, top = 0.0;  // Plot area, px.
  double width = kPanelWidth - kMarginLeft - kMarginRight;
  double height = kPanelHeight - kMarginTop - kMarginBottom;

  double Px(double x) const { return left + x_axis.Fraction(x) * width; }
  double Py(double y) const {
    return top + height - y_axis.Fraction(y) * height;
  }
};

// The axes that hold every plottable point of 'panel', whose cell has its
// top left corner at (x0, y0).
PanelFrame MakePanelFrame(const SvgPanel& panel, double x0, double y0) {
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
  PanelFrame frame;
  frame.x_axis = MakeAxis(min_x, max_x, panel.log_x);
  frame.y_axis = MakeAxis(min_y, max_y, panel.log_y);
  frame.left = x0 + kMarginLeft;
  frame.top = y0 + kMarginTop;
  return frame;
}

// The panel's title, frame, grid lines, tick labels and axis labels.
void DrawPanelAxes(const SvgPanel& panel,
                   const PanelFrame& frame,
                   double x0,
                   double y0,
                   SvgWriter* svg) {
  const double left = frame.left, top = frame.top;
  const double width = frame.width, height = frame.height;
  svg->Text({{"x", Num(left + 0.5 * width)},
             {"y", Num(y0 + 20)},
             {"text-anchor", "middle"},
             {"font-size", "13"}},
            panel.title);
  svg->Element("rect",
               {{"x", Num(left)},
                {"y", Num(top)},
                {"width", Num(width)},
                {"height", Num(height)},
                {"fill", "none"},
                {"stroke", "#000"}});
  for (double t : frame.x_axis.ticks) {
    const std::string x = Num(frame.Px(t));
    svg->Element("line",
                 {{"x1", x},
                  {"y1", Num(top)},
                  {"x2", x},
                  {"y2", Num(top + height)},
                  {"stroke", "#ddd"}});
    svg->Text({{"x", x},
               {"y", Num(top + height + 15)},
               {"text-anchor", "middle"},
               {"font-size", "10"}},
              TickLabel(t));
  }
  for (double t : frame.y_axis.ticks) {
    const double y = frame.Py(t);
    svg->Element("line",
                 {{"x1", Num(left)},
                  {"y1", Num(y)},
                  {"x2", Num(left + width)},
                  {"y2", Num(y)},
                  {"stroke", "#ddd"}});
    svg->Text({{"x", Num(left - 4)},
               {"y", Num(y + 3)},
               {"text-anchor", "end"},
               {"font-size", "10"}},
              TickLabel(t));
  }
  svg->Text({{"x", Num(left + 0.5 * width)},
             {"y", Num(top + height + 36)},
             {"text-anchor", "middle"},
             {"font-size", "11"}},
            panel.x_label);
  const std::string label_x = Num(x0 + 14);
  const std::string label_y = Num(top + 0.5 * height);
  svg->Text({{"x", label_x},
             {"y", label_y},
             {"text-anchor", "middle"},
             {"font-size", "11"},
             {"transform", "rotate(-90 " + label_x + " " + label_y + ")"}},
            panel.y_label);
}

// Series 'index' of 'panel': a marker per point, a polyline per unbroken
// stretch, and its legend entry right of the plot area.
void DrawSeries(const SvgPanel& panel,
                size_t index,
                const PanelFrame& frame,
                SvgWriter* svg) {
  const SvgSeries& series = panel.series[index];
  const std::string color =
      series.color.empty()
          ? kPalette[index % (sizeof(kPalette) / sizeof(*kPalette))]
          : series.color;
  std::vector<std::string> pieces;
  std::string current;
  for (size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
    if (!Usable(series.x[i], panel.log_x) ||
        !Usable(series.y[i], panel.log_y)) {
      if (!current.empty()) pieces.push_back(current);
      current.clear();
      continue;
    }
    const std::string x = Num(frame.Px(series.x[i]));
    const std::string y = Num(frame.Py(series.y[i]));
    current += x + "," + y + " ";
    svg->Element("circle",
                 {{"cx", x}, {"cy", y}, {"r", "2.5"}, {"fill", color}});
  }
  if (!current.empty()) pieces.push_back(current);
  const auto stroke = [&](SvgWriter::Attributes attributes) {
    attributes.push_back({"stroke", color});
    attributes.push_back({"stroke-width", "1.5"});
    if (series.dashed) attributes.push_back({"stroke-dasharray", "6,4"});
    return attributes;
  };
  for (const std::string& points : pieces) {
    SvgWriter::Attributes attributes = stroke({{"fill", "none"}});
    attributes.push_back({"points", points});
    svg->Element("polyline", attributes);
  }
  const double ly = frame.top + 10 + 16.0 * static_cast<double>(index);
  const double lx = frame.left + frame.width + 10;
  svg->Element("line",
               stroke({{"x1", Num(lx)},
                       {"y1", Num(ly)},
                       {"x2", Num(lx + 20)},
                       {"y2", Num(ly)}}));
  svg->Text({{"x", Num(lx + 24)}, {"y", Num(ly + 4)}, {"font-size", "10"}},
            series.name);
}

void RenderPanel(const SvgPanel& panel, double x0, double y0, SvgWriter* svg) {
  const PanelFrame frame = MakePanelFrame(panel, x0, y0);
  DrawPanelAxes(panel, frame, x0, y0, svg);
  for (size_t s = 0; s < panel.series.size(); ++s) {
    DrawSeries(panel, s, frame, svg);
  }
}

}  // namespace

std::string SvgEscape(const std::string& text) {
  std::string out;
  size_t pos = 0;
  while (pos < text.size()) {
    char32_t c = 0;
    DecodeUtf8(text, &pos, &c);  // An invalid sequence becomes U+FFFD.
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
        // XML 1.0 Char: tab, LF, CR, U+0020-U+D7FF, U+E000-U+FFFD,
        // U+10000-U+10FFFF; the decoder yields no surrogates. LF and CR are
        // dropped too: one text line stays one line.
        if ((c >= 0x20 && c != 0xFFFE && c != 0xFFFF) || c == '\t') {
          AppendUtf8(c, &out);
        }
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

void SvgWriter::Title(const std::string& text) {
  svg_ += "<title>" + SvgEscape(text) + "</title>\n";
}

std::string RenderSvgFigure(const std::string& title,
                            const std::vector<SvgPanel>& panels,
                            int columns) {
  const int num_panels = std::max<int>(1, static_cast<int>(panels.size()));
  if (columns <= 0) columns = num_panels;
  const int rows = (num_panels + columns - 1) / columns;
  const double width = kPanelWidth * std::min(columns, num_panels);
  const double height = kTitleHeight + kPanelHeight * rows;
  SvgWriter svg;
  svg.Open("svg",
           {{"xmlns", "http://www.w3.org/2000/svg"},
            {"width", Num(width)},
            {"height", Num(height)},
            {"viewBox", "0 0 " + Num(width) + " " + Num(height)},
            {"font-family", "sans-serif"}});
  svg.Element("rect",
              {{"width", "100%"}, {"height", "100%"}, {"fill", "#fff"}});
  svg.Text({{"x", Num(0.5 * width)},
            {"y", "20"},
            {"text-anchor", "middle"},
            {"font-size", "15"}},
           title);
  for (size_t i = 0; i < panels.size(); ++i) {
    const int column = static_cast<int>(i) % columns;
    const int row = static_cast<int>(i) / columns;
    RenderPanel(panels[i],
                kPanelWidth * column,
                kTitleHeight + kPanelHeight * row,
                &svg);
  }
  svg.Close("svg");
  return svg.svg();
}

}  // namespace odocal::internal
