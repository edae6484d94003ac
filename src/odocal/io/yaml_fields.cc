// Typed YAML field reads; see io/yaml_fields.h.
#include "odocal/io/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "odocal/io/csv.h"
#include "odocal/types.h"

namespace odocal::internal {

YamlFieldReader::YamlFieldReader(std::string file,
                                 std::string* error,
                                 std::vector<std::string>* warnings)
    : file_(std::move(file)), error_(error), warnings_(warnings) {}

bool YamlFieldReader::Fail(const std::string& key,
                           const std::string& what,
                           const YAML::Node& node) const {
  *error_ = file_ + ": " + key + ": " + what;
  const YAML::Mark mark = node.Mark();
  if (mark.line >= 0)
    *error_ += " (line " + std::to_string(mark.line + 1) + ")";
  return false;
}

std::string YamlFieldReader::Join(const std::string& path,
                                  const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlFieldReader::Describe(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "nothing";
  return QuoteForMessage(node.Scalar());
}

bool YamlFieldReader::CheckKeys(const YAML::Node& map,
                                const std::string& path,
                                std::initializer_list<std::string_view> allowed,
                                bool warn_unknown) const {
  // A dataset.yaml has some 15 maps of a few keys each: the keys seen are
  // compared one by one (they live in 'map'), without a set per map.
  std::vector<std::string_view> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) {
      return Fail(path.empty() ? "(top level)" : path,
                  "keys must be plain names",
                  it->first);
    }
    const std::string& key = it->first.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      return Fail(Join(path, key), "duplicate key", it->first);
    }
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::vector<std::string_view> sorted(allowed);
      std::sort(sorted.begin(), sorted.end());
      std::string known;
      for (const std::string_view name : sorted) {
        known += (known.empty() ? "" : ", ") + std::string(name);
      }
      if (!warn_unknown) {
        return Fail(Join(path, key),
                    "unknown key (expected one of: " + known + ")",
                    it->first);
      }
      warnings_->push_back(file_ + ": " + Join(path, key) +
                           ": unknown key, ignored");
    }
  }
  return true;
}

// Whether 'node' (a looked-up field) is there and not null; also into
// '*present' when that is not null.
bool YamlFieldReader::IsGiven(const YAML::Node& node, bool* present) {
  const bool given = node.IsDefined() && !node.IsNull();
  if (present != nullptr) *present = given;
  return given;
}

bool YamlFieldReader::GetMap(const YAML::Node& map,
                             const std::string& path,
                             const std::string& key,
                             bool required,
                             YAML::Node* out,
                             bool* present) const {
  const YAML::Node node = map[key];
  if (!IsGiven(node, present)) {
    return !required || Fail(Join(path, key), "missing", map);
  }
  if (!node.IsMap()) {
    return Fail(Join(path, key), "expected a map, got " + Describe(node), node);
  }
  *out = node;
  return true;
}

bool YamlFieldReader::GetString(const YAML::Node& map,
                                const std::string& path,
                                const std::string& key,
                                bool required,
                                std::string* value,
                                bool* present) const {
  const YAML::Node node = map[key];
  if (!IsGiven(node, present)) {
    return !required || Fail(Join(path, key), "missing", map);
  }
  if (!node.IsScalar()) {
    return Fail(
        Join(path, key), "expected a text, got " + Describe(node), node);
  }
  *value = node.Scalar();
  if (value->empty()) return Fail(Join(path, key), "empty", node);
  // Names and paths: a NUL or a control character (a newline, an escape
  // sequence) would cut a path short or forge lines in outputs.
  for (size_t i = 0; i < value->size(); ++i) {
    const unsigned char c = static_cast<unsigned char>((*value)[i]);
    if (c < 0x20 || c == 0x7f) {
      char byte[8];
      std::snprintf(byte, sizeof(byte), "0x%02x", c);
      return Fail(Join(path, key),
                  std::string("control character ") + byte + " at character " +
                      std::to_string(i + 1) + " of " + QuoteForMessage(*value) +
                      "; names and paths must be printable",
                  node);
    }
  }
  return true;
}

bool YamlFieldReader::GetNumber(const YAML::Node& map,
                                const std::string& path,
                                const std::string& key,
                                bool required,
                                bool positive,
                                double* value,
                                bool* present) const {
  const YAML::Node node = map[key];
  if (!IsGiven(node, present)) {
    return !required || Fail(Join(path, key), "missing", map);
  }
  if (!node.IsScalar()) {
    return Fail(
        Join(path, key), "expected a number, got " + Describe(node), node);
  }
  std::string text = node.Scalar();
  // YAML 1.2 spellings of the special values (refused below as not finite).
  if (text == ".nan" || text == ".NaN" || text == ".NAN") text = "nan";
  if (text == ".inf" || text == ".Inf" || text == ".INF") text = "inf";
  if (text == "-.inf" || text == "-.Inf" || text == "-.INF") text = "-inf";
  bool out_of_range = false;
  if (!ParseDouble(text, value, &out_of_range)) {
    return Fail(Join(path, key),
                (out_of_range ? "number out of range of a double, got "
                              : "expected a number, got ") +
                    QuoteForMessage(node.Scalar()),
                node);
  }
  if (!std::isfinite(*value)) {
    return Fail(
        Join(path, key),
        "expected a finite number, got " + QuoteForMessage(node.Scalar()),
        node);
  }
  if (positive && !(*value > 0.0)) {
    return Fail(Join(path, key),
                "must be positive, got " + QuoteForMessage(node.Scalar()),
                node);
  }
  if (path == "robot" && (key == "wheelbase_m" || key == "counts_per_rev" ||
                          key.rfind("wheel_diameter", 0) == 0)) {
    const std::string problem =
        RobotFieldProblem(key == "counts_per_rev" ? key : "length", *value);
    if (!problem.empty()) return Fail(Join(path, key), problem, node);
  }
  return true;
}

}  // namespace odocal::internal
