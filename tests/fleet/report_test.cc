// The SVG report: well-formed XML (balanced tags, quoted attributes, valid
// entities), the documented panel groups, finite numbers, and a drawing that
// agrees with the geometry it shows (CONVENTIONS §4: a CW square lies in
// y <= 0; both axes of a panel share one scale; the scatter shows the return
// errors that ComputeReturnErrors computes).
#include "odocal/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "odocal/closed_form.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"
#include "test_util/commanded.h"

namespace odocal {
namespace {

// Coordinates are written with two decimals: 0.005 px rounding per value.
constexpr double kPixelRounding_px = 0.011;

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<int> children;  // Indices into the element list.
  std::string text;           // Character data directly inside.
  int parent = -1;
};

// True when 'text' is well-formed UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF) and every character is an XML 1.0
// Char (no C0 control but tab, LF, CR; no U+FFFE, U+FFFF).
bool IsXmlCharacterData(const std::string& text, size_t* bad) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    *bad = i;
    const unsigned c = p[i];
    int length = 0;
    unsigned cp = 0;
    if (c < 0x80) {
      length = 1, cp = c;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + length > n) return false;
    for (int k = 1; k < length; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    const unsigned min[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    if ((cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r') || cp == 0xFFFE ||
        cp == 0xFFFF) {
      return false;
    }
    i += length;
  }
  return true;
}

// A minimal XML parser for what the report writes: elements, attributes in
// double or single quotes, character data, one <?xml ...?> declaration.
// Fails (returns false with 'error') on unbalanced or malformed markup and
// on a document that is not UTF-8 XML characters.
bool ParseXml(const std::string& xml,
              std::vector<Element>* elements,
              std::string* error) {
  size_t bad = 0;
  if (!IsXmlCharacterData(xml, &bad)) {
    *error = "not UTF-8 XML characters at byte " + std::to_string(bad);
    return false;
  }
  std::vector<int> stack;
  size_t i = 0;
  int roots = 0;
  auto valid_entities = [](const std::string& text) {
    for (size_t p = text.find('&'); p != std::string::npos;
         p = text.find('&', p + 1)) {
      bool ok = false;
      for (const char* entity : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
        ok |= text.compare(p, std::strlen(entity), entity) == 0;
      }
      if (!ok) return false;
    }
    return true;
  };
  while (i < xml.size()) {
    if (xml[i] != '<') {
      const size_t next = std::min(xml.find('<', i), xml.size());
      const std::string text = xml.substr(i, next - i);
      if (text.find('>') != std::string::npos || !valid_entities(text)) {
        *error = "bad character data at " + std::to_string(i);
        return false;
      }
      if (stack.empty()) {
        if (text.find_first_not_of(" \n\t\r") != std::string::npos) {
          *error = "text outside the root at " + std::to_string(i);
          return false;
        }
      } else {
        (*elements)[stack.back()].text += text;
      }
      i = next;
      continue;
    }
    const size_t close = xml.find('>', i);
    if (close == std::string::npos) {
      *error = "unterminated tag at " + std::to_string(i);
      return false;
    }
    std::string tag = xml.substr(i + 1, close - i - 1);
    i = close + 1;
    if (tag.rfind("?xml", 0) == 0) {
      if (!elements->empty() || tag.back() != '?') {
        *error = "misplaced XML declaration";
        return false;
      }
      continue;
    }
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || (*elements)[stack.back()].name != name) {
        *error = "unbalanced </" + name + ">";
        return false;
      }
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    size_t pos = 0;
    auto is_name_char = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == ':' ||
             c == '_' || c == '.' || c == '-';
    };
    if (tag.empty() || !std::isalpha(static_cast<unsigned char>(tag[0]))) {
      *error = "bad tag <" + tag + ">";
      return false;
    }
    while (pos < tag.size() && is_name_char(tag[pos])) ++pos;
    Element element;
    element.name = tag.substr(0, pos);
    while (pos < tag.size()) {
      const size_t name_begin = tag.find_first_not_of(" \n\t", pos);
      if (name_begin == std::string::npos) break;
      if (name_begin == pos) {
        *error = "no blank before attribute in <" + tag + ">";
        return false;
      }
      pos = name_begin;
      while (pos < tag.size() && is_name_char(tag[pos])) ++pos;
      const std::string name = tag.substr(name_begin, pos - name_begin);
      if (name.empty() || pos + 1 >= tag.size() || tag[pos] != '=' ||
          (tag[pos + 1] != '"' && tag[pos + 1] != '\'')) {
        *error = "malformed attribute in <" + tag + ">";
        return false;
      }
      const char quote = tag[pos + 1];
      const size_t value_end = tag.find(quote, pos + 2);
      if (value_end == std::string::npos) {
        *error = "unterminated attribute value in <" + tag + ">";
        return false;
      }
      const std::string value = tag.substr(pos + 2, value_end - pos - 2);
      if (value.find('<') != std::string::npos || !valid_entities(value) ||
          !element.attributes.emplace(name, value).second) {
        *error = "bad or repeated attribute " + name;
        return false;
      }
      pos = value_end + 1;
    }
    if (stack.empty()) ++roots;
    element.parent = stack.empty() ? -1 : stack.back();
    elements->push_back(element);
    const int index = static_cast<int>(elements->size()) - 1;
    if (element.parent >= 0) {
      (*elements)[element.parent].children.push_back(index);
    }
    if (!self_closing) stack.push_back(index);
  }
  if (!stack.empty()) {
    *error = "unclosed <" + (*elements)[stack.back()].name + ">";
    return false;
  }
  if (roots != 1) {
    *error = "expected one root element, got " + std::to_string(roots);
    return false;
  }
  return true;
}

