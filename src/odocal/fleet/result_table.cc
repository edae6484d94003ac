// FormatResultTable: the comparison table `odocal calibrate` prints. Text
// from the dataset (its name, run ids in a reason) goes through
// PrintableText.
#include <charconv>
#include <cmath>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "odocal/calibration.h"
#include "odocal/fleet/text_format.h"

namespace odocal {
namespace {

using internal::FormatFloat;

constexpr size_t kColumnWidth = 12;
constexpr size_t kEMaxColumnWidth = 14;

std::string Fixed(double value, int decimals) {
  return internal::FormatFixed(value, decimals, "-");
}

// printf "%+.3e", or "-" when not finite.
std::string Signed(double value) {
  if (!std::isfinite(value)) return "-";
  char buffer[32];
  const std::to_chars_result end = std::to_chars(
      buffer, std::end(buffer), value, std::chars_format::scientific, 3);
  const std::string text(buffer, end.ptr);
  return text[0] == '-' ? text : "+" + text;
}

std::string Pad(const std::string& text, size_t width = kColumnWidth) {
  if (text.size() >= width) return text + " ";
  return text + std::string(width - text.size(), ' ');
}

std::string PadLeft(const std::string& text, size_t width = kColumnWidth) {
  if (text.size() >= width) return " " + text;
  return std::string(width - text.size(), ' ') + text;
}

// The lines above the table: dataset, nominal robot, return errors, E_max.
void FormatHeader(const CalibrationResult& result, std::ostringstream* out) {
  // Names come from user files: printed, never acted on by the terminal.
  *out << "dataset " << PrintableText(result.dataset_name);
  if (!result.dataset_format.empty()) {
    *out << " (" << PrintableText(result.dataset_format) << ")";
  }
  const bool motions = result.type == ExperimentType::kRelativeMotions;
  if (motions) {
    *out << ": " << result.num_trajectories << " relative-motions run"
         << (result.num_trajectories == 1 ? "" : "s");
  } else {
    *out << ": " << result.num_cw << " CW + " << result.num_ccw << " CCW runs";
    if (result.num_trajectories > 0) {
      *out << ", " << result.num_trajectories << " trajectories";
    }
  }
  if (result.type == ExperimentType::kUmbmark) {
    *out << ", side " << FormatFloat(result.side_m) << " m";
  }
  *out << "\n";
  const RobotParams& nominal = result.nominal;
  *out << "nominal: b = " << FormatFloat(nominal.wheelbase_m)
       << " m, D_L = " << FormatFloat(nominal.wheel_diameter_left_m)
       << " m, D_R = " << FormatFloat(nominal.wheel_diameter_right_m) << " m";
  // A relative-motions dataset counts radians (counts_per_rev 2 pi).
  if (!motions)
    *out << ", " << FormatFloat(nominal.counts_per_rev) << " counts/rev";
  *out << "\n";
  if (result.return_errors) {
    const ReturnErrors& e = *result.return_errors;
    *out << "return errors (centre of gravity): CW x = " << Fixed(e.x_cw_m, 6)
         << " m, y = " << Fixed(e.y_cw_m, 6)
         << " m; CCW x = " << Fixed(e.x_ccw_m, 6)
         << " m, y = " << Fixed(e.y_ccw_m, 6) << " m\n";
  }
  if (result.before) {
    *out << "E_max,syst before correction: "
         << Fixed(result.before->e_max_syst_m, 6) << " m\n";
  }
  *out << "\n";
}

void FormatColumnTitles(bool has_truth, std::ostringstream* out) {
  *out << Pad("method");
  for (const char* title : {"E_b", "E_d", "wheelbase_m", "D_L_m", "D_R_m"}) {
    *out << PadLeft(title);
  }
  *out << PadLeft("E_max_after_m", kEMaxColumnWidth);
  if (has_truth) *out << PadLeft("E_b-truth") << PadLeft("E_d-truth");
  *out << "\n";
}

// The E_b, E_d and corrected robot columns.
std::string RobotColumns(double e_b, double e_d, const RobotParams& robot) {
  return PadLeft(Fixed(e_b, 8)) + PadLeft(Fixed(e_d, 8)) +
         PadLeft(Fixed(robot.wheelbase_m, 7)) +
         PadLeft(Fixed(robot.wheel_diameter_left_m, 7)) +
         PadLeft(Fixed(robot.wheel_diameter_right_m, 7));
}

// The refinement's std (and E_s) after its table row, or "".
std::string RefinementTableNote(const RefinementResult& r) {
  std::ostringstream out;
  if (r.usable) {
    out << "  E_b +- " << Fixed(r.e_b_std, 8) << ", E_d +- "
        << Fixed(r.e_d_std, 8);
  }
  if (r.estimated_scale) {
    out << ", E_s = " << Fixed(r.e_s, 8);
    if (r.usable) out << " +- " << Fixed(r.e_s_std, 8);
  }
  if (r.sensor_mount_estimated) {
    const double kDegPerRad = 180.0 / M_PI;  // Degrees at the output only.
    out << ", sensor mount x = " << Fixed(r.sensor_mount.x_m, 4) << " +- "
        << Fixed(r.sensor_mount_std.x_m, 4)
        << " m, y = " << Fixed(r.sensor_mount.y_m, 4) << " +- "
        << Fixed(r.sensor_mount_std.y_m, 4)
        << " m, yaw = " << Fixed(kDegPerRad * r.sensor_mount.yaw_rad, 3)
        << " +- " << Fixed(kDegPerRad * r.sensor_mount_std.yaw_rad, 3)
        << " deg";
  }
  if (r.clock_offset_estimated) {
    out << ", clock offset = " << Fixed(r.clock_offset_s, 4) << " +- "
        << Fixed(r.clock_offset_s_std, 4) << " s";
  }
  return out.str();
}

// A warning line when the refinement found a second minimum that explains
// the data equally well, or "".
std::string AmbiguityWarning(const std::string& method,
                             const RefinementResult& r) {
  if (!r.ambiguous || !r.has_runner_up) return "";
  return "  WARNING: " + method +
         " is ambiguous: a second minimum E_b = " + Fixed(r.runner_up.e_b, 8) +
         ", E_d = " + Fixed(r.runner_up.e_d, 8) + " (cost " +
         FormatFloat(r.runner_up.cost) + " vs " + FormatFloat(r.final_cost) +
         ") explains the data equally well within the noise\n";
}

void FormatMethodRow(const MethodEstimate& estimate,
                     const CalibrationResult& result,
                     std::ostringstream* out) {
  *out << Pad(estimate.method);
  if (!estimate.usable) {
    *out << " failed: " << PrintableText(estimate.reason) << "\n";
    return;
  }
  *out << RobotColumns(estimate.e_b, estimate.e_d, estimate.corrected)
       << PadLeft(estimate.after ? Fixed(estimate.after->e_max_syst_m, 6)
                                 : std::string("-"),
                  kEMaxColumnWidth);
  if (result.has_truth) {
    *out << PadLeft(Signed(estimate.e_b - result.truth.e_b))
         << PadLeft(Signed(estimate.e_d - result.truth.e_d));
  }
  if (estimate.refinement) {
    *out << RefinementTableNote(estimate.refinement->result);
  }
  *out << "\n";
  if (estimate.refinement) {
    *out << AmbiguityWarning(estimate.method, estimate.refinement->result);
  }
}

void FormatTruthRow(const CalibrationResult& result, std::ostringstream* out) {
  const RobotParams actual =
      ApplyErrors(result.nominal, result.truth, result.truth_model);
  *out << Pad("truth")
       << RobotColumns(result.truth.e_b, result.truth.e_d, actual) << "  ("
       << DiameterModelName(result.truth_model) << " model";
  if (result.truth.e_s != 1.0) {
    *out << ", E_s = " << FormatFloat(result.truth.e_s);
  }
  *out << ")\n";
}

}  // namespace

std::string FormatResultTable(const CalibrationResult& result) {
  std::ostringstream out;
  FormatHeader(result, &out);
  FormatColumnTitles(result.has_truth, &out);
  for (const MethodEstimate& estimate : result.estimates) {
    FormatMethodRow(estimate, result, &out);
  }
  if (result.has_truth) FormatTruthRow(result, &out);
  return out.str();
}

}  // namespace odocal
