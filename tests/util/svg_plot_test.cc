#include "odocal/util/svg_plot.h"

#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

TEST(SvgWriter, WritesElementsWithAttributesInOrderOnePerLine) {
  SvgWriter svg;
  svg.Open("g", {{"id", "panel"}, {"class", "a"}});
  svg.Element("rect", {{"x", SvgPx(1.005)}, {"width", SvgPx(20)}});
  svg.Text({{"x", "3"}}, "E_b < 1 & \"q\" 'a'");
  svg.Close("g");
  EXPECT_EQ(
      svg.svg(),
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<g id=\"panel\" class=\"a\">\n"
      "<rect x=\"1.00\" width=\"20.00\"/>\n"
      "<text x=\"3\">E_b &lt; 1 &amp; &quot;q&quot; &apos;a&apos;</text>\n"
      "</g>\n");
}

TEST(SvgEscape, DropsControlCharactersButTab) {
  EXPECT_EQ(SvgEscape(std::string("a\x01"
                                  "b\tc\n")),
            "ab\tc");
}

TEST(SvgEscape, ReplacesInvalidUtf8AndKeepsValidText) {
  // Valid text passes: two-, three- and four-byte sequences.
  EXPECT_EQ(SvgEscape("caf\xc3\xa9 \xe2\x9c\x93 \xf0\x9f\x98\x80"),
            "caf\xc3\xa9 \xe2\x9c\x93 \xf0\x9f\x98\x80");
  // One U+FFFD per maximal ill-formed subpart (Unicode 3.9): a stray
  // continuation byte, 0xFF, a truncated three-byte sequence before '<', an
  // overlong NUL, a surrogate, a value above U+10FFFF.
  const std::string kFffd = "\xef\xbf\xbd";
  EXPECT_EQ(SvgEscape("\x80"), kFffd);
  EXPECT_EQ(SvgEscape("a\xff"
                      "b"),
            "a" + kFffd + "b");
  EXPECT_EQ(SvgEscape("\xe2\x82<"), kFffd + "&lt;");
  EXPECT_EQ(SvgEscape("\xc0\x80"), kFffd + kFffd);
  EXPECT_EQ(SvgEscape("\xed\xa0\x80"), kFffd + kFffd + kFffd);
  EXPECT_EQ(SvgEscape("\xf4\x90\x80\x80"), kFffd + kFffd + kFffd + kFffd);
  // U+FFFE and U+FFFF are not XML characters: dropped.
  EXPECT_EQ(SvgEscape("x\xef\xbf\xbe\xef\xbf\xbfy"), "xy");
}

TEST(SvgWriter, EscapesInvalidUtf8InAttributesAndTitles) {
  SvgWriter svg;
  svg.Open("circle", {{"id", "\xfe"}});
  svg.Title("run \xc3(");
  svg.Close("circle");
  EXPECT_EQ(svg.svg(),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<circle id=\"\xef\xbf\xbd\">\n"
            "<title>run \xef\xbf\xbd(</title>\n"
            "</circle>\n");
}

TEST(RenderSvgFigure, WritesOnePanelPerSeriesSetWithEscapedNames) {
  SvgPanel panel;
  panel.title = "E_b < 1";
  panel.x_label = "side (m)";
  panel.y_label = "RMSE";
  panel.log_y = true;
  SvgSeries series;
  series.name = "umbmark \xff";
  series.x = {1.0, 2.0, 4.0};
  series.y = {0.1, -1.0, 0.01};
  panel.series.push_back(series);
  const std::string svg = RenderSvgFigure("fig & co", {panel, panel});
  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ", 0),
            0u);
  EXPECT_NE(svg.find(">fig &amp; co</text>"), std::string::npos);
  EXPECT_NE(svg.find(">E_b &lt; 1</text>"), std::string::npos);
  EXPECT_NE(svg.find(">umbmark \xef\xbf\xbd</text>"), std::string::npos);
  EXPECT_EQ(svg.find('\xff'), std::string::npos);
  // The non-positive point on the log axis breaks the line: per panel two
  // one-point pieces, two markers; two panels side by side, 1000 px wide.
  size_t polylines = 0, circles = 0;
  for (size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    ++polylines;
  }
  for (size_t p = svg.find("<circle"); p != std::string::npos;
       p = svg.find("<circle", p + 1)) {
    ++circles;
  }
  EXPECT_EQ(polylines, 4u);
  EXPECT_EQ(circles, 4u);
  EXPECT_NE(svg.find("width=\"1000.00\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

}  // namespace
}  // namespace odocal::internal