// Every decimal number in 'text' ("12.50,-3.2 L4e-3" -> 12.5, -3.2, 0.004).
std::vector<double> Numbers(const std::string& text) {
  std::vector<double> numbers;
  const char* p = text.c_str();
  auto digit = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c));
  };
  while (*p != '\0') {
    const char* q = (*p == '-' || *p == '+') ? p + 1 : p;
    if (!(digit(*q) || (*q == '.' && digit(q[1])))) {
      ++p;
      continue;
    }
    char* end = nullptr;
    numbers.push_back(std::strtod(p, &end));
    p = end;
  }
  return numbers;
}

int FindById(const std::vector<Element>& elements, const std::string& id) {
  for (size_t i = 0; i < elements.size(); ++i) {
    auto it = elements[i].attributes.find("id");
    if (it != elements[i].attributes.end() && it->second == id) return int(i);
  }
  return -1;
}

// The child <g class="..."> of element 'parent'.
int ChildGroup(const std::vector<Element>& elements,
               int parent,
               const std::string& cls) {
  for (int child : elements[parent].children) {
    auto it = elements[child].attributes.find("class");
    if (elements[child].name == "g" && it != elements[child].attributes.end() &&
        it->second == cls) {
      return child;
    }
  }
  return -1;
}

std::vector<int> ChildrenNamed(const std::vector<Element>& elements,
                               int parent,
                               const std::string& name) {
  std::vector<int> found;
  for (int child : elements[parent].children) {
    if (elements[child].name == name) found.push_back(child);
  }
  return found;
}

std::string AllText(const std::vector<Element>& elements, int index) {
  std::string text = elements[index].text;
  for (int child : elements[index].children) text += AllText(elements, child);
  return text;
}

// printf "%.6f": the text table's E_max,syst cell.
std::string FormatFixedForTest(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", value);
  return buffer;
}

class ReportTest : public ::testing::Test {
 protected:
  static constexpr int kRunsPerDirection = 3;

  void SetUp() override {
    SimulationOptions options;
    options.nominal = PaperRobot();
    options.errors.e_b = 0.985;
    options.errors.e_d = 1.012;
    options.side_m = 3.0;
    options.runs_per_direction = kRunsPerDirection;
    options.endpoint_std_m = 0.02;
    options.seed = 7;
    std::string error;
    ASSERT_TRUE(SimulateUmbmark(options, &dataset_, &error)) << error;
    dataset_.source_path = "/data/<robot & co>";  // Must be escaped.
    ASSERT_TRUE(Calibrate(dataset_, CalibrationOptions(), &result_, &error))
        << error;
    ASSERT_TRUE(RenderCalibrationReportSvg(dataset_, result_, &svg_, &error))
        << error;
    ASSERT_TRUE(ParseXml(svg_, &elements_, &error)) << error;
  }

