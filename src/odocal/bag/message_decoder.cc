#include "odocal/bag/message_decoder.h"

#include <cstring>
#include <utility>

#include "odocal/bag/bag_limits.h"
#include "odocal/bag/message_schema.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

// Most values one message may decode into (a Value takes about 150 bytes):
// wheel and pose messages hold tens; this bounds the memory a decoded
// message takes to about 150 MB whatever its size on the wire.
constexpr uint64_t kMaxDecodedValues = uint64_t{1} << 20;
// CDR writers may pad a payload to a multiple of 4 bytes.
constexpr size_t kMaxCdrTrailingPadding = 3;

// Reads CDR (aligned, either byte order) or ROS 1 (packed, little endian)
// primitives; every read checks the bytes left.
class WireReader {
 public:
  WireReader(const uint8_t* data, size_t size, bool cdr, bool big_endian)
      : data_(data), size_(size), cdr_(cdr), big_endian_(big_endian) {}

  size_t remaining() const { return size_ - offset_; }

  bool Align(size_t n) {
    if (!cdr_) return true;
    const size_t pad = (n - offset_ % n) % n;
    if (pad > remaining()) return false;
    offset_ += pad;
    return true;
  }

  template <typename T>
  bool Read(T* value) {
    if (!Align(sizeof(T)) || sizeof(T) > remaining()) return false;
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, data_ + offset_, sizeof(T));
    if (big_endian_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) {
        std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
      }
    }
    std::memcpy(value, bytes, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }

  bool ReadString(std::string* text) {
    uint32_t length = 0;
    if (!Read(&length) || length > remaining()) return false;
    size_t n = length;
    // CDR counts the terminating NUL.
    if (cdr_ && n > 0 && data_[offset_ + n - 1] == '\0') --n;
    text->assign(reinterpret_cast<const char*>(data_ + offset_), n);
    offset_ += length;
    return true;
  }

  bool cdr() const { return cdr_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
  bool cdr_;
  bool big_endian_;
};

template <typename T>
bool ReadNumber(WireReader* reader, bool integer, Value* out) {
  T value{};
  if (!reader->Read(&value)) return false;
  out->kind = Value::Kind::kNumber;
  out->number = static_cast<double>(value);
  out->is_integer = integer;
  if (integer) out->integer = static_cast<int64_t>(value);
  return true;
}

bool DecodePrimitive(Primitive primitive, WireReader* reader, Value* out) {
  switch (primitive) {
    case Primitive::kBool:
      return ReadNumber<uint8_t>(reader, true, out);
    case Primitive::kInt8:
      return ReadNumber<int8_t>(reader, true, out);
    case Primitive::kUint8:
      return ReadNumber<uint8_t>(reader, true, out);
    case Primitive::kInt16:
      return ReadNumber<int16_t>(reader, true, out);
    case Primitive::kUint16:
      return ReadNumber<uint16_t>(reader, true, out);
    case Primitive::kInt32:
      return ReadNumber<int32_t>(reader, true, out);
    case Primitive::kUint32:
      return ReadNumber<uint32_t>(reader, true, out);
    case Primitive::kInt64:
      return ReadNumber<int64_t>(reader, true, out);
    case Primitive::kUint64:
      return ReadNumber<uint64_t>(reader, true, out);
    case Primitive::kFloat32:
      return ReadNumber<float>(reader, false, out);
    case Primitive::kFloat64:
      return ReadNumber<double>(reader, false, out);
    case Primitive::kString:
      out->kind = Value::Kind::kString;
      return reader->ReadString(&out->text);
    case Primitive::kStruct:
      return false;
  }
  return false;
}

// Decodes a message into a tree of Values with bounds by construction: every
// Value is paid for from 'budget_' before it is allocated (a struct's fields
// when the struct is entered, an array's elements before the array is
// sized), and an array's count is checked against the bytes left first (each
// element takes at least FieldDef::element_min_bytes on the wire). So a
// decoded message holds at most kMaxDecodedValues Values, whatever counts
// its bytes declare.
class TreeDecoder {
 public:
  TreeDecoder(const MessageSchema& schema, WireReader* reader)
      : schema_(schema), reader_(reader) {}

