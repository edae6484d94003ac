#include "odocal/ros/messages.h"

#include <cmath>

#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

using bag::Value;

// "fields: a, b, c" of a struct, for messages.
std::string FieldNames(const Value& value) {
  std::string names;
  for (const auto& [name, field] : value.fields) {
    names += (names.empty() ? "" : ", ") + name;
  }
  return names.empty() ? "no fields" : "fields: " + names;
}

// The struct field 'name' of 'value', or false naming what is there.
bool Child(const Value& value,
           std::string_view name,
           const Value** child,
           std::string* error) {
  *child = value.Field(name);
  if (*child != nullptr) return true;
  const std::string type = value.type.empty() ? "message" : value.type;
  return Fail(error,
              "no field '" + std::string(name) + "' in " + type + " (" +
                  FieldNames(value) + ")");
}

bool Number(const Value& value,
            std::string_view name,
            double* number,
            std::string* error) {
  const Value* field = nullptr;
  if (!Child(value, name, &field, error)) return false;
  if (field->kind != Value::Kind::kNumber || !std::isfinite(field->number)) {
    return Fail(error,
                "field '" + std::string(name) + "' is not a finite number");
  }
  *number = field->number;
  return true;
}

bool Integer(const Value& value,
             std::string_view name,
             int64_t* integer,
             std::string* error) {
  const Value* field = nullptr;
  if (!Child(value, name, &field, error)) return false;
  if (field->kind != Value::Kind::kNumber || !field->is_integer) {
    return Fail(error, "field '" + std::string(name) + "' is not an integer");
  }
  *integer = field->integer;
  return true;
}

bool Text(const Value& value,
          std::string_view name,
          std::string* text,
          std::string* error) {
  const Value* field = nullptr;
  if (!Child(value, name, &field, error)) return false;
  if (field->kind != Value::Kind::kString) {
    return Fail(error, "field '" + std::string(name) + "' is not a string");
  }
  *text = field->text;
  return true;
}

std::string WithoutLeadingSlash(const std::string& frame) {
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

// Position (x, y, z) and quaternion (x, y, z, w) as a planar pose.
bool PlanarFromVectors(const Value& position,
                       const Value& rotation,
                       UpAxis up_axis,
                       Pose2* T_w_b,
                       double* up_m,
                       std::string* error) {
  double p[3], q[4];
  const char* p_names[] = {"x", "y", "z"};
  const char* q_names[] = {"x", "y", "z", "w"};
  for (int i = 0; i < 3; ++i) {
    if (!Number(position, p_names[i], &p[i], error)) return false;
  }
  for (int i = 0; i < 4; ++i) {
    if (!Number(rotation, q_names[i], &q[i], error)) return false;
  }
  const double norm =
      std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 1e-9)) return Fail(error, "orientation: zero quaternion");
  const double x = q[0] / norm, y = q[1] / norm, z = q[2] / norm,
               w = q[3] / norm;
  // First column of the rotation matrix: the body x axis in the parent frame.
  const double ax = 1.0 - 2.0 * (y * y + z * z);
  const double ay = 2.0 * (x * y + w * z);
  const double az = 2.0 * (x * z - w * y);
  if (up_axis == UpAxis::kZ) {
    *T_w_b = {p[0], p[1], std::atan2(ay, ax)};
  } else {
    *T_w_b = {p[0], -p[2], std::atan2(-az, ax)};
  }
  if (up_m != nullptr) *up_m = up_axis == UpAxis::kZ ? p[2] : p[1];
  return true;
}

}  // namespace

bool StampNs(const Value& stamp, int64_t* t_ns, std::string* error) {
  const bool ros2 = stamp.Field("sec") != nullptr;
  int64_t sec = 0, nanosec = 0;
  if (!Integer(stamp, ros2 ? "sec" : "secs", &sec, error) ||
      !Integer(stamp, ros2 ? "nanosec" : "nsecs", &nanosec, error)) {
    return false;
  }
  // Stamps beyond year 2262 do not fit int64 nanoseconds.
  constexpr int64_t kMaxSec = 9'000'000'000;
  if (sec < -kMaxSec || sec > kMaxSec || nanosec < 0 ||
      nanosec >= 1'000'000'000) {
    return Fail(error,
                "stamp out of range (sec " + std::to_string(sec) +
                    ", nanosec " + std::to_string(nanosec) + ")");
  }
  *t_ns = sec * 1'000'000'000 + nanosec;
  return true;
}

bool HeaderStampNs(const Value& message, int64_t* t_ns, std::string* error) {
  const Value* header = nullptr;
  const Value* stamp = nullptr;
  return Child(message, "header", &header, error) &&
         Child(*header, "stamp", &stamp, error) && StampNs(*stamp, t_ns, error);
}

