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

}  // namespace
}  // namespace odocal::internal
