// The strict number parsers of io/csv.h, ParseDouble and ParseInt64: the
// short forms by io/csv_number.h (a log of 1000 rows holds 3000 numbers and
// from_chars costs about 190 instructions each), the rest by from_chars.
#include "odocal/io/csv_number.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "odocal/io/csv.h"  // IWYU pragma: associated

namespace odocal::internal {
namespace {

// from_chars takes no '+': skip one, but not "+-1" or "++1". False when
// nothing is left.
bool SkipPlusSign(const char** begin, const char* end) {
  if (*begin != end && **begin == '+') {
    ++*begin;
    if (*begin != end && (**begin == '+' || **begin == '-')) return false;
  }
  return *begin != end;
}

enum class NumberParse { kOk, kNotANumber, kOutOfRange };

template <typename Number>
NumberParse ParseNumber(std::string_view text, Number* value) {
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!SkipPlusSign(&begin, end)) return NumberParse::kNotANumber;
  const auto result = std::from_chars(begin, end, *value);
  if (result.ptr != end) return NumberParse::kNotANumber;
  if (result.ec == std::errc::result_out_of_range) {
    return NumberParse::kOutOfRange;
  }
  return result.ec == std::errc() ? NumberParse::kOk : NumberParse::kNotANumber;
}

}  // namespace

bool ParseDouble(std::string_view text, double* value, bool* out_of_range) {
  const char* const end = text.data() + text.size();
  const ShortDecimal decimal = ScanShortDecimal(text.data(), end);
  if (decimal.exact && decimal.stop == end) {
    *value = decimal.value;
    if (out_of_range != nullptr) *out_of_range = false;
    return true;
  }
  const NumberParse parse = ParseNumber(text, value);
  if (out_of_range != nullptr) {
    *out_of_range = parse == NumberParse::kOutOfRange;
  }
  return parse == NumberParse::kOk;
}

bool ParseFiniteDouble(std::string_view text, double* value) {
  return ParseDouble(text, value) && std::isfinite(*value);
}

bool ParseInt64(std::string_view text, int64_t* value, bool* out_of_range) {
  // The counts of a log: an optional '-' and at most 18 digits, read digit by
  // digit (a third of from_chars' instructions); anything else (a '+', 19
  // digits, not a number) goes to from_chars.
  const char* const end = text.data() + text.size();
  const ShortCount count = ScanShortCount(text.data(), end);
  if (count.exact && count.stop == end) {
    *value = count.value;
    if (out_of_range != nullptr) *out_of_range = false;
    return true;
  }
  const NumberParse parse = ParseNumber(text, value);
  if (out_of_range != nullptr) {
    *out_of_range = parse == NumberParse::kOutOfRange;
  }
  return parse == NumberParse::kOk;
}

}  // namespace odocal::internal