  // The root: one Value, then its fields.
  bool Root(Value* out, std::string* path, std::string* what) {
    return Take(1, what) && Struct(0, out, path, what);
  }
  // On failure '*what' says what went wrong and '*path' where.
  bool Struct(int type, Value* out, std::string* path, std::string* what);
  bool Field(const FieldDef& field,
             Value* out,
             std::string* path,
             std::string* what);

 private:
  // Pays for 'n' Values before they are allocated.
  bool Take(uint64_t n, std::string* what) {
    if (n > budget_) {
      *what = "more than " + std::to_string(kMaxDecodedValues) +
              " values in one message";
      return false;
    }
    budget_ -= n;
    return true;
  }
  // One value of the field's type, already paid for.
  bool One(const FieldDef& field,
           Value* out,
           std::string* path,
           std::string* what) {
    if (field.primitive == Primitive::kStruct) {
      return Struct(field.type, out, path, what);
    }
    if (!DecodePrimitive(field.primitive, reader_, out)) {
      *what = "the message ends inside it";
      return false;
    }
    return true;
  }

  const MessageSchema& schema_;
  WireReader* reader_;
  uint64_t budget_ = kMaxDecodedValues;
};

bool TreeDecoder::Field(const FieldDef& field,
                        Value* out,
                        std::string* path,
                        std::string* what) {
  if (!field.is_array) return One(field, out, path, what);
  uint64_t count = field.fixed_length;
  if (count == 0) {
    uint32_t n = 0;
    if (!reader_->Read(&n)) {
      *what = "the message ends inside its length";
      return false;
    }
    count = n;
  }
  const uint64_t element_bytes = field.element_min_bytes;
  const bool too_many = element_bytes == 0
                            ? count > kMaxEmptyElements
                            : count > reader_->remaining() / element_bytes;
  if (too_many) {
    *what = std::to_string(count) +
            " elements, more than the rest of the message can hold";
    return false;
  }
  if (!Take(count, what)) return false;
  out->kind = Value::Kind::kArray;
  out->elements.resize(static_cast<size_t>(count));
  for (uint64_t i = 0; i < count; ++i) {
    if (!One(field, &out->elements[i], path, what)) {
      *path =
          "[" + std::to_string(i) + "]" + (path->empty() ? "" : ".") + *path;
      return false;
    }
  }
  return true;
}

bool TreeDecoder::Struct(int type,
                         Value* out,
                         std::string* path,
                         std::string* what) {
  const TypeDef& definition = schema_.types[type];
  out->kind = Value::Kind::kStruct;
  out->type = definition.name;
  if (!Take(definition.fields.size(), what)) return false;
  out->fields.resize(definition.fields.size());
  if (definition.fields.empty() && reader_->cdr()) {
    // ROS 2 gives an empty message one uint8 member.
    uint8_t dummy = 0;
    if (!reader_->Read(&dummy)) {
      *what = "the message ends inside an empty struct";
      return false;
    }
  }
  for (size_t i = 0; i < definition.fields.size(); ++i) {
    const FieldDef& field = definition.fields[i];
    out->fields[i].first = field.name;
    if (!Field(field, &out->fields[i].second, path, what)) {
      const bool index_first = !path->empty() && (*path)[0] == '[';
      *path = field.name + (path->empty() || index_first ? "" : ".") + *path;
      return false;
    }
  }
  return true;
}

}  // namespace

MessageDecoder::MessageDecoder() = default;
MessageDecoder::~MessageDecoder() = default;

const std::string& MessageDecoder::type() const { return type_; }

