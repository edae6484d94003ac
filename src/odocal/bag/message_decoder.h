// Decoding of recorded messages, driven by the message definition stored in
// the file (ros2msg or ros1msg text), so vendor message types decode as well
// as the standard ones: CDR (XCDR1 plain, as ROS 2 writes it) and ROS 1
// serialisation into a tree of values, and field paths into that tree.
//
// Units & frames: values are as serialized (ROS messages use SI units);
// stamps become seconds.
#ifndef ODOCAL_BAG_MESSAGE_DECODER_H_
#define ODOCAL_BAG_MESSAGE_DECODER_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "odocal/bag/bag_reader.h"

namespace odocal::bag {

// A decoded message: a tree of values.
struct Value {
  enum class Kind { kNumber, kString, kStruct, kArray };
  Kind kind = Kind::kNumber;
  // Every numeric primitive (bool as 0/1; int64 ticks are exact up to 2^53).
  double number = 0.0;
  // Exact value of integer primitives (also set for integers).
  int64_t integer = 0;
  bool is_integer = false;
  // kString.
  std::string text;
  // kStruct: the message type ("sensor_msgs/msg/JointState", "Header" as
  // the definition names it), for error messages.
  std::string type;
  // kStruct, in definition order.
  std::vector<std::pair<std::string, Value>> fields;
  // kArray.
  std::vector<Value> elements;
  // nullptr if absent.
  const Value* Field(std::string_view name) const;
};

struct MessageSchema;  // The parsed definition (message_schema.h).

class MessageDecoder {
 public:
  MessageDecoder();
  ~MessageDecoder();
  MessageDecoder(const MessageDecoder&) = delete;
  MessageDecoder& operator=(const MessageDecoder&) = delete;

  // Parses 'connection.schema' (ros2msg or ros1msg); when the file stores no
  // definition (old rosbag2 sqlite3 without message_definitions), uses
  // built-in definitions of sensor_msgs/JointState, nav_msgs/Odometry,
  // geometry_msgs/PoseStamped, geometry_msgs/TransformStamped,
  // tf2_msgs/TFMessage and their dependencies (std_msgs/Header,
  // builtin_interfaces/Time, geometry_msgs
  // Pose/Point/Quaternion/Twist/Vector3/...WithCovariance, Transform). False
  // + error naming the type and the line of the definition that does not
  // parse.
  static bool Create(const Connection& connection,
                     std::unique_ptr<MessageDecoder>* decoder,
                     std::string* error);
  // CDR (XCDR1 as ROS 2 writes it: 4-byte encapsulation header, little/big
  // endian, alignment relative to the payload after the header) or ROS 1
  // serialisation. False + error on a truncated or overlong message.
  bool Decode(const uint8_t* data,
              size_t size,
              Value* out,
              std::string* error) const;
  const std::string& type() const;
  // Whether the message's first field is 'header' of type std_msgs/Header
  // (ROS 1 "Header"), as the stamped messages have it.
  bool has_header() const;
  // Decodes only that header into '*out' (a struct with the one field
  // "header"): cheap for large messages (an image's pixels are not read).
  // False + error when the message has no header or it does not decode.
  bool DecodeHeader(const uint8_t* data,
                    size_t size,
                    Value* out,
                    std::string* error) const;

 private:
  std::string type_;
  bool cdr_ = true;
  std::unique_ptr<MessageSchema> schema_;
};

// A field path: "header.stamp", "drivers[0].measured_travel",
// "position[left_wheel_joint]". name[N] indexes an array; name[key] (key not
// an integer) selects the element of array 'name' at the index where the
// sibling string array "name" (JointState's convention) equals key.
class FieldPath {
 public:
  static bool Parse(std::string_view text, FieldPath* path, std::string* error);
  // nullptr + error ("no field 'foo' in sensor_msgs/msg/JointState; fields:
  // header, name, position, velocity, effort") when the path does not
  // resolve.
  const Value* Resolve(const Value& root, std::string* error) const;
  const std::string& text() const;

 private:
  struct Step {
    std::string field;
    // -1: no subscript; otherwise the index (when key is empty).
    int64_t index = -1;
    // Non-empty: select by the sibling "name" array.
    std::string key;
  };
  std::string text_;
  std::vector<Step> steps_;
};

// Stamps: builtin_interfaces/Time {sec, nanosec} (ROS 2) or ROS 1 time
// {secs, nsecs}: seconds as double.
bool StampSeconds(const Value& stamp, double* seconds, std::string* error);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_MESSAGE_DECODER_H_