  Dataset dataset_;
  CalibrationResult result_;
  std::string svg_;
  std::vector<Element> elements_;
};

TEST_F(ReportTest, IsWellFormedSvgWithEveryDocumentedPanel) {
  ASSERT_FALSE(elements_.empty());
  EXPECT_EQ(elements_[0].name, "svg");
  EXPECT_EQ(elements_[0].attributes["xmlns"], "http://www.w3.org/2000/svg");
  for (const char* id : {"title",
                         "paths-cw",
                         "paths-ccw",
                         "scatter-cw",
                         "scatter-ccw",
                         "legend",
                         "methods"}) {
    const int index = FindById(elements_, id);
    ASSERT_GE(index, 0) << id;
    EXPECT_EQ(elements_[index].name, "g") << id;
  }
  EXPECT_LT(FindById(elements_, "paths-trajectories"), 0);
  EXPECT_NE(svg_.find("/data/&lt;robot &amp; co&gt;"), std::string::npos);
}

TEST_F(ReportTest, TheCheckerRejectsBrokenMarkup) {
  // The checks above can fail: the same document with one defect each.
  std::vector<std::string> broken(6, svg_);
  broken[0].erase(broken[0].rfind("</g>"), 4);                 // Unclosed.
  broken[1].insert(broken[1].rfind("</svg>"), "</text>");      // Unbalanced.
  broken[2].replace(broken[2].find("width=\""), 7, "width=");  // Unquoted.
  broken[3].insert(broken[3].rfind("</svg>"), "<text>a & b</text>");
  broken[4].insert(broken[4].rfind("</svg>"), "<text>\xff</text>");
  broken[5].insert(broken[5].rfind("</svg>"), "<text>\x1b</text>");
  for (size_t i = 0; i < broken.size(); ++i) {
    std::vector<Element> elements;
    std::string error;
    EXPECT_FALSE(ParseXml(broken[i], &elements, &error)) << i;
  }
}

TEST_F(ReportTest, EveryNumberIsFiniteAndInsideTheImage) {
  const double width_px = std::stod(elements_[0].attributes["width"]);
  const double height_px = std::stod(elements_[0].attributes["height"]);
  for (const Element& element : elements_) {
    for (const auto& [name, value] : element.attributes) {
      std::string lower = value;
      std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
      EXPECT_EQ(lower.find("nan"), std::string::npos) << name << "=" << value;
      EXPECT_EQ(lower.find("inf"), std::string::npos) << name << "=" << value;
      if (name == "x" || name == "x1" || name == "x2" || name == "cx") {
        const double x = std::stod(value);
        EXPECT_TRUE(x >= 0.0 && x <= width_px) << name << "=" << value;
      }
      if (name == "y" || name == "y1" || name == "y2" || name == "cy") {
        const double y = std::stod(value);
        EXPECT_TRUE(y >= 0.0 && y <= height_px) << name << "=" << value;
      }
      if (name == "points" || name == "d") {
        for (double v : Numbers(value)) {
          EXPECT_TRUE(std::isfinite(v) && v >= 0.0 &&
                      v <= std::max(width_px, height_px))
              << name << "=" << value;
        }
      }
    }
  }
}

