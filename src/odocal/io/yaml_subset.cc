// ParseYamlSubset; see io/yaml_subset.h.
#include "odocal/io/yaml_subset.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace odocal::internal {
namespace {

struct Line {
  int indent = 0;         // Leading spaces.
  std::string_view text;  // After them; never empty.
};

// Splits 'text' into lines; false for a byte outside printable ASCII (but
// the line ends), an empty or blank line, trailing blanks, or a document
// marker or directive.
bool SplitLines(std::string_view text, std::vector<Line>* lines) {
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    for (const char c : line) {
      if (c < 0x20 || c > 0x7e) return false;
    }
    const size_t first = line.find_first_not_of(' ');
    if (first == std::string_view::npos || line.back() == ' ') return false;
    Line entry;
    entry.indent = static_cast<int>(first);
    entry.text = line.substr(first);
    if (entry.text.substr(0, 3) == "---" || entry.text.substr(0, 3) == "..." ||
        entry.text[0] == '%') {
      return false;
    }
    lines->push_back(entry);
    start = end + 1;
  }
  return !lines->empty();
}

bool IsKeyStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsKeyChar(char c) { return IsKeyStart(c) || (c >= '0' && c <= '9'); }
bool IsPlainChar(char c) {
  return IsKeyChar(c) || c == '.' || c == '/' || c == '+' || c == '-';
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A plain scalar of letters, digits and "_./+-" that starts with a letter,
// a digit or '_', or with '.', '-' or '+' and '.' before a digit ("-0.5",
// ".5", "+1"), and is none of YAML's null words (yaml-cpp makes those a null
// node).
bool IsPlainScalar(std::string_view text) {
  if (text.empty() || !std::all_of(text.begin(), text.end(), IsPlainChar)) {
    return false;
  }
  std::string_view head = text;
  if (head[0] == '-' || head[0] == '+') head.remove_prefix(1);
  if (!head.empty() && head[0] == '.') head.remove_prefix(1);
  if (head.empty() || (head.size() != text.size() && !IsDigit(head[0]))) {
    return false;
  }
  if (!IsKeyChar(head[0])) return false;
  return text != "null" && text != "Null" && text != "NULL";
}

// Reads a key ("name:") at the start of 'text'; '*rest' is what follows
// the ':'.
bool ReadKey(std::string_view text,
             std::string_view* key,
             std::string_view* rest) {
  if (text.empty() || !IsKeyStart(text[0])) return false;
  size_t end = 1;
  while (end < text.size() && IsKeyChar(text[end])) ++end;
  if (end == text.size() || text[end] != ':') return false;
  *key = text.substr(0, end);
  *rest = text.substr(end + 1);
  return true;
}

// A scalar value: plain, or "..." without '"' or '\'.
bool ReadScalar(std::string_view text, std::string* value) {
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
    const std::string_view inner = text.substr(1, text.size() - 2);
    if (inner.find_first_of("\"\\") != std::string_view::npos) return false;
    value->assign(inner);
    return true;
  }
  if (!IsPlainScalar(text)) return false;
  value->assign(text);
  return true;
}

// Adds 'key' to 'keys' unless a map already has it.
bool AddKey(std::string_view key, std::vector<std::string_view>* keys) {
  if (std::find(keys->begin(), keys->end(), key) != keys->end()) return false;
  keys->push_back(key);
  return true;
}

// "{a: 1, b: 2}" with plain scalar values.
bool ReadFlowMap(std::string_view text, YAML::Node* map) {
  if (text.size() < 2 || text.front() != '{' || text.back() != '}') {
    return false;
  }
  std::string_view rest = text.substr(1, text.size() - 2);
  std::vector<std::string_view> keys;
  *map = YAML::Node(YAML::NodeType::Map);
  for (;;) {
    std::string_view key;
    if (!ReadKey(rest, &key, &rest) || rest.substr(0, 1) != " ") return false;
    rest.remove_prefix(1);
    const size_t comma = rest.find(',');
    const std::string_view value = rest.substr(0, comma);
    if (!IsPlainScalar(value) || !AddKey(key, &keys)) return false;
    map->force_insert(std::string(key), std::string(value));
    if (comma == std::string_view::npos) return true;
    rest.remove_prefix(comma + 1);
    if (rest.substr(0, 1) != " ") return false;
    rest.remove_prefix(1);
  }
}

class SubsetParser {
 public:
  explicit SubsetParser(std::vector<Line> lines) : lines_(std::move(lines)) {}

  bool ParseDocument(YAML::Node* root) {
    if (lines_[0].indent != 0) return false;
    *root = YAML::Node(YAML::NodeType::Map);
    return ParseMap(0, root) && next_ == lines_.size();
  }

 private:
  // The keys of a block map at 'indent', from line next_ on, until a line
  // indented less.
  bool ParseMap(int indent, YAML::Node* map) {
    std::vector<std::string_view> keys;
    while (next_ < lines_.size() && lines_[next_].indent >= indent) {
      const Line& line = lines_[next_];
      std::string_view key;
      std::string_view rest;
      if (line.indent != indent || !ReadKey(line.text, &key, &rest) ||
          !AddKey(key, &keys)) {
        return false;
      }
      ++next_;
      YAML::Node value;
      if (rest.empty()) {
        if (!ParseBlock(indent, &value)) return false;
      } else if (rest[0] != ' ') {
        return false;
      } else if (rest.substr(1, 1) == "{") {
        if (!ReadFlowMap(rest.substr(1), &value)) return false;
      } else {
        std::string scalar;
        if (!ReadScalar(rest.substr(1), &scalar)) return false;
        value = YAML::Node(scalar);
      }
      map->force_insert(std::string(key), value);
    }
    return true;
  }

  // The value of a key that ends its line: a block map or a block list of
  // maps, indented more than the key.
  bool ParseBlock(int key_indent, YAML::Node* value) {
    if (next_ >= lines_.size() || lines_[next_].indent <= key_indent) {
      return false;  // A null value.
    }
    const int indent = lines_[next_].indent;
    if (lines_[next_].text.substr(0, 2) != "- ") {
      *value = YAML::Node(YAML::NodeType::Map);
      return ParseMap(indent, value);
    }
    *value = YAML::Node(YAML::NodeType::Sequence);
    while (next_ < lines_.size() && lines_[next_].indent == indent &&
           lines_[next_].text.substr(0, 2) == "- ") {
      // The item's first key follows "- "; its other keys are indented as
      // that key.
      Line& line = lines_[next_];
      line.indent += 2;
      line.text.remove_prefix(2);
      if (line.text[0] == ' ') return false;
      YAML::Node item(YAML::NodeType::Map);
      if (!ParseMap(line.indent, &item)) return false;
      value->push_back(item);
    }
    return next_ >= lines_.size() || lines_[next_].indent < indent;
  }

  std::vector<Line> lines_;
  size_t next_ = 0;
};

}  // namespace

bool ParseYamlSubset(std::string_view text, YAML::Node* root) {
  std::vector<Line> lines;
  if (!SplitLines(text, &lines)) return false;
  SubsetParser parser(std::move(lines));
  YAML::Node parsed;
  if (!parser.ParseDocument(&parsed)) return false;
  *root = parsed;
  return true;
}

}  // namespace odocal::internal
