// Message definitions (the .msg text a recorder stores: the root type, then
// each dependency after a "=====" line and "MSG: pkg/Type") parsed into a
// table of types that the decoders walk. Both dialects: ros2msg (bounded
// strings and sequences, default values, "byte" unsigned) and ros1msg
// ("Header" is std_msgs/Header, "byte" signed, time {secs, nsecs}).
// Comments and constants are skipped. A type the text does not define falls
// back to the built-in definitions (builtin_definitions.h).
//
// Units & frames: none (definitions only).
#ifndef ODOCAL_BAG_MESSAGE_SCHEMA_H_
#define ODOCAL_BAG_MESSAGE_SCHEMA_H_

#include <cstdint>
#include <string>
#include <vector>

namespace odocal::bag {

enum class Primitive {
  kStruct,  // A message type: FieldDef::type is its index.
  kBool,
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kInt64,
  kUint64,
  kFloat32,
  kFloat64,
  kString,
};

struct FieldDef {
  std::string name;
  Primitive primitive = Primitive::kStruct;
  int type = -1;  // Index into MessageSchema::types when kStruct.
  bool is_array = false;
  // Arrays: > 0 for a fixed-size array T[N] (no length on the wire),
  // 0 for a sequence T[] or T[<=N] (a u32 count first).
  uint64_t fixed_length = 0;
  // Fewest bytes one value of the field's type (one element of an array)
  // takes on the wire: a primitive's size (4 for a string, its length), a
  // struct's TypeDef::min_bytes. Bounds an array's count by the bytes left
  // before anything is allocated.
  uint64_t element_min_bytes = 0;
};

struct TypeDef {
  std::string name;  // As the text names it ("std_msgs/Header").
  std::vector<FieldDef> fields;
  // Fewest bytes one value takes on the wire (ROS 1; CDR adds padding):
  // bounds the element count of an array before anything is allocated.
  // Saturates at 2^32, beyond any message (nested fixed arrays would
  // otherwise overflow it).
  uint64_t min_bytes = 0;
};

struct MessageSchema {
  std::vector<TypeDef> types;  // types[0] is the root.
};

enum class Dialect { kRos1, kRos2 };

// Parses 'text' (may be empty: then the built-in definition of 'root_type',
// if any) into '*schema'. False + error "definition of <type>: line <n>:
// <what>" naming the type and the line that does not parse, an undefined
// type or a recursive definition.
bool ParseMessageSchema(const std::string& root_type,
                        const std::string& text,
                        Dialect dialect,
                        MessageSchema* schema,
                        std::string* error);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_MESSAGE_SCHEMA_H_