TEST_F(ReportTest, PathsPanelsDrawEveryRunInsideTheFrameAtOneScale) {
  for (const char* id : {"paths-cw", "paths-ccw"}) {
    const int panel = FindById(elements_, id);
    ASSERT_GE(panel, 0);
    const int axes = ChildGroup(elements_, panel, "axes");
    ASSERT_GE(axes, 0);
    const std::vector<int> frames = ChildrenNamed(elements_, axes, "rect");
    ASSERT_EQ(frames.size(), 1u);
    std::map<std::string, std::string>& frame = elements_[frames[0]].attributes;
    const double left = std::stod(frame["x"]), top = std::stod(frame["y"]);
    const double right = left + std::stod(frame["width"]);
    const double bottom = top + std::stod(frame["height"]);
    for (const char* cls : {"nominal", "corrected"}) {
      const int group = ChildGroup(elements_, panel, cls);
      ASSERT_GE(group, 0) << cls;
      const std::vector<int> lines =
          ChildrenNamed(elements_, group, "polyline");
      EXPECT_EQ(lines.size(), size_t(kRunsPerDirection)) << id << " " << cls;
      for (int line : lines) {
        const std::vector<double> v =
            Numbers(elements_[line].attributes["points"]);
        ASSERT_EQ(v.size() % 2, 0u);
        double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
        for (size_t k = 0; k < v.size(); k += 2) {
          EXPECT_TRUE(v[k] >= left && v[k] <= right) << id << " x " << v[k];
          EXPECT_TRUE(v[k + 1] >= top && v[k + 1] <= bottom) << id;
          min_x = std::min(min_x, v[k]), max_x = std::max(max_x, v[k]);
          min_y = std::min(min_y, v[k + 1]), max_y = std::max(max_y, v[k + 1]);
          // CONVENTIONS §4: CW squares lie in y <= 0, CCW in y >= 0; the
          // plot has y up, so CW points lie below the start (larger SVG y).
          if (std::string(cls) == "nominal") {
            if (std::string(id) == "paths-cw") {
              EXPECT_GE(v[k + 1], v[1] - kPixelRounding_px) << id;
            } else {
              EXPECT_LE(v[k + 1], v[1] + kPixelRounding_px) << id;
            }
          }
        }
        // The nominal odometry of the commanded counts is the commanded
        // square: as wide as high when both axes share one scale.
        if (std::string(cls) == "nominal") {
          EXPECT_NEAR(max_x - min_x, max_y - min_y, 2 * kPixelRounding_px)
              << id;
        }
      }
    }
    const int measured = ChildGroup(elements_, panel, "measured");
    ASSERT_GE(measured, 0);
    EXPECT_EQ(ChildrenNamed(elements_, measured, "path").size(),
              size_t(kRunsPerDirection));  // One end marker per run.
  }
}

TEST_F(ReportTest, ScatterShowsTheReturnErrorsBeforeCorrection) {
  ReturnErrors errors;
  std::string error;
  ASSERT_TRUE(ComputeReturnErrors(dataset_, &errors, &error)) << error;
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const std::string id = std::string("scatter-") + DirectionName(direction);
    const int panel = FindById(elements_, id);
    ASSERT_GE(panel, 0) << id;
    // The origin marker: the first cross drawn directly in the panel.
    const std::vector<int> crosses = ChildrenNamed(elements_, panel, "path");
    ASSERT_FALSE(crosses.empty());
    const std::vector<double> c =
        Numbers(elements_[crosses[0]].attributes["d"]);
    ASSERT_EQ(c.size(), 8u);
    const double origin_x = 0.5 * (c[0] + c[2]), origin_y = 0.5 * (c[1] + c[3]);
    const int before = ChildGroup(elements_, panel, "before");
    const int after = ChildGroup(elements_, panel, "after");
    ASSERT_GE(before, 0);
    ASSERT_GE(after, 0);
    const std::vector<int> circles = ChildrenNamed(elements_, before, "circle");
    EXPECT_EQ(ChildrenNamed(elements_, after, "circle").size(),
              size_t(kRunsPerDirection));
    std::vector<RunReturnError> runs;
    for (const RunReturnError& run : errors.runs) {
      if (run.direction == direction) runs.push_back(run);
    }
    ASSERT_EQ(circles.size(), runs.size()) << id;
    // One scale s (px per m) maps every error to its circle: fit s on the
    // largest component, then check every component.
    double s = 0.0, largest_m = 0.0;
    for (size_t k = 0; k < runs.size(); ++k) {
      auto& at = elements_[circles[k]].attributes;
      const double dx_px = std::stod(at["cx"]) - origin_x;
      const double dy_px = origin_y - std::stod(at["cy"]);
      if (std::abs(runs[k].x_m) > largest_m) {
        largest_m = std::abs(runs[k].x_m), s = dx_px / runs[k].x_m;
      }
      if (std::abs(runs[k].y_m) > largest_m) {
        largest_m = std::abs(runs[k].y_m), s = dy_px / runs[k].y_m;
      }
    }
    ASSERT_GT(s, 0.0) << id;
    for (size_t k = 0; k < runs.size(); ++k) {
      auto& at = elements_[circles[k]].attributes;
      EXPECT_NEAR(std::stod(at["cx"]) - origin_x,
                  s * runs[k].x_m,
                  3 * kPixelRounding_px)
          << id << " run " << k;
      EXPECT_NEAR(origin_y - std::stod(at["cy"]),
                  s * runs[k].y_m,
                  3 * kPixelRounding_px)
          << id << " run " << k;
    }
  }
}

