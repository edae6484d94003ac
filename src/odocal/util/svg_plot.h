// The one SVG writer of odocal: SvgWriter writes a document element by
// element, and everything odocal draws goes through it: the calibration
// report, and RenderSvgFigure, a line-plot figure for the paper's figures
// and the track design (panels side by side, each with linear or log axes,
// tick labels, a legend and one polyline with point markers per series).
// Text and attribute values are escaped, so that any bytes in a dataset name
// or run id give a valid XML document.
#ifndef ODOCAL_UTIL_SVG_PLOT_H_
#define ODOCAL_UTIL_SVG_PLOT_H_

#include <string>
#include <utility>
#include <vector>

namespace odocal::internal {

struct SvgSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // Same length as x. Non-finite points (and
                          // non-positive ones on a log axis) are skipped
                          // and break the line.
  bool dashed = false;
  std::string color;  // Empty: the palette colour of the series index.
};

struct SvgPanel {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  std::vector<SvgSeries> series;
};

// One figure: 'title' above, the panels in rows of 'columns' (<= 0: one row).
std::string RenderSvgFigure(const std::string& title,
                            const std::vector<SvgPanel>& panels,
                            int columns = 0);

// Escapes &, <, >, " and ' for SVG text and attribute values, replaces each
// invalid UTF-8 sequence by U+FFFD, and drops what XML 1.0 does not allow
// (the control characters below 0x20 but tab, U+FFFE, U+FFFF) and line
// breaks. The result is valid UTF-8 and valid XML character data.
std::string SvgEscape(const std::string& text);

// Pixel coordinates as SVG attribute text: fixed point, two decimals.
std::string SvgPx(double value_px);

// An SVG document written element by element, one per line. Attributes are
// written in the given order and escaped (SvgEscape), as is text content.
class SvgWriter {
 public:
  using Attributes = std::vector<std::pair<std::string, std::string>>;

  // Starts the document with the XML declaration.
  SvgWriter();

  // <tag attributes...> and, later, its </tag>.
  void Open(const std::string& tag, const Attributes& attributes = {});
  void Close(const std::string& tag);
  // <tag attributes.../>
  void Element(const std::string& tag, const Attributes& attributes);
  // <text attributes...>text</text>
  void Text(const Attributes& attributes, const std::string& text);
  // <title>text</title>: inside an open element, its tooltip in a browser.
  void Title(const std::string& text);

  // The document so far.
  const std::string& svg() const { return svg_; }

 private:
  void StartTag(const std::string& tag, const Attributes& attributes);

  std::string svg_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_SVG_PLOT_H_
