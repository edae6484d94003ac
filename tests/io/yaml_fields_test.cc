// Tests of YamlFieldReader: typed fields and their one-line messages
// "<file>: <key path>: <what> (line N)".
#include "odocal/io/yaml_fields.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using internal::YamlFieldReader;

TEST(YamlFieldReader, ReadsNumbersAndNamesTheKeyAndLineOfABadOne) {
  const YAML::Node root = YAML::Load("a: 1.5\nb:\n  c: 12x\n");
  std::string error;
  std::vector<std::string> warnings;
  const YamlFieldReader fields("f.yaml", &error, &warnings);
  double value = 0.0;
  ASSERT_TRUE(fields.GetNumber(root, "", "a", true, true, &value));
  EXPECT_EQ(value, 1.5);
  EXPECT_FALSE(fields.GetNumber(root["b"], "b", "c", true, false, &value));
  EXPECT_EQ(error, "f.yaml: b.c: expected a number, got \"12x\" (line 3)");
}

TEST(YamlFieldReader, TellsAbsentFromRequired) {
  const YAML::Node root = YAML::Load("a: ~\nname: x\n");
  std::string error;
  std::vector<std::string> warnings;
  const YamlFieldReader fields("f.yaml", &error, &warnings);
  double value = 7.0;
  bool present = true;
  EXPECT_TRUE(fields.GetNumber(root, "", "a", false, true, &value, &present));
  EXPECT_FALSE(present);
  EXPECT_EQ(value, 7.0);
  EXPECT_FALSE(fields.GetNumber(root, "", "a", true, true, &value));
  EXPECT_EQ(error, "f.yaml: a: missing (line 1)");
  std::string text;
  YAML::Node map;
  EXPECT_FALSE(fields.GetString(root, "", "name", true, &text) &&
               fields.GetMap(root, "", "name", true, &map));
  EXPECT_EQ(text, "x");
  EXPECT_EQ(error, "f.yaml: name: expected a map, got \"x\" (line 2)");
}

TEST(YamlFieldReader, RefusesUnknownKeysOrWarnsAboutThem) {
  const YAML::Node root = YAML::Load("known: 1\nextra: 2\n");
  std::string error;
  std::vector<std::string> warnings;
  const YamlFieldReader fields("f.yaml", &error, &warnings);
  EXPECT_FALSE(fields.CheckKeys(root, "block", {"known", "other"}, false));
  EXPECT_EQ(error,
            "f.yaml: block.extra: unknown key (expected one of: known, other) "
            "(line 2)");
  EXPECT_TRUE(fields.CheckKeys(root, "", {"known"}, true));
  EXPECT_EQ(warnings,
            std::vector<std::string>{"f.yaml: extra: unknown key, ignored"});
  // The keys are listed sorted, whatever the order they were given in.
  EXPECT_FALSE(fields.CheckKeys(root, "", {"zeta", "known", "alpha"}, false));
  EXPECT_EQ(error,
            "f.yaml: extra: unknown key (expected one of: alpha, known, zeta) "
            "(line 2)");
}

TEST(YamlFieldReader, RefusesADuplicateKeyAtItsSecondLine) {
  const YAML::Node root = YAML::Load("a: 1\nb: 2\na: 3\n");
  std::string error;
  std::vector<std::string> warnings;
  const YamlFieldReader fields("f.yaml", &error, &warnings);
  EXPECT_FALSE(fields.CheckKeys(root, "", {"a", "b"}, false));
  EXPECT_EQ(error, "f.yaml: a: duplicate key (line 3)");
}

}  // namespace
}  // namespace odocal