TEST_F(ReportTest, MethodsTableListsEveryEstimate) {
  const int table = FindById(elements_, "methods");
  ASSERT_GE(table, 0);
  const std::string text = AllText(elements_, table);
  ASSERT_FALSE(result_.estimates.empty());
  for (const MethodEstimate& estimate : result_.estimates) {
    EXPECT_NE(text.find(estimate.method), std::string::npos) << estimate.method;
  }
  EXPECT_NE(text.find("truth"), std::string::npos);
  EXPECT_NE(text.find("0.985000"), std::string::npos);  // Truth E_b.
}

TEST_F(ReportTest, UnknownMethodIsAnError) {
  ReportOptions options;
  options.method = "no_such_method";
  std::string svg, error;
  EXPECT_FALSE(
      RenderCalibrationReportSvg(dataset_, result_, options, &svg, &error));
  EXPECT_NE(error.find("no_such_method"), std::string::npos) << error;
}

// The <title> texts of the children of 'group' named 'name'.
std::vector<std::string> Titles(const std::vector<Element>& elements,
                                int group,
                                const std::string& name) {
  std::vector<std::string> titles;
  for (int child : ChildrenNamed(elements, group, name)) {
    const std::vector<int> title = ChildrenNamed(elements, child, "title");
    titles.push_back(title.empty() ? "" : elements[title[0]].text);
  }
  return titles;
}

TEST_F(ReportTest, EveryPathAndPointCarriesItsRunId) {
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const std::string key = DirectionName(direction);
    std::vector<std::string> ids;
    for (const DatasetRun& run : dataset_.runs) {
      if (run.direction == direction) ids.push_back(run.id);
    }
    ASSERT_EQ(ids.size(), size_t(kRunsPerDirection));
    const int paths = FindById(elements_, "paths-" + key);
    const int scatter = FindById(elements_, "scatter-" + key);
    ASSERT_GE(paths, 0);
    ASSERT_GE(scatter, 0);
    const std::vector<std::vector<std::string>> marks = {
        Titles(elements_, ChildGroup(elements_, paths, "nominal"), "polyline"),
        Titles(
            elements_, ChildGroup(elements_, paths, "corrected"), "polyline"),
        Titles(elements_, ChildGroup(elements_, scatter, "before"), "circle"),
        Titles(elements_, ChildGroup(elements_, scatter, "after"), "circle")};
    for (const std::vector<std::string>& titles : marks) {
      ASSERT_EQ(titles.size(), ids.size()) << key;
      for (size_t i = 0; i < ids.size(); ++i) {
        EXPECT_EQ(titles[i].rfind(ids[i] + ": ", 0), 0u)
            << key << ": " << titles[i];
      }
    }
    // At least the point farthest from the centre shows its id as text.
    const int labels = ChildGroup(elements_, scatter, "labels");
    ASSERT_GE(labels, 0);
    EXPECT_FALSE(ChildrenNamed(elements_, labels, "text").empty()) << key;
  }
}

// The text of every <text> element whose text starts with 'prefix'.
std::vector<std::string> TextsStartingWith(const std::vector<Element>& elements,
                                           const std::string& prefix) {
  std::vector<std::string> texts;
  for (const Element& element : elements) {
    if (element.name == "text" && element.text.rfind(prefix, 0) == 0) {
      texts.push_back(element.text);
    }
  }
  return texts;
}

