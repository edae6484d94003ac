#include "odocal/fleet/text_format.h"

#include <charconv>
#include <cmath>
#include <iterator>

#include "odocal/files.h"

namespace odocal::internal {

std::string FormatFixed(double value,
                        int decimals,
                        const std::string& non_finite) {
  if (!std::isfinite(value)) return non_finite;
  // |value| < 1.8e308 needs at most 309 digits before the point.
  char buffer[512];
  const std::to_chars_result end = std::to_chars(
      buffer, std::end(buffer), value, std::chars_format::fixed, decimals);
  return std::string(buffer, end.ptr);
}

std::string FormatFloat(double value) {
  std::string text = FormatDouble(value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

}  // namespace odocal::internal