bool JointStateAngles(const Value& message,
                      const std::string& left_joint,
                      const std::string& right_joint,
                      double* left_rad,
                      double* right_rad,
                      std::string* error) {
  const Value* names = nullptr;
  const Value* positions = nullptr;
  if (!Child(message, "name", &names, error) ||
      !Child(message, "position", &positions, error)) {
    return false;
  }
  if (names->kind != Value::Kind::kArray ||
      positions->kind != Value::Kind::kArray) {
    return Fail(error, "name and position must be arrays");
  }
  int left = -1, right = -1;
  std::string joints;
  for (size_t i = 0; i < names->elements.size(); ++i) {
    const std::string& name = names->elements[i].text;
    joints += (joints.empty() ? "" : ", ") + name;
    if (name == left_joint) left = int(i);
    if (name == right_joint) right = int(i);
  }
  if (left < 0 || right < 0) {
    return Fail(error,
                "no joint '" + (left < 0 ? left_joint : right_joint) +
                    "'; joints in the message: " +
                    (joints.empty() ? "(none)" : joints));
  }
  const size_t needed = size_t(std::max(left, right)) + 1;
  if (positions->elements.size() < needed) {
    return Fail(error,
                "position has " + std::to_string(positions->elements.size()) +
                    " values for " + std::to_string(names->elements.size()) +
                    " joints");
  }
  *left_rad = positions->elements[size_t(left)].number;
  *right_rad = positions->elements[size_t(right)].number;
  if (!std::isfinite(*left_rad) || !std::isfinite(*right_rad)) {
    return Fail(error, "wheel joint position is not finite");
  }
  return true;
}

bool PlanarPose(const Value& pose,
                UpAxis up_axis,
                Pose2* T_w_b,
                std::string* error,
                double* up_m) {
  const Value* position = nullptr;
  const Value* orientation = nullptr;
  return Child(pose, "position", &position, error) &&
         Child(pose, "orientation", &orientation, error) &&
         PlanarFromVectors(
             *position, *orientation, up_axis, T_w_b, up_m, error);
}

bool MessagePose(const Value& message,
                 TruthSource source,
                 UpAxis up_axis,
                 Pose2* T_w_b,
                 std::string* error,
                 double* up_m) {
  const Value* pose = nullptr;
  if (!Child(message, "pose", &pose, error)) return false;
  if (source == TruthSource::kOdometry &&
      !Child(*pose, "pose", &pose, error)) {  // PoseWithCovariance.
    return false;
  }
  return PlanarPose(*pose, up_axis, T_w_b, error, up_m);
}

bool TfPoses(const Value& message,
             const std::string& parent_frame,
             const std::string& child_frame,
             UpAxis up_axis,
             std::vector<StampedPose>* poses,
             std::vector<std::string>* frame_pairs,
             std::string* error) {
  const Value* transforms = nullptr;
  if (!Child(message, "transforms", &transforms, error)) return false;
  for (const Value& stamped : transforms->elements) {
    const Value* header = nullptr;
    const Value* transform = nullptr;
    const Value* translation = nullptr;
    const Value* rotation = nullptr;
    std::string parent, child;
    if (!Child(stamped, "header", &header, error) ||
        !Text(*header, "frame_id", &parent, error) ||
        !Text(stamped, "child_frame_id", &child, error)) {
      return false;
    }
    parent = WithoutLeadingSlash(parent);
    child = WithoutLeadingSlash(child);
    if (parent != WithoutLeadingSlash(parent_frame) ||
        child != WithoutLeadingSlash(child_frame)) {
      if (frame_pairs != nullptr)
        frame_pairs->push_back(parent + " -> " + child);
      continue;
    }
    StampedPose pose;
    if (!HeaderStampNs(stamped, &pose.t_ns, error) ||
        !Child(stamped, "transform", &transform, error) ||
        !Child(*transform, "translation", &translation, error) ||
        !Child(*transform, "rotation", &rotation, error) ||
        !PlanarFromVectors(
            *translation, *rotation, up_axis, &pose.T_w_b, &pose.up_m, error)) {
      return false;
    }
    poses->push_back(pose);
  }
  return true;
}

bool TickField(const bag::Value& message,
               const bag::FieldPath& path,
               int64_t* ticks,
               std::string* error) {
  const bag::Value* value = path.Resolve(message, error);
  if (value == nullptr) return false;
  if (value->kind != bag::Value::Kind::kNumber || !value->is_integer) {
    return Fail(error,
                path.text() +
                    ": not an integer field (wheels.source ticks "
                    "reads integer counters)");
  }
  *ticks = value->integer;
  return true;
}

bool AngleField(const bag::Value& message,
                const bag::FieldPath& path,
                double* rad,
                std::string* error) {
  const bag::Value* value = path.Resolve(message, error);
  if (value == nullptr) return false;
  if (value->kind != bag::Value::Kind::kNumber || value->is_integer) {
    return Fail(error,
                path.text() +
                    ": not a float field (wheels.source angle reads "
                    "float32/float64 radians; integer counters are "
                    "source ticks)");
  }
  if (!std::isfinite(value->number)) {
    return Fail(error, path.text() + ": not a finite angle");
  }
  *rad = value->number;
  return true;
}

bool ImuYawRate(const Value& message,
                double* yaw_rate_rad_s,
                std::string* error) {
  const Value* rate = nullptr;
  return Child(message, "angular_velocity", &rate, error) &&
         Number(*rate, "z", yaw_rate_rad_s, error);
}

}  // namespace odocal::internal