bool MessageDecoder::Create(const Connection& connection,
                            std::unique_ptr<MessageDecoder>* decoder,
                            std::string* error) {
  const bool cdr = connection.message_encoding == "cdr";
  if (!cdr && connection.message_encoding != "ros1") {
    return Fail(error,
                "topic " + connection.topic + ": message encoding '" +
                    connection.message_encoding + "' (supported: cdr, ros1)");
  }
  const std::string& encoding = connection.schema_encoding;
  if (!connection.schema.empty() && encoding != "ros2msg" &&
      encoding != "ros1msg") {
    return Fail(error,
                "topic " + connection.topic + ": definition of " +
                    connection.type + " is '" + encoding +
                    "' (supported: ros2msg, ros1msg)");
  }
  if (connection.schema.empty() && !cdr) {
    return Fail(error,
                "topic " + connection.topic +
                    ": the file stores no definition of " + connection.type);
  }
  auto schema = std::make_unique<MessageSchema>();
  if (!ParseMessageSchema(connection.type,
                          connection.schema,
                          cdr ? Dialect::kRos2 : Dialect::kRos1,
                          schema.get(),
                          error)) {
    return false;
  }
  decoder->reset(new MessageDecoder());
  (*decoder)->type_ = connection.type;
  (*decoder)->cdr_ = cdr;
  (*decoder)->schema_ = std::move(schema);
  return true;
}

bool MessageDecoder::Decode(const uint8_t* data,
                            size_t size,
                            Value* out,
                            std::string* error) const {
  bool big_endian = false;
  if (cdr_) {
    // Encapsulation: 0x00 0x00 CDR big endian, 0x00 0x01 little endian,
    // then two option bytes.
    if (size < 4) {
      return Fail(error,
                  type_ + ": message of " + std::to_string(size) +
                      " bytes, shorter than the CDR header");
    }
    if (data[0] != 0 || data[1] > 1) {
      return Fail(error,
                  type_ + ": CDR encapsulation " + std::to_string(data[0]) +
                      "," + std::to_string(data[1]) +
                      " (supported: XCDR1 plain, 0,0 and 0,1)");
    }
    big_endian = data[1] == 0;
    data += 4;
    size -= 4;
  }
  WireReader reader(data, size, cdr_, big_endian);
  TreeDecoder tree(*schema_, &reader);
  std::string path;
  std::string what;
  *out = Value();
  if (!tree.Root(out, &path, &what)) {
    return Fail(error,
                type_ + ": message of " + std::to_string(size) +
                    " bytes: field '" + path + "': " + what);
  }
  const size_t allowed = cdr_ ? kMaxCdrTrailingPadding : 0;
  if (reader.remaining() > allowed) {
    return Fail(error,
                type_ + ": message of " + std::to_string(size) + " bytes has " +
                    std::to_string(reader.remaining()) +
                    " bytes after its last field (not a " + type_ + "?)");
  }
  out->type = type_;
  return true;
}

}  // namespace odocal::bag

namespace odocal::bag {

bool MessageDecoder::has_header() const {
  const TypeDef& root = schema_->types[0];
  if (root.fields.empty()) return false;
  const FieldDef& first = root.fields[0];
  if (first.name != "header" || first.primitive != Primitive::kStruct ||
      first.is_array) {
    return false;
  }
  const std::string& type = schema_->types[first.type].name;
  return type == "std_msgs/Header" || type == "std_msgs/msg/Header" ||
         type == "Header";
}

bool MessageDecoder::DecodeHeader(const uint8_t* data,
                                  size_t size,
                                  Value* out,
                                  std::string* error) const {
  if (!has_header()) return Fail(error, type_ + ": no std_msgs/Header");
  bool big_endian = false;
  if (cdr_) {
    if (size < 4 || data[0] != 0 || data[1] > 1) {
      return Fail(error, type_ + ": no CDR encapsulation header");
    }
    big_endian = data[1] == 0;
    data += 4;
    size -= 4;
  }
  WireReader reader(data, size, cdr_, big_endian);
  TreeDecoder tree(*schema_, &reader);
  std::string path, what;
  *out = Value();
  out->kind = Value::Kind::kStruct;
  out->type = type_;
  out->fields.resize(1);
  out->fields[0].first = "header";
  if (!tree.Field(
          schema_->types[0].fields[0], &out->fields[0].second, &path, &what)) {
    return Fail(error,
                type_ + ": message of " + std::to_string(size) +
                    " bytes: field 'header." + path + "': " + what);
  }
  return true;
}

}  // namespace odocal::bag