TEST_F(ReportTest, EMaxAfterIsTheNumberTheTextTablePrints) {
  const std::string method = ReportMethod(result_, ReportOptions());
  ASSERT_FALSE(method.empty());
  // The E_max_after_m cell of the method's row in the text table.
  const std::string table = FormatResultTable(result_);
  const size_t row = table.find("\n" + method + " ");
  ASSERT_NE(row, std::string::npos) << table;
  std::istringstream cells(
      table.substr(row + 1, table.find('\n', row + 1) - row - 1));
  std::string cell;
  std::vector<std::string> columns;
  while (cells >> cell) columns.push_back(cell);
  ASSERT_GE(columns.size(), 7u);
  const std::string e_max = columns[6];  // method, E_b, E_d, b, D_L, D_R.
  // The legend's line, the methods table's cell, and the larger of the two
  // scatter panels' r_cg after.
  EXPECT_EQ(TextsStartingWith(elements_, "E_max,syst after " + method),
            std::vector<std::string>{"E_max,syst after " + method + ": " +
                                     e_max + " m"});
  const std::string methods_text =
      AllText(elements_, FindById(elements_, "methods"));
  EXPECT_NE(methods_text.find(e_max + " m"), std::string::npos) << methods_text;
  const std::vector<std::string> after =
      TextsStartingWith(elements_, "after: r_cg = ");
  ASSERT_EQ(after.size(), 2u);
  const double r_max =
      std::max(std::stod(after[0].substr(14)), std::stod(after[1].substr(14)));
  EXPECT_EQ(FormatFixedForTest(r_max), e_max);
}

TEST_F(ReportTest, TheLegendNamesGroundTruthOnlyWhenThereIsSome) {
  // Simulated UMBmark runs: measured ends, no ground-truth trajectory.
  const std::string legend = AllText(elements_, FindById(elements_, "legend"));
  EXPECT_EQ(legend.find("ground truth"), std::string::npos) << legend;
  EXPECT_NE(legend.find("measured end pose"), std::string::npos) << legend;
}

TEST_F(ReportTest, InvalidUtf8AndControlCharactersInNamesStillGiveValidXml) {
  Dataset dataset = dataset_;
  CalibrationResult result = result_;
  result.dataset_name = "robot \xff\xfe\x1b[31m red\n";
  dataset.source_path = "/data/\xc3(";
  dataset.runs[0].id = "cw-\xe2\x82\x1b";
  std::string svg, error;
  ASSERT_TRUE(RenderCalibrationReportSvg(dataset, result, &svg, &error))
      << error;
  std::vector<Element> elements;
  ASSERT_TRUE(ParseXml(svg, &elements, &error)) << error;
  EXPECT_EQ(svg.find('\x1b'), std::string::npos);
  const std::string title = AllText(elements, FindById(elements, "title"));
  EXPECT_NE(title.find("robot \xef\xbf\xbd\xef\xbf\xbd\\x1b[31m red\\x0a"),
            std::string::npos)
      << title;
  EXPECT_NE(svg.find("<title>cw-\xef\xbf\xbd\\x1b: "), std::string::npos);
}

