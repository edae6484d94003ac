// The digit-by-digit number readers behind ParseDouble and ParseInt64
// (io/csv.h), inline for the row parsers of the run logs (io/run_logs.cc),
// which read the fields of a row as they split it.
//
// std::from_chars is the reference for every accepted text and value. The
// short forms are read here: counts of at most 18 digits (they cannot
// overflow) and decimals "[-]digits[.digits]" whose digits, as an integer,
// are exact in a double (Clinger's fast path, below). Everything else goes
// to ParseDouble / ParseInt64 and from_chars.
#ifndef ODOCAL_IO_CSV_NUMBER_H_
#define ODOCAL_IO_CSV_NUMBER_H_

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>

#include "odocal/io/csv.h"

namespace odocal::internal {

// Exact powers of ten: 10^k is a double for k <= 22.
inline constexpr double kExactPowersOfTen[] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The longest prefix of [p, end) of the form "[-]digits[.digits]": 'stop'
// is the byte after it. 'exact' when it has a digit on each side of a
// point (if any), at most 19 digits, digits m <= 2^53 read as an integer and
// at most 22 after the point: then m and 10^k are exact doubles and their
// quotient, rounded once by the division, is the correctly rounded value
// that from_chars gives (Clinger's fast path); 'value' is it.
struct ShortDecimal {
  const char* stop = nullptr;
  bool exact = false;
  double value = 0.0;
};

inline ShortDecimal ScanShortDecimal(const char* p, const char* end) {
  ShortDecimal result;
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  const char* const first_digit = p;
  uint64_t digits = 0;  // Wraps past 19 digits, which are not exact anyway.
  for (; p != end; ++p) {
    const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
    if (digit > 9) break;
    digits = 10 * digits + digit;
  }
  const std::ptrdiff_t num_integer_digits = p - first_digit;
  std::ptrdiff_t num_fraction_digits = 0;
  bool point = false;
  if (p != end && *p == '.' && num_integer_digits > 0) {
    point = true;
    const char* const first_fraction_digit = ++p;
    for (; p != end; ++p) {
      const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
      if (digit > 9) break;
      digits = 10 * digits + digit;
    }
    num_fraction_digits = p - first_fraction_digit;
  }
  result.stop = p;
  // "1." and ".5" go to from_chars.
  if (num_integer_digits == 0 || (point && num_fraction_digits == 0) ||
      num_integer_digits + num_fraction_digits > 19 ||
      digits > (uint64_t{1} << 53) || num_fraction_digits > 22) {
    return result;
  }
  const double magnitude =
      static_cast<double>(digits) / kExactPowersOfTen[num_fraction_digits];
  result.exact = true;
  result.value = negative ? -magnitude : magnitude;
  return result;
}

// The end of the field that starts at or before 'p': the next ',' or 'end'.
inline const char* FieldEnd(const char* p, const char* end) {
  const void* comma = std::memchr(p, ',', static_cast<size_t>(end - p));
  return comma == nullptr ? end : static_cast<const char*>(comma);
}

// An optional '-' and 1 to 18 digits from 'p': 'stop' is the byte after the
// digits; 'exact' when the form matched.
struct ShortCount {
  const char* stop = nullptr;
  bool exact = false;
  int64_t value = 0;
};

inline ShortCount ScanShortCount(const char* p, const char* end) {
  ShortCount result;
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  const char* const first_digit = p;
  uint64_t magnitude = 0;  // Wraps past 19 digits, which are not exact.
  for (; p != end; ++p) {
    const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
    if (digit > 9) break;
    magnitude = 10 * magnitude + digit;
  }
  result.stop = p;
  const std::ptrdiff_t num_digits = p - first_digit;
  if (num_digits == 0 || num_digits > 18) return result;
  result.exact = true;
  const int64_t signed_magnitude = static_cast<int64_t>(magnitude);
  result.value = negative ? -signed_magnitude : signed_magnitude;
  return result;
}

// The field that starts at 'begin' and ends at the next ',' or 'end', read
// as ParseDouble / ParseInt64 read it (so a field with blanks around it is
// no number); returns the position after it (its ',' or 'end'), or null
// when it is no number.
inline const char* ParseDoubleField(const char* begin,
                                    const char* end,
                                    double* value) {
  const ShortDecimal decimal = ScanShortDecimal(begin, end);
  if (decimal.stop == end || *decimal.stop == ',') {
    if (decimal.exact) {
      *value = decimal.value;
      return decimal.stop;
    }
    // Digits with a '-' and a point only: the from_chars that ParseDouble
    // would call, without scanning the field again.
    const std::from_chars_result result =
        std::from_chars(begin, decimal.stop, *value);
    if (result.ec == std::errc() && result.ptr == decimal.stop) {
      return decimal.stop;
    }
  }
  const char* const field_end = FieldEnd(decimal.stop, end);
  return ParseDouble(std::string_view(begin, field_end - begin), value)
             ? field_end
             : nullptr;
}

inline const char* ParseInt64Field(const char* begin,
                                   const char* end,
                                   int64_t* value) {
  const ShortCount count = ScanShortCount(begin, end);
  if (count.exact && (count.stop == end || *count.stop == ',')) {
    *value = count.value;
    return count.stop;
  }
  const char* const field_end = FieldEnd(count.stop, end);
  return ParseInt64(std::string_view(begin, field_end - begin), value)
             ? field_end
             : nullptr;
}

}  // namespace odocal::internal

#endif  // ODOCAL_IO_CSV_NUMBER_H_
