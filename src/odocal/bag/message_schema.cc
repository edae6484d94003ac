#include "odocal/bag/message_schema.h"

#include <algorithm>
#include <cctype>
#include <deque>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/builtin_definitions.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

// Largest fixed array length a definition may declare (float64[36] is the
// largest in the common messages).
constexpr uint64_t kMaxFixedLength = uint64_t{1} << 24;
// TypeDef::min_bytes saturates here: more than any message may hold
// (kMaxMessageBytes), and small enough that min_bytes * kMaxFixedLength and
// a sum of two never overflow 64 bits.
constexpr uint64_t kMaxMinBytes = uint64_t{1} << 32;

struct Section {
  std::string name;
  std::string body;
  int first_line = 1;  // Line of the body's first line in the whole text.
};

bool IsSeparator(std::string_view line) {
  return line.size() >= 3 && line.find_first_not_of('=') == std::string::npos;
}

std::string_view Trim(std::string_view text) {
  const size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return {};
  const size_t end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

bool IsIdentifier(std::string_view name) {
  if (name.empty() || std::isalpha(static_cast<unsigned char>(name[0])) == 0) {
    return false;
  }
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') {
      return false;
    }
  }
  return true;
}

// Splits the stored text into the root's section and one per "MSG:" line.
bool SplitSections(const std::string& root,
                   const std::string& text,
                   std::vector<Section>* sections,
                   std::string* error) {
  sections->push_back({root, "", 1});
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  bool expect_name = false;
  while (std::getline(lines, line)) {
    ++number;
    const std::string_view trimmed = Trim(line);
    if (IsSeparator(trimmed)) {
      expect_name = true;
      continue;
    }
    if (expect_name) {
      if (trimmed.empty()) continue;
      if (trimmed.substr(0, 4) != "MSG:") {
        return Fail(error,
                    "definition of " + root + ": line " +
                        std::to_string(number) +
                        ": expected 'MSG: <type>' after '==='");
      }
      sections->push_back(
          {std::string(Trim(trimmed.substr(4))), "", number + 1});
      expect_name = false;
      continue;
    }
    sections->back().body += line;
    sections->back().body += '\n';
  }
  return true;
}

bool ParsePrimitive(std::string_view name, Dialect dialect, Primitive* out) {
  static const std::map<std::string_view, Primitive> kNames = {
      {"bool", Primitive::kBool},
      {"int8", Primitive::kInt8},
      {"uint8", Primitive::kUint8},
      {"int16", Primitive::kInt16},
      {"uint16", Primitive::kUint16},
      {"int32", Primitive::kInt32},
      {"uint32", Primitive::kUint32},
      {"int64", Primitive::kInt64},
      {"uint64", Primitive::kUint64},
      {"float32", Primitive::kFloat32},
      {"float64", Primitive::kFloat64},
      {"string", Primitive::kString},
      {"char", Primitive::kUint8}};
  if (name == "byte") {
    // ROS 1's byte is the deprecated int8; ROS 2's is an octet.
    *out = dialect == Dialect::kRos1 ? Primitive::kInt8 : Primitive::kUint8;
    return true;
  }
  const auto it = kNames.find(name);
  if (it == kNames.end()) return false;
  *out = it->second;
  return true;
}

uint64_t PrimitiveBytes(Primitive primitive) {
  switch (primitive) {
    case Primitive::kBool:
    case Primitive::kInt8:
    case Primitive::kUint8:
      return 1;
    case Primitive::kInt16:
    case Primitive::kUint16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kUint32:
    case Primitive::kFloat32:
    case Primitive::kString:  // Its u32 length.
      return 4;
    case Primitive::kInt64:
    case Primitive::kUint64:
    case Primitive::kFloat64:
      return 8;
    case Primitive::kStruct:
      return 0;
  }
  return 0;
}

class SchemaBuilder {
 public:
  SchemaBuilder(const std::string& root,
                Dialect dialect,
                std::vector<Section> sections,
                MessageSchema* schema)
      : root_(root),
        dialect_(dialect),
        sections_(std::move(sections)),
        schema_(schema) {
    for (const Section& section : sections_) {
      by_name_.emplace(NormalizeTypeName(section.name), &section);
    }
  }

  bool BuildRoot(std::string* error) {
    int index = 0;
    return Build(sections_[0], 0, &index, error);
  }

 private:
  std::string Where(const Section& section, int line) const {
    return "definition of " + section.name + ": line " +
           std::to_string(section.first_line + line - 1) + ": ";
  }

  // A section (of the text, or built in) for a type named in 'from'.
  const Section* Find(const std::string& name, const Section& from) {
    std::string full = name;
    if (full == "Header" && dialect_ == Dialect::kRos1) {
      full = "std_msgs/Header";
    } else if (full.find('/') == std::string::npos) {
      const std::string package = from.name.substr(0, from.name.find('/'));
      full = package + "/" + full;
    }
    full = NormalizeTypeName(full);
    const auto it = by_name_.find(full);
    if (it != by_name_.end()) return it->second;
    const std::string* builtin = BuiltinDefinition(full);
    if (builtin == nullptr) return nullptr;
    builtins_.push_back({full, *builtin, 1});
    by_name_.emplace(full, &builtins_.back());
    return &builtins_.back();
  }

  // The two-field time and duration types.
  int TimeType(bool duration) {
    const std::string name = duration ? "duration" : "time";
    const auto it = built_.find(name);
    if (it != built_.end()) return it->second;
    TypeDef type;
    type.name = name;
    const bool ros1 = dialect_ == Dialect::kRos1;
    type.fields.push_back(
        {ros1 ? "secs" : "sec",
         ros1 && !duration ? Primitive::kUint32 : Primitive::kInt32});
    type.fields.push_back(
        {ros1 ? "nsecs" : "nanosec",
         ros1 && duration ? Primitive::kInt32 : Primitive::kUint32});
    type.min_bytes = 8;
    schema_->types.push_back(std::move(type));
    built_[name] = static_cast<int>(schema_->types.size()) - 1;
    return built_[name];
  }

  bool ParseType(std::string_view token,
                 const Section& section,
                 int line,
                 int depth,
                 FieldDef* field,
                 std::string* error);
  bool ParseLine(std::string_view line,
                 const Section& section,
                 int number,
                 int depth,
                 TypeDef* type,
                 std::string* error);
  bool Build(const Section& section, int depth, int* index, std::string* error);

  std::string root_;
  Dialect dialect_;
  std::vector<Section> sections_;
  std::deque<Section> builtins_;  // A deque: pointers to it stay valid.
  std::map<std::string, const Section*> by_name_;
  std::map<std::string, int> built_;
  std::set<std::string> in_progress_;
  MessageSchema* schema_;
};

bool SchemaBuilder::ParseType(std::string_view token,
                              const Section& section,
                              int line,
                              int depth,
                              FieldDef* field,
                              std::string* error) {
  const size_t bracket = token.find('[');
  std::string_view base = token.substr(0, bracket);
  if (bracket != std::string_view::npos) {
    std::string_view size = token.substr(bracket + 1);
    if (size.empty() || size.back() != ']') {
      return Fail(
          error,
          Where(section, line) + "bad array type '" + std::string(token) + "'");
    }
    size.remove_suffix(1);
    field->is_array = true;
    // T[<=N] is a sequence with an upper bound: on the wire like T[].
    const bool bounded = size.substr(0, 2) == "<=";
    if (bounded) size.remove_prefix(2);
    if (bounded || !size.empty()) {
      uint64_t n = 0;
      for (char c : size) {
        if (std::isdigit(static_cast<unsigned char>(c)) == 0 ||
            n > kMaxFixedLength) {
          return Fail(error,
                      Where(section, line) + "bad array size in '" +
                          std::string(token) + "'");
        }
        n = n * 10 + static_cast<uint64_t>(c - '0');
      }
      if (n == 0 || n > kMaxFixedLength) {
        return Fail(error,
                    Where(section, line) + "bad array size in '" +
                        std::string(token) + "'");
      }
      if (!bounded) field->fixed_length = n;
    }
  }
  const size_t bound = base.find("<=");  // A bounded string: string<=10.
  if (bound != std::string_view::npos) base = base.substr(0, bound);
  if (base == "wstring") {
    return Fail(error, Where(section, line) + "wstring is not supported");
  }
  if (base == "time" || base == "duration") {
    field->primitive = Primitive::kStruct;
    field->type = TimeType(base == "duration");
    return true;
  }
  if (ParsePrimitive(base, dialect_, &field->primitive)) return true;
  for (char c : base) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' &&
        c != '/') {
      return Fail(
          error,
          Where(section, line) + "bad type name '" + std::string(token) + "'");
    }
  }
  const Section* dependency = Find(std::string(base), section);
  if (dependency == nullptr) {
    return Fail(error,
                Where(section, line) + "type '" + std::string(base) +
                    "' is not defined in the file (and not built in)");
  }
  field->primitive = Primitive::kStruct;
  return Build(*dependency, depth + 1, &field->type, error);
}

bool SchemaBuilder::ParseLine(std::string_view line,
                              const Section& section,
                              int number,
                              int depth,
                              TypeDef* type,
                              std::string* error) {
  line = Trim(line);
  if (line.empty() || line[0] == '#') return true;
  const size_t type_end = line.find_first_of(" \t");
  if (type_end == std::string_view::npos) {
    return Fail(error,
                Where(section, number) + "'" + std::string(line) +
                    "' has a type but no field name");
  }
  const std::string_view type_token = line.substr(0, type_end);
  std::string_view rest = Trim(line.substr(type_end));
  const size_t name_end = rest.find_first_of(" \t=#");
  const std::string_view name = rest.substr(0, name_end);
  rest = name_end == std::string_view::npos ? std::string_view()
                                            : Trim(rest.substr(name_end));
  if (!rest.empty() && rest[0] == '=') return true;  // A constant.
  if (!IsIdentifier(name)) {
    return Fail(
        error,
        Where(section, number) + "bad field name '" + std::string(name) + "'");
  }
  // Anything after the name is a ROS 2 default value or a comment.
  FieldDef field;
  field.name = std::string(name);
  if (!ParseType(type_token, section, number, depth, &field, error)) {
    return false;
  }
  const uint64_t element = field.primitive == Primitive::kStruct
                               ? schema_->types[field.type].min_bytes
                               : PrimitiveBytes(field.primitive);
  field.element_min_bytes = element;
  // Both factors are at most 2^24 and 2^32 (kMaxMinBytes): no overflow.
  const uint64_t bytes = !field.is_array ? element
                         : field.fixed_length == 0
                             ? 4
                             : element * field.fixed_length;
  type->min_bytes = std::min(kMaxMinBytes, type->min_bytes + bytes);
  type->fields.push_back(std::move(field));
  return true;
}

bool SchemaBuilder::Build(const Section& section,
                          int depth,
                          int* index,
                          std::string* error) {
  const std::string key = NormalizeTypeName(section.name);
  const auto done = built_.find(key);
  if (done != built_.end()) {
    *index = done->second;
    return true;
  }
  if (in_progress_.count(key) != 0 || depth > kMaxTypeDepth) {
    return Fail(error,
                "definition of " + root_ + ": type " + section.name +
                    " contains itself (a recursive definition)");
  }
  in_progress_.insert(key);
  TypeDef type;
  type.name = section.name;
  std::istringstream lines(section.body);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    if (!ParseLine(line, section, ++number, depth, &type, error)) return false;
  }
  in_progress_.erase(key);
  schema_->types.push_back(std::move(type));
  *index = static_cast<int>(schema_->types.size()) - 1;
  built_[key] = *index;
  return true;
}

}  // namespace

bool ParseMessageSchema(const std::string& root_type,
                        const std::string& text,
                        Dialect dialect,
                        MessageSchema* schema,
                        std::string* error) {
  std::vector<Section> sections;
  if (text.empty()) {
    const std::string* builtin = BuiltinDefinition(root_type);
    if (builtin == nullptr) {
      return Fail(error,
                  "no definition of " + root_type +
                      " in the file, and odocal has none built in");
    }
    sections.push_back({root_type, *builtin, 1});
  } else if (!SplitSections(root_type, text, &sections, error)) {
    return false;
  }
  schema->types.clear();
  SchemaBuilder builder(root_type, dialect, std::move(sections), schema);
  if (!builder.BuildRoot(error)) return false;
  // Build() appends a type after its dependencies: the root comes last.
  // Move it to the front and renumber.
  const int root = static_cast<int>(schema->types.size()) - 1;
  std::vector<TypeDef> ordered;
  std::vector<int> new_index(schema->types.size());
  ordered.push_back(std::move(schema->types[root]));
  new_index[root] = 0;
  for (int i = 0; i < root; ++i) {
    new_index[i] = static_cast<int>(ordered.size());
    ordered.push_back(std::move(schema->types[i]));
  }
  for (TypeDef& type : ordered) {
    for (FieldDef& field : type.fields) {
      if (field.primitive == Primitive::kStruct)
        field.type = new_index[field.type];
    }
  }
  schema->types = std::move(ordered);
  return true;
}

}  // namespace odocal::bag
