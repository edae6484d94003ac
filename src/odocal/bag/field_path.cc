// Value::Field, FieldPath and StampSeconds (message_decoder.h).
#include <cctype>
#include <string>

#include "odocal/bag/message_decoder.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

std::string FieldNames(const Value& value) {
  std::string names;
  for (const auto& field : value.fields) {
    names += (names.empty() ? "" : ", ") + field.first;
  }
  return names;
}

bool IsIndex(const std::string& text) {
  if (text.empty() || text.size() > 18) return false;
  for (char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

}  // namespace

const Value* Value::Field(std::string_view name) const {
  for (const auto& field : fields) {
    if (field.first == name) return &field.second;
  }
  return nullptr;
}

bool FieldPath::Parse(std::string_view text,
                      FieldPath* path,
                      std::string* error) {
  path->text_ = std::string(text);
  path->steps_.clear();
  const std::string quoted = "field path '" + std::string(text) + "': ";
  size_t i = 0;
  while (i <= text.size()) {
    Step step;
    while (i < text.size() && text[i] != '.' && text[i] != '[') {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if (std::isalnum(c) == 0 && c != '_') {
        return Fail(error,
                    quoted + "unexpected '" + std::string(1, text[i]) + "'");
      }
      step.field += text[i++];
    }
    if (step.field.empty()) return Fail(error, quoted + "empty field name");
    if (i < text.size() && text[i] == '[') {
      const size_t close = text.find(']', i);
      if (close == std::string_view::npos) {
        return Fail(error, quoted + "'[' without ']'");
      }
      const std::string subscript(text.substr(i + 1, close - i - 1));
      if (subscript.empty()) return Fail(error, quoted + "empty '[]'");
      if (IsIndex(subscript)) {
        step.index = std::stoll(subscript);
      } else {
        step.key = subscript;
      }
      i = close + 1;
    }
    path->steps_.push_back(std::move(step));
    if (i == text.size()) break;
    if (text[i] != '.') {
      return Fail(error, quoted + "expected '.' after ']'");
    }
    ++i;
  }
  return true;
}

const std::string& FieldPath::text() const { return text_; }

const Value* FieldPath::Resolve(const Value& root, std::string* error) const {
  const Value* current = &root;
  std::string where;  // The path resolved so far.
  for (const Step& step : steps_) {
    if (current->kind != Value::Kind::kStruct) {
      Fail(error,
           text_ + ": '" + where + "' is not a message, it has no '" +
               step.field + "'");
      return nullptr;
    }
    const Value* field = current->Field(step.field);
    if (field == nullptr) {
      Fail(error,
           "no field '" + step.field + "' in " + current->type +
               "; fields: " + FieldNames(*current));
      return nullptr;
    }
    const Value* parent = current;
    where += (where.empty() ? "" : ".") + step.field;
    current = field;
    if (step.index < 0 && step.key.empty()) continue;
    if (current->kind != Value::Kind::kArray) {
      Fail(error, text_ + ": '" + where + "' is not an array");
      return nullptr;
    }
    int64_t index = step.index;
    if (!step.key.empty()) {
      const Value* names = parent->Field("name");
      if (names == nullptr || names->kind != Value::Kind::kArray) {
        Fail(error,
             text_ + ": [" + step.key +
                 "] selects by the 'name' "
                 "array, and " +
                 parent->type + " has none");
        return nullptr;
      }
      std::string listed;
      for (size_t i = 0; i < names->elements.size() && index < 0; ++i) {
        if (names->elements[i].text == step.key)
          index = static_cast<int64_t>(i);
        listed += (listed.empty() ? "" : ", ") + names->elements[i].text;
      }
      if (index < 0) {
        Fail(error,
             text_ + ": no '" + step.key +
                 "' in name; names: " + (listed.empty() ? "(none)" : listed));
        return nullptr;
      }
    }
    if (index >= static_cast<int64_t>(current->elements.size())) {
      Fail(error,
           text_ + ": index " + std::to_string(index) + " out of range: '" +
               where + "' has " + std::to_string(current->elements.size()) +
               " elements");
      return nullptr;
    }
    current = &current->elements[static_cast<size_t>(index)];
    where += "[" + std::to_string(index) + "]";
  }
  return current;
}

bool StampSeconds(const Value& stamp, double* seconds, std::string* error) {
  const Value* sec = stamp.Field("sec");
  const Value* nanosec = stamp.Field("nanosec");
  if (sec == nullptr || nanosec == nullptr) {
    sec = stamp.Field("secs");
    nanosec = stamp.Field("nsecs");
  }
  if (stamp.kind != Value::Kind::kStruct || sec == nullptr ||
      nanosec == nullptr || !sec->is_integer || !nanosec->is_integer) {
    return Fail(error,
                "not a stamp (expected {sec, nanosec} or {secs, "
                "nsecs}; fields: " +
                    FieldNames(stamp) + ")");
  }
  *seconds = static_cast<double>(sec->integer) +
             static_cast<double>(nanosec->integer) * 1e-9;
  return true;
}

}  // namespace odocal::bag
