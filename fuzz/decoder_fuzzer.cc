// libFuzzer target: the message definition parser and the CDR / ROS 1
// decoders (src/odocal/bag/message_schema.cc, message_decoder.cc) and field
// paths on arbitrary input: byte 0 picks the encoding (even: CDR, odd: ROS
// 1), then the type name up to a newline, the definition up to a NUL, and
// the serialized message. Seeds: fuzz/corpus/decoder_fuzzer, payloads
// written by @foxglove/rosmsg2-serialization and python3-rosbag
// (fuzz/make_bag_seeds.py). Must never crash, hang, leak or trip
// ASan/UBSan.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool ros1 = (data[0] & 1) != 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1),
                              size - 1);
  const size_t newline = rest.find('\n');
  if (newline == std::string_view::npos) return 0;
  const size_t nul = rest.find('\0', newline + 1);
  if (nul == std::string_view::npos) return 0;
  odocal::bag::Connection connection;
  connection.topic = "/fuzz";
  connection.type = std::string(rest.substr(0, newline));
  connection.message_encoding = ros1 ? "ros1" : "cdr";
  connection.schema_encoding = ros1 ? "ros1msg" : "ros2msg";
  connection.schema = std::string(rest.substr(newline + 1, nul - newline - 1));
  std::unique_ptr<odocal::bag::MessageDecoder> decoder;
  std::string error;
  if (!odocal::bag::MessageDecoder::Create(connection, &decoder, &error)) {
    return 0;
  }
  const auto* payload = reinterpret_cast<const uint8_t*>(rest.data()) + nul + 1;
  const size_t payload_size = rest.size() - nul - 1;
  odocal::bag::Value value;
  if (!decoder->Decode(payload, payload_size, &value, &error)) return 0;
  // The field paths an import config names.
  for (const char* text : {"header.stamp",
                           "position[left_wheel_joint]",
                           "drivers[0].measured_travel",
                           "pose.position.x"}) {
    odocal::bag::FieldPath path;
    if (!odocal::bag::FieldPath::Parse(text, &path, &error)) continue;
    const odocal::bag::Value* found = path.Resolve(value, &error);
    double seconds = 0.0;
    if (found != nullptr) odocal::bag::StampSeconds(*found, &seconds, &error);
  }
  return 0;
}