TEST(Report, TrajectoryDatasetsShowEsAndTheStdOfTheRefinement) {
  // Three loops of a robot with E_b = 1.01 and wheels 0.5 % large (E_s =
  // 1.005): the refinement estimates E_s with a std.
  Dataset dataset;
  dataset.robot = PaperRobot();
  dataset.name = "loops";
  dataset.type = ExperimentType::kTrajectories;
  RobotParams actual = dataset.robot;
  actual.wheelbase_m *= 1.01;
  actual.wheel_diameter_left_m *= 1.005;
  actual.wheel_diameter_right_m *= 1.005;
  for (int i = 0; i < 3; ++i) {
    DatasetRun run;
    run.id = "loop-0" + std::to_string(i + 1);
    run.encoders =
        testing::CommandedCounts(dataset.robot,
                                 1.0 + 0.5 * i,
                                 i % 2 ? Direction::kCw : Direction::kCcw,
                                 0.2,
                                 0.1);
    const std::vector<Pose2> truth = OdometryTrajectory(actual, run.encoders);
    for (size_t k = 0; k < truth.size(); ++k) {
      run.ground_truth.push_back({run.encoders[k].t_s, truth[k]});
    }
    dataset.runs.push_back(run);
  }
  CalibrationResult result;
  std::string svg, error;
  // Segments of 1 m (four per loop) let the refinement separate E_s from
  // E_b; one segment per run (the default) would hold E_s at 1.
  CalibrationOptions options;
  options.refinement.segmentation.max_distance_m = 1.0;
  ASSERT_TRUE(Calibrate(dataset, options, &result, &error)) << error;
  const MethodEstimate* refined = result.Find("refined");
  ASSERT_NE(refined, nullptr);
  ASSERT_TRUE(refined->usable) << refined->reason;
  ASSERT_TRUE(refined->EstimatedScale().has_value());
  ASSERT_TRUE(RenderCalibrationReportSvg(dataset, result, &svg, &error))
      << error;
  std::vector<Element> elements;
  ASSERT_TRUE(ParseXml(svg, &elements, &error)) << error;
  const std::string methods = AllText(elements, FindById(elements, "methods"));
  EXPECT_NE(methods.find("E_s"), std::string::npos) << methods;
  EXPECT_EQ(methods.find("E_max after"), std::string::npos) << methods;
  char e_s[32];
  std::snprintf(e_s, sizeof(e_s), "%.6f", *refined->EstimatedScale());
  EXPECT_NE(methods.find(e_s), std::string::npos) << methods;
  EXPECT_NE(methods.find("\u00b1 "), std::string::npos) << methods;
  // Ground-truth trajectories: the legend names them.
  const std::string legend = AllText(elements, FindById(elements, "legend"));
  EXPECT_NE(legend.find("ground truth"), std::string::npos) << legend;
}

TEST(Report, TrajectoryRunsGetTheirOwnPanel) {
  // A trajectory run: a commanded square's counts with a ground truth from
  // the same counts and a robot with a wheelbase error.
  Dataset dataset;
  dataset.robot = PaperRobot();
  dataset.name = "trajectory";
  dataset.type = ExperimentType::kTrajectories;
  DatasetRun run;
  run.id = "loop-01";
  run.encoders =
      testing::CommandedCounts(dataset.robot, 1.0, Direction::kCcw, 0.2, 0.1);
  RobotParams actual = dataset.robot;
  actual.wheelbase_m *= 1.01;
  const std::vector<Pose2> truth = OdometryTrajectory(actual, run.encoders);
  for (size_t i = 0; i < truth.size(); ++i) {
    run.ground_truth.push_back({run.encoders[i].t_s, truth[i]});
  }
  dataset.runs.push_back(run);
  CalibrationResult result;  // No estimates: nominal odometry and truth only.
  result.dataset_name = dataset.name;
  result.type = ExperimentType::kTrajectories;
  result.num_trajectories = 1;
  std::string svg, error;
  ASSERT_TRUE(RenderCalibrationReportSvg(dataset, result, &svg, &error))
      << error;
  std::vector<Element> elements;
  ASSERT_TRUE(ParseXml(svg, &elements, &error)) << error;
  const int panel = FindById(elements, "paths-trajectories");
  ASSERT_GE(panel, 0);
  EXPECT_LT(FindById(elements, "paths-cw"), 0);
  const int measured = ChildGroup(elements, panel, "measured");
  ASSERT_GE(measured, 0);
  EXPECT_EQ(ChildrenNamed(elements, measured, "polyline").size(), 1u);
  EXPECT_GE(FindById(elements, "scatter-trajectories"), 0);
}

TEST(Report, DatasetWithoutEncoderLogsIsAnError) {
  Dataset dataset;
  dataset.source_path = "empty-dataset";
  CalibrationResult result;
  std::string svg, error;
  EXPECT_FALSE(RenderCalibrationReportSvg(dataset, result, &svg, &error));
  EXPECT_NE(error.find("empty-dataset"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal
