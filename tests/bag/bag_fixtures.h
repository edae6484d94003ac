// Bag fixtures for the bag tests, written inside the test by others' code
// (tests/bag/fixtures/): MCAP by @mcap/core, rosbag2 sqlite3 by Python's
// sqlite3 module holding CDR from @foxglove/rosmsg2-serialization, ROS 1 bags
// by Debian's python3-rosbag. The test states the values (a spec), the
// writers serialize them, the readers under test must give them back. A
// missing writer (node, python3-rosbag, node_modules) fails the test: the
// tools are installed by scripts/setup.
#ifndef ODOCAL_TESTS_BAG_BAG_FIXTURES_H_
#define ODOCAL_TESTS_BAG_BAG_FIXTURES_H_

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"

namespace odocal::testing {

namespace fs = std::filesystem;
using nlohmann::json;

// A directory removed with everything in it when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern =
        (fs::temp_directory_path() / "odocal-bag-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    if (!path_.empty()) fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs 'command' (a shell line); false + its output when it fails.
inline bool RunWriter(const std::string& command,
                      const fs::path& log,
                      std::string* output) {
  const int status =
      std::system((command + " >" + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  *output = command + "\n" + text.str();
  return status == 0;
}

inline std::string Quote(const fs::path& path) {
  return "'" + path.string() + "'";
}

inline fs::path FixturesDir() { return ODOCAL_BAG_FIXTURES_DIR; }

// The bytes of a file, to corrupt a fixture the way a test needs.
inline std::string ReadFileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void WriteFileBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

inline bool WriteSpec(const json& spec, const fs::path& path) {
  std::ofstream out(path);
  out << spec.dump();
  return static_cast<bool>(out);
}

// Writes 'spec' (ROS 2 values) as an MCAP file; 'options' are
// write_mcap.js flags ("--compression=zstd").
inline bool WriteMcapFixture(const json& spec,
                             const fs::path& out,
                             const std::string& options,
                             std::string* log) {
  const fs::path spec_path = out.string() + ".spec.json";
  if (!WriteSpec(spec, spec_path)) return false;
  return RunWriter(std::string(ODOCAL_NODE) + " " +
                       Quote(FixturesDir() / "write_mcap.js") + " " +
                       Quote(spec_path) + " " + Quote(out) + " " + options,
                   out.string() + ".log",
                   log);
}

// Writes 'spec' (ROS 2 values) as a rosbag2 sqlite3 directory 'out';
// 'schema' "humble" or "jazzy", 'compression' "none", "message" or "file".
inline bool WriteRos2SqliteFixture(const json& spec,
                                   const fs::path& out,
                                   const std::string& schema,
                                   const std::string& compression,
                                   int files,
                                   std::string* log) {
  const fs::path spec_path = out.string() + ".spec.json";
  const fs::path cdr_path = out.string() + ".cdr.json";
  if (!WriteSpec(spec, spec_path)) return false;
  const std::string node = ODOCAL_NODE;
  if (!RunWriter(node + " " + Quote(FixturesDir() / "write_cdr.js") + " " +
                     Quote(spec_path) + " " + Quote(cdr_path) +
                     (compression == "message" ? " --zstd-messages" : ""),
                 out.string() + ".cdr.log",
                 log)) {
    return false;
  }
  return RunWriter(std::string(ODOCAL_PYTHON3) + " " +
                       Quote(FixturesDir() / "write_ros2_sqlite.py") + " " +
                       Quote(cdr_path) + " " + Quote(out) +
                       " --schema=" + schema + " --compression=" + compression +
                       " --files=" + std::to_string(files) + " --node=" + node,
                   out.string() + ".log",
                   log);
}

// Writes 'spec' (ROS 1 values) as a ROS 1 bag; 'compression' "none", "bz2"
// or "lz4".
inline bool WriteRos1Fixture(const json& spec,
                             const fs::path& out,
                             const std::string& compression,
                             const std::string& options,
                             std::string* log) {
  const fs::path spec_path = out.string() + ".spec.json";
  if (!WriteSpec(spec, spec_path)) return false;
  return RunWriter(std::string(ODOCAL_PYTHON3) + " " +
                       Quote(FixturesDir() / "write_ros1.py") + " " +
                       Quote(spec_path) + " " + Quote(out) +
                       " --compression=" + compression + " " + options,
                   out.string() + ".log",
                   log);
}

// The values the fixtures carry, known to the test.
struct WheelSample {
  int64_t t_ns;
  double left_rad;
  double right_rad;
  int64_t left_ticks;  // Beyond 2^53 for some samples: int64 must be exact.
  uint16_t raw;        // A 16-bit counter that wraps.
};

struct PoseSample {
  int64_t t_ns;
  double x_m, y_m, z_m;
  double qx, qy, qz, qw;
};

inline std::vector<WheelSample> MakeWheelSamples(int n) {
  std::vector<WheelSample> samples;
  for (int k = 0; k < n; ++k) {
    const int64_t t_ns = int64_t{1700000000} * 1000000000 + k * 20000000 + 7;
    samples.push_back({t_ns,
                       0.01 * k + 0.1,
                       -0.03 * k - 1.0 / 3.0,
                       (int64_t{1} << 53) + 2 * k + 1,
                       static_cast<uint16_t>(65530 + 3 * k)});
  }
  return samples;
}

inline std::vector<PoseSample> MakePoseSamples(int n) {
  std::vector<PoseSample> samples;
  for (int k = 0; k < n; ++k) {
    const double yaw = 0.1 * k;
    samples.push_back({int64_t{1700000000} * 1000000000 + k * 10000000 + 3,
                       std::cos(yaw),
                       std::sin(yaw),
                       0.05 * k,
                       0.0,
                       0.0,
                       std::sin(yaw / 2),
                       std::cos(yaw / 2)});
  }
  return samples;
}

// A vendor message type that exists only in the file.
inline constexpr char kVendorType[] = "acme_msgs/DriverStates";
inline std::string VendorDefinition(bool ros2) {
  return std::string(ros2 ? "std_msgs/Header header\n" : "Header header\n") +
         "DriverState[] drivers  # left, right\n"
         "uint32 MAX_DRIVERS=4\n"
         "float32 bus_voltage_v\n"
         "================================================================"
         "================\n"
         "MSG: acme_msgs/DriverState\n"
         "# One wheel driver.\n"
         "string name\n"
         "int64 measured_travel  # encoder ticks\n"
         "uint16 encoder_raw\n"
         "bool fault\n" +
         (ros2 ? "============================================================="
                 "==="
                 "================\n"
                 "MSG: std_msgs/Header\n"
                 "builtin_interfaces/Time stamp\n"
                 "string frame_id\n"
                 "============================================================="
                 "==="
                 "================\n"
                 "MSG: builtin_interfaces/Time\n"
                 "int32 sec\n"
                 "uint32 nanosec\n"
               : "============================================================="
                 "==="
                 "================\n"
                 "MSG: std_msgs/Header\n"
                 "uint32 seq\n"
                 "time stamp\n"
                 "string frame_id\n");
}

inline json Stamp(int64_t t_ns, bool ros2) {
  const int64_t sec = t_ns / 1000000000;
  const int64_t nsec = t_ns % 1000000000;
  return ros2 ? json{{"sec", sec}, {"nanosec", nsec}}
              : json{{"secs", sec}, {"nsecs", nsec}};
}

inline json Header(int64_t t_ns, const std::string& frame, bool ros2) {
  json header = {{"stamp", Stamp(t_ns, ros2)}, {"frame_id", frame}};
  if (!ros2) header["seq"] = 0;
  return header;
}

// JointState on /joint_states, PoseStamped on /mocap/pose and the vendor
// message on /drivers, interleaved in time order. ROS 2 (CDR) or ROS 1
// values.
inline json MakeSpec(const std::vector<WheelSample>& wheels,
                     const std::vector<PoseSample>& poses,
                     bool ros2,
                     bool with_vendor = true) {
  json spec;
  spec["topics"] = json::array(
      {{{"topic", "/joint_states"}, {"type", "sensor_msgs/JointState"}},
       {{"topic", "/mocap/pose"}, {"type", "geometry_msgs/PoseStamped"}}});
  if (with_vendor) {
    spec["topics"].push_back({{"topic", "/drivers"},
                              {"type", kVendorType},
                              {"definition", VendorDefinition(ros2)}});
  }
  std::vector<std::pair<int64_t, json>> messages;
  for (const WheelSample& w : wheels) {
    messages.push_back({w.t_ns,
                        {{"topic", "/joint_states"},
                         {"log_time_ns", std::to_string(w.t_ns + 500)},
                         {"value",
                          {{"header", Header(w.t_ns, "base_link", ros2)},
                           {"name", {"left_wheel_joint", "right_wheel_joint"}},
                           {"position", {w.left_rad, w.right_rad}},
                           {"velocity", json::array()},
                           {"effort", json::array()}}}}});
    if (!with_vendor) continue;
    // JSON numbers beyond 2^53 lose digits in JavaScript: strings there.
    const json ticks =
        ros2 ? json(std::to_string(w.left_ticks)) : json(w.left_ticks);
    messages.push_back({w.t_ns + 1,
                        {{"topic", "/drivers"},
                         {"log_time_ns", std::to_string(w.t_ns + 600)},
                         {"value",
                          {{"header", Header(w.t_ns, "", ros2)},
                           {"drivers",
                            {{{"name", "left"},
                              {"measured_travel", ticks},
                              {"encoder_raw", w.raw},
                              {"fault", false}},
                             {{"name", "right"},
                              {"measured_travel", ros2 ? json("-5") : json(-5)},
                              {"encoder_raw", 0},
                              {"fault", true}}}},
                           {"bus_voltage_v", 24.5}}}}});
  }
  for (const PoseSample& p : poses) {
    messages.push_back(
        {p.t_ns,
         {{"topic", "/mocap/pose"},
          {"log_time_ns", std::to_string(p.t_ns + 900)},
          {"value",
           {{"header", Header(p.t_ns, "world", ros2)},
            {"pose",
             {{"position", {{"x", p.x_m}, {"y", p.y_m}, {"z", p.z_m}}},
              {"orientation",
               {{"x", p.qx}, {"y", p.qy}, {"z", p.qz}, {"w", p.qw}}}}}}}}});
  }
  std::stable_sort(
      messages.begin(), messages.end(), [](const auto& a, const auto& b) {
        return a.first < b.first;
      });
  spec["messages"] = json::array();
  for (auto& m : messages) spec["messages"].push_back(std::move(m.second));
  return spec;
}

// One decoded message of a bag.
struct DecodedMessage {
  std::string topic;
  int64_t log_time_ns;
  bag::Value value;
};

// Opens 'path' and decodes every message; false + error on any failure.
inline bool ReadAndDecode(const fs::path& path,
                          std::vector<DecodedMessage>* messages,
                          std::string* error) {
  std::unique_ptr<bag::BagReader> reader = bag::OpenBag(path, error);
  if (reader == nullptr) return false;
  std::map<int, std::unique_ptr<bag::MessageDecoder>> decoders;
  std::map<int, std::string> topics;
  for (const bag::Connection& connection : reader->connections()) {
    if (!bag::MessageDecoder::Create(
            connection, &decoders[connection.id], error)) {
      return false;
    }
    topics[connection.id] = connection.topic;
  }
  bool ok = true;
  const bool read = reader->ReadMessages(
      [&](const bag::Message& message) {
        DecodedMessage decoded{
            topics[message.connection_id], message.log_time_ns, {}};
        ok = decoders[message.connection_id]->Decode(
            message.data, message.size, &decoded.value, error);
        messages->push_back(std::move(decoded));
        return ok;
      },
      error);
  return read && ok;
}

// Reading and decoding 'path' must fail with a one-line message: returns it.
inline std::string ReadError(const fs::path& path) {
  std::vector<DecodedMessage> messages;
  std::string error;
  EXPECT_FALSE(ReadAndDecode(path, &messages, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  return error;
}

inline const bag::Value* At(const bag::Value& root, const std::string& path) {
  bag::FieldPath parsed;
  std::string error;
  EXPECT_TRUE(bag::FieldPath::Parse(path, &parsed, &error)) << error;
  const bag::Value* value = parsed.Resolve(root, &error);
  EXPECT_NE(value, nullptr) << path << ": " << error;
  return value;
}

inline int64_t IntegerAt(const bag::Value& root, const std::string& path) {
  const bag::Value* value = At(root, path);
  if (value == nullptr) return -1;
  EXPECT_TRUE(value->is_integer) << path;
  return value->integer;
}

inline double NumberAt(const bag::Value& root, const std::string& path) {
  const bag::Value* value = At(root, path);
  return value == nullptr ? std::nan("") : value->number;
}

inline std::string TextAt(const bag::Value& root, const std::string& path) {
  const bag::Value* value = At(root, path);
  return value == nullptr ? std::string() : value->text;
}

// Checks that the decoded messages are exactly those of MakeSpec: every
// value the writers were given, compared with ==. Doubles and int64 travel
// through CDR and ROS 1 serialisation bit for bit, so no tolerance applies;
// float32 fields are compared with the float the writer had to round to.
inline void ExpectSpecValues(const std::vector<DecodedMessage>& messages,
                             const std::vector<WheelSample>& wheels,
                             const std::vector<PoseSample>& poses,
                             bool ros2,
                             bool with_vendor = true) {
  std::vector<const DecodedMessage*> joints, drivers, mocap;
  for (const DecodedMessage& m : messages) {
    if (m.topic == "/joint_states") joints.push_back(&m);
    if (m.topic == "/drivers") drivers.push_back(&m);
    if (m.topic == "/mocap/pose") mocap.push_back(&m);
  }
  ASSERT_EQ(joints.size(), wheels.size());
  ASSERT_EQ(drivers.size(), with_vendor ? wheels.size() : 0u);
  ASSERT_EQ(mocap.size(), poses.size());
  const std::string sec = ros2 ? "header.stamp.sec" : "header.stamp.secs";
  const std::string nsec = ros2 ? "header.stamp.nanosec" : "header.stamp.nsecs";
  for (size_t k = 0; k < wheels.size(); ++k) {
    const WheelSample& w = wheels[k];
    const bag::Value& joint = joints[k]->value;
    EXPECT_EQ(joints[k]->log_time_ns, w.t_ns + 500);
    EXPECT_EQ(IntegerAt(joint, sec), w.t_ns / 1000000000);
    EXPECT_EQ(IntegerAt(joint, nsec), w.t_ns % 1000000000);
    EXPECT_EQ(TextAt(joint, "header.frame_id"), "base_link");
    EXPECT_EQ(NumberAt(joint, "position[left_wheel_joint]"), w.left_rad);
    EXPECT_EQ(NumberAt(joint, "position[right_wheel_joint]"), w.right_rad);
    EXPECT_EQ(NumberAt(joint, "position[1]"), w.right_rad);
    if (!with_vendor) continue;
    const bag::Value& driver = drivers[k]->value;
    EXPECT_EQ(drivers[k]->log_time_ns, w.t_ns + 600);
    EXPECT_EQ(IntegerAt(driver, "drivers[0].measured_travel"), w.left_ticks);
    EXPECT_EQ(IntegerAt(driver, "drivers[1].measured_travel"), -5);
    EXPECT_EQ(IntegerAt(driver, "drivers[0].encoder_raw"), w.raw);
    EXPECT_EQ(IntegerAt(driver, "drivers[0].fault"), 0);
    EXPECT_EQ(IntegerAt(driver, "drivers[1].fault"), 1);
    EXPECT_EQ(TextAt(driver, "drivers[1].name"), "right");
    EXPECT_EQ(NumberAt(driver, "bus_voltage_v"), static_cast<float>(24.5));
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    const PoseSample& p = poses[k];
    const bag::Value& pose = mocap[k]->value;
    EXPECT_EQ(mocap[k]->log_time_ns, p.t_ns + 900);
    double stamp_s = 0.0;
    std::string error;
    const bag::Value* stamp = At(pose, "header.stamp");
    ASSERT_NE(stamp, nullptr);
    EXPECT_TRUE(bag::StampSeconds(*stamp, &stamp_s, &error)) << error;
    // The stamp as double seconds: sec + nanosec * 1e-9 rounds to the
    // double nearest; 1e-6 s is far below any odometry sample interval.
    constexpr double kStampTolerance_s = 1e-6;
    EXPECT_NEAR(stamp_s, static_cast<double>(p.t_ns) * 1e-9, kStampTolerance_s);
    EXPECT_EQ(TextAt(pose, "header.frame_id"), "world");
    EXPECT_EQ(NumberAt(pose, "pose.position.x"), p.x_m);
    EXPECT_EQ(NumberAt(pose, "pose.position.y"), p.y_m);
    EXPECT_EQ(NumberAt(pose, "pose.position.z"), p.z_m);
    EXPECT_EQ(NumberAt(pose, "pose.orientation.z"), p.qz);
    EXPECT_EQ(NumberAt(pose, "pose.orientation.w"), p.qw);
  }
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_BAG_BAG_FIXTURES_H_
