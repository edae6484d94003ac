// Tests of the plain-YAML reader (io/yaml_subset.h) against yaml-cpp, the
// reference: every document it accepts gives yaml-cpp's tree (types,
// scalars, key order), and every document outside the subset is refused.
#include "odocal/io/yaml_subset.h"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/io/manifest_parser.h"
#include "test_util/cli.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

// The tree as text: type, scalar, keys in order (yaml-cpp's Dump would
// also show styles, which the subset does not keep).
void Describe(const YAML::Node& node, std::string* out) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      *out += "{";
      for (auto it = node.begin(); it != node.end(); ++it) {
        Describe(it->first, out);
        *out += ":";
        Describe(it->second, out);
        *out += ";";
      }
      *out += "}";
      return;
    case YAML::NodeType::Sequence:
      *out += "[";
      for (const YAML::Node& item : node) {
        Describe(item, out);
        *out += ";";
      }
      *out += "]";
      return;
    case YAML::NodeType::Scalar:
      *out += "'" + node.Scalar() + "'";
      return;
    case YAML::NodeType::Null:
      *out += "null";
      return;
    case YAML::NodeType::Undefined:
      *out += "undefined";
      return;
  }
}

std::string Tree(const YAML::Node& node) {
  std::string out;
  Describe(node, &out);
  return out;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ParseYamlSubset, GivesYamlCppsTreeForTheSubset) {
  std::vector<std::string> documents = {
      // The bundled dataset, written by `odocal simulate` of an earlier
      // version, and a hand-written one of every form the subset takes.
      ReadFile(std::string(ODOCAL_DATASETS_DIR) + "/sim-paper-4m/dataset.yaml"),
      "format: odocal/1\n"
      "name: \"robot 7 (left wheel worn)\"\n"
      "robot:\n"
      "  counts_per_rev: 10000\n"
      "  wheel_diameter_m: .15\n"
      "  nested:\n"
      "    deeper: -1e-3\n"
      "    flag: true\n"
      "experiment: {type: umbmark, side_m: +4, dt_s: -.5}\n"
      "runs:\n"
      "    - id: \"cw-01\"\n"
      "      end: {x_m: 1, y_m: -2.5}\n"
      "      sub:\n"
      "        - k: v_1\n"
      "    - id: ccw-01\n"
      "truth: {E_b: 0.98, E_d: 1.02, diameter_model: avg}",
      "a: \"null\"\n"
      "b: nulls\n"
      "c: \"\"\n"};
  for (const std::string& text : documents) {
    YAML::Node subset;
    ASSERT_TRUE(internal::ParseYamlSubset(text, &subset)) << text;
    EXPECT_EQ(Tree(subset), Tree(YAML::Load(text))) << text;
  }
}

TEST(ParseYamlSubset, RefusesEverythingOutsideTheSubset) {
  const std::vector<std::string> refused = {
      "",
      "a: 1\n\nb: 2\n",     // A blank line.
      "a: 1 # note\n",      // A comment.
      "# note\na: 1\n",     // A comment line.
      "a: 1\r\n",           // CR LF.
      "a:\t1\n",            // A tab.
      "a: 1 \n",            // A trailing blank.
      "a: 1\na: 2\n",       // A duplicate key.
      "a: {x: 1, x: 2}\n",  // A duplicate key in a flow map.
      "a:\nb: 1\n",         // A null value.
      "a: ~\n",             // Null words.
      "a: null\n",
      "a: Null\n",
      "a: NULL\n",
      "a: \"x\\ty\"\n",          // An escape.
      "a: 'x'\n",                // Single quotes.
      "a: [1, 2]\n",             // A flow list.
      "a: {b: {c: 1}}\n",        // A nested flow map.
      "a: {b: 1,c: 2}\n",        // A flow map not as written.
      "a: &x 1\nb: *x\n",        // An anchor and an alias.
      "a: !!str 1\n",            // A tag.
      "a: |\n  text\n",          // A block scalar.
      "a: x: y\n",               // ": " in a plain scalar.
      "a: -\n",                  // A lone '-'.
      "a: -x\n",                 // A sign before no number.
      "a: ...\n",                // A document marker as a value.
      "---\na: 1\n",             // A document marker.
      "%YAML 1.2\n---\na: 1\n",  // A directive.
      " a: 1\n",                 // An indented top level.
      "a:\n  b: 1\n   c: 2\n",   // Uneven indentation.
      "a:\n- b: 1\n",            // A list at its key's indentation.
      "a:\n  - b\n",             // A list of scalars.
      "a:\n  -  b: 1\n",         // Two blanks after '-'.
      "a: caf\xc3\xa9\n",        // Non-ASCII.
      "? a\n: 1\n",              // A complex key.
      "1a: 2\n"};                // A key that is no plain name.
  for (const std::string& text : refused) {
    YAML::Node root;
    EXPECT_FALSE(internal::ParseYamlSubset(text, &root)) << text;
  }
}

// A dataset.yaml in the subset whose content is wrong is read again by
// yaml-cpp: its message gives the line, as before.
TEST(ParseYamlSubset, ManifestErrorsStillNameTheLine) {
  const std::string text =
      "format: odocal/1\n"
      "robot: {counts_per_rev: 100, wheel_diameter_m: 0.1, wheelbase_m: "
      "0.3}\n"
      "experiment: {type: umbmark, side_m: -1}\n"
      "runs:\n"
      "  - id: cw\n"
      "    direction: cw\n"
      "    end: {x_m: 0, y_m: 0}\n";
  YAML::Node root;
  ASSERT_TRUE(internal::ParseYamlSubset(text, &root));
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(internal::ParseManifest(
      text, testing::MakeTempDir("subset-error"), "d.yaml", &dataset, &error));
  EXPECT_NE(error.find("d.yaml: experiment.side_m: "), std::string::npos)
      << error;
  EXPECT_NE(error.find("(line 3)"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal
