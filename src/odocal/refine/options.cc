// The refinement options table and its one setter (refinement_options.h).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "odocal/files.h"
#include "odocal/refinement_options.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;
using Kind = RefinementOptionKind;

constexpr double kUnlimited = std::numeric_limits<double>::infinity();

// The double 'text' spells; false for anything else, NaN and infinities.
bool ParseFinite(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE &&
         std::isfinite(*value);
}

// The field a number option sets, or null.
double* NumberField(const std::string& name, RefinementOptions* o) {
  ParameterBox& box = o->box;
  if (name == "loss_scale_m") return &o->loss_scale_m;
  if (name == "e_b_min") return &box.e_b_min;
  if (name == "e_b_max") return &box.e_b_max;
  if (name == "e_d_min") return &box.e_d_min;
  if (name == "e_d_max") return &box.e_d_max;
  if (name == "e_s_min") return &box.e_s_min;
  if (name == "e_s_max") return &box.e_s_max;
  if (name == "segment_distance_m") return &o->segmentation.max_distance_m;
  if (name == "segment_turn_rad") return &o->segmentation.max_turn_rad;
  if (name == "max_clock_offset_s") return &o->max_clock_offset_s;
  return nullptr;
}

const RefinementOptionInfo* Find(const std::string& name) {
  for (const RefinementOptionInfo& info : RefinementOptionTable()) {
    if (name == info.name) return &info;
  }
  return nullptr;
}

}  // namespace

const std::vector<RefinementOptionInfo>& RefinementOptionTable() {
  static const std::vector<RefinementOptionInfo> table = {
      {"loss", Kind::kText, "refined: robust loss none|huber|cauchy"},
      {"loss_scale_m",
       Kind::kNumber,
       "refined: scale of the robust loss in metres (<= 0: automatic from "
       "the position std)"},
      {"max_iterations",
       Kind::kInteger,
       "refined: maximum Ceres iterations per solve (<= 100000)"},
      {"start",
       Kind::kText,
       "refined: start strategy global (grid over the box, then the best "
       "minima) or given (the closed-form start only)"},
      {"e_b_min", Kind::kNumber, "refined: lower bound of E_b"},
      {"e_b_max", Kind::kNumber, "refined: upper bound of E_b"},
      {"e_d_min", Kind::kNumber, "refined: lower bound of E_d"},
      {"e_d_max", Kind::kNumber, "refined: upper bound of E_d"},
      {"e_s_min", Kind::kNumber, "refined: lower bound of E_s (trajectories)"},
      {"e_s_max", Kind::kNumber, "refined: upper bound of E_s (trajectories)"},
      {"segment_distance_m",
       Kind::kNumber,
       "refined: trajectory segments end at the first rest after this "
       "distance (0: one segment per run, rest to rest)"},
      {"segment_turn_rad",
       Kind::kNumber,
       "refined: ... or after this absolute turn (0: no limit)"},
      {"estimate_sensor_mount",
       Kind::kBool,
       "refined: estimate the pose of the ground-truth sensor in the base "
       "frame (x_m, y_m, yaw_rad, any yaw) where the dataset does not fix "
       "it; held with a reason where the trajectories do not separate it "
       "or do not ask for it (false: the identity)"},
      {"max_clock_offset_s",
       Kind::kNumber,
       "refined: estimate the ground truth's clock offset within +- this "
       "many seconds where the dataset does not fix it (0: held at 0; at "
       "most 60)"},
  };
  return table;
}

bool SetRefinementOption(const std::string& name,
                         const std::string& text,
                         RefinementOptions* options,
                         std::string* error) {
  const RefinementOptionInfo* info = Find(name);
  if (info == nullptr) return Fail(error, name + ": unknown refinement option");
  const std::string got = ", got \"" + text + "\"";
  switch (info->kind) {
    case Kind::kText:
      if (name == "loss" && !ParseLossType(text, &options->loss)) {
        return Fail(error, "loss: expected none, huber or cauchy" + got);
      }
      if (name == "start" &&
          !ParseStartStrategy(text, &options->start_strategy)) {
        return Fail(error, "start: expected global or given" + got);
      }
      return true;
    case Kind::kBool:
      if (text != "true" && text != "false") {
        return Fail(error, name + ": expected true or false" + got);
      }
      options->estimate_sensor_mount = text == "true";
      return true;
    case Kind::kInteger: {
      double value = 0.0;
      if (!ParseFinite(text, &value) || value != std::floor(value) ||
          value < 1 || value > kMaxRefinementIterations) {
        return Fail(error,
                    name + ": expected a whole number in 1.." +
                        std::to_string(kMaxRefinementIterations) + got);
      }
      options->max_iterations = int(value);
      return true;
    }
    case Kind::kNumber:
      break;
  }
  double value = 0.0;
  if (!ParseFinite(text, &value)) {
    return Fail(error, name + ": expected a finite number" + got);
  }
  const bool segment = name.rfind("segment_", 0) == 0;
  if (segment && value < 0.0) {
    return Fail(
        error,
        name + ": must be >= 0 (0: no limit), got " + FormatDouble(value));
  }
  if (name == "max_clock_offset_s" && !(value >= 0.0 && value <= 60.0)) {
    return Fail(error,
                name + ": must be in [0, 60] s, got " + FormatDouble(value));
  }
  if (name.rfind("e_", 0) == 0 && !(value > 0.0)) {
    return Fail(error, name + ": must be > 0, got " + FormatDouble(value));
  }
  *NumberField(name, options) = segment && value == 0.0 ? kUnlimited : value;
  return true;
}

std::string RefinementOptionValue(const RefinementOptions& options,
                                  const std::string& name) {
  const RefinementOptionInfo* info = Find(name);
  if (info == nullptr) return "";
  switch (info->kind) {
    case Kind::kText:
      return name == "loss" ? LossTypeName(options.loss)
                            : StartStrategyName(options.start_strategy);
    case Kind::kBool:
      return options.estimate_sensor_mount ? "true" : "false";
    case Kind::kInteger:
      return std::to_string(options.max_iterations);
    case Kind::kNumber:
      break;
  }
  RefinementOptions copy = options;
  const double value = *NumberField(name, &copy);
  return std::isinf(value) ? "0" : FormatDouble(value);
}

}  // namespace odocal
