#include "odocal/fleet/text_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "odocal/files.h"
#include "odocal/util/utf8.h"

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

namespace {

// "4" -> "4.0"; text with a point, an exponent, "inf" or "nan" unchanged.
std::string WithDecimalPoint(std::string text) {
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

std::string FormatFloat(double value) {
  return WithDecimalPoint(FormatDouble(value));
}

std::string FormatSignificant(double value, int digits) {
  char buffer[64];  // Sign, 17 digits, point, exponent: well below 64.
  const std::to_chars_result end = std::to_chars(buffer,
                                                 std::end(buffer),
                                                 value,
                                                 std::chars_format::general,
                                                 std::clamp(digits, 1, 17));
  return std::string(buffer, end.ptr);
}

std::string FormatFloat(double value, int digits) {
  if (!std::isfinite(value) || value == 0.0) {
    return WithDecimalPoint(FormatSignificant(value, digits));
  }
  const int exponent =
      static_cast<int>(std::floor(std::log10(std::abs(value))));
  return FormatFixed(value, std::max(1, digits - 1 - exponent), "");
}

}  // namespace odocal::internal
