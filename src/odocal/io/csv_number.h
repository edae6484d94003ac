// The digit-by-digit number readers behind ParseDouble and ParseInt64
// (io/csv.h), inline for the row parsers of the run logs (io/run_logs.cc),
// which read the fields of a row as they split it.
//
// std::from_chars is the reference for every accepted text and value. The
// short forms are read here: counts of at most 18 digits (they cannot
// overflow) and decimals "[-]digits[.digits]" of at most 19 digits, rounded
// as from_chars rounds (Clinger's fast path, or an exact integer division,
// below). Everything else goes to ParseDouble / ParseInt64 and from_chars.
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

// 10^k as integers: 10^19 < 2^64.
inline constexpr uint64_t kPowersOfTen[] = {1ull,
                                            10ull,
                                            100ull,
                                            1000ull,
                                            10000ull,
                                            100000ull,
                                            1000000ull,
                                            10000000ull,
                                            100000000ull,
                                            1000000000ull,
                                            10000000000ull,
                                            100000000000ull,
                                            1000000000000ull,
                                            10000000000000ull,
                                            100000000000000ull,
                                            1000000000000000ull,
                                            10000000000000000ull,
                                            100000000000000000ull,
                                            1000000000000000000ull,
                                            10000000000000000000ull};

// A GCC / Clang extension (__extension__: no -Wpedantic warning).
__extension__ typedef unsigned __int128 Uint128;

// m / 10^k rounded to the nearest double, ties to even (as from_chars
// rounds), for 2^53 < m < 2^64 and 0 <= k <= 19, by exact integer
// arithmetic: with m normalised to n = m * 2^z (2^63 <= n < 2^64), the
// 128-bit division n * 2^64 = q * 10^k + r (q >= 2^63: 10^k < 2^64) gives
// m / 10^k = (q + r / 10^k) * 2^-(64 + z) exactly. The top 53 bits of q are
// the significand truncated; the next bit and whether anything below it (the
// rest of q, r) is non-zero decide the rounding. The quotient lies in
// (2^53 / 10^19, 2^64), far inside the normal doubles.
inline double RoundedQuotient(uint64_t m, int k) {
  const int z = __builtin_clzll(m);
  const Uint128 numerator = static_cast<Uint128>(m << z) << 64;
  const uint64_t divisor = kPowersOfTen[k];
  const Uint128 q = numerator / divisor;
  const bool remainder = numerator % divisor != 0;
  const uint64_t q_high = static_cast<uint64_t>(q >> 64);
  const int q_bits = q_high != 0
                         ? 128 - __builtin_clzll(q_high)
                         : 64 - __builtin_clzll(static_cast<uint64_t>(q));
  const int shift = q_bits - 54;  // >= 10: the top 54 bits of q stay.
  const uint64_t top = static_cast<uint64_t>(q >> shift);  // [2^53, 2^54).
  const Uint128 below_top = q & ((static_cast<Uint128>(1) << shift) - 1);
  const bool sticky = remainder || below_top != 0;
  uint64_t significand = top >> 1;    // [2^52, 2^53).
  int exponent = shift + 1 - 64 - z;  // value = significand * 2^exponent.
  if ((top & 1) != 0 && (sticky || (significand & 1) != 0)) {
    ++significand;
    if (significand == uint64_t{1} << 53) {
      significand >>= 1;
      ++exponent;
    }
  }
  const uint64_t bits = (static_cast<uint64_t>(exponent + 52 + 1023) << 52) |
                        (significand & ((uint64_t{1} << 52) - 1));
  double value = 0.0;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

// The longest prefix of [p, end) of the form "[-]digits[.digits]": 'stop'
// is the byte after it. 'exact' when it has a digit on each side of a
// point (if any) and at most 19 digits: their value is then the correctly
// rounded value that from_chars gives, 'value'. Digits m <= 2^53 read as an
// integer, with k of them after the point, are exact doubles, as is 10^k
// (k <= 19 <= 22), and their quotient, rounded once by the division, is the
// correctly rounded m / 10^k (Clinger's fast path); a larger m (a 17-digit
// time like 0.30000000000000004) is rounded by RoundedQuotient.
// With 'kBounded' false the text is read without looking at 'end': the
// caller knows that a byte other than a digit or '.' (a "\n") follows in
// the buffer.
struct ShortDecimal {
  const char* stop = nullptr;
  bool exact = false;
  double value = 0.0;
};

template <bool kBounded = true>
inline ShortDecimal ScanShortDecimal(const char* p, const char* end) {
  ShortDecimal result;
  const bool negative = (!kBounded || p != end) && *p == '-';
  if (negative) ++p;
  const char* const first_digit = p;
  uint64_t digits = 0;  // Wraps past 19 digits, which are not exact anyway.
  for (; !kBounded || p != end; ++p) {
    const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
    if (digit > 9) break;
    digits = 10 * digits + digit;
  }
  const std::ptrdiff_t num_integer_digits = p - first_digit;
  std::ptrdiff_t num_fraction_digits = 0;
  bool point = false;
  if ((!kBounded || p != end) && *p == '.' && num_integer_digits > 0) {
    point = true;
    const char* const first_fraction_digit = ++p;
    for (; !kBounded || p != end; ++p) {
      const unsigned digit = static_cast<unsigned char>(*p) - unsigned{'0'};
      if (digit > 9) break;
      digits = 10 * digits + digit;
    }
    num_fraction_digits = p - first_fraction_digit;
  }
  result.stop = p;
  // "1." and ".5" go to from_chars.
  if (num_integer_digits == 0 || (point && num_fraction_digits == 0) ||
      num_integer_digits + num_fraction_digits > 19) {
    return result;
  }
  const int k = static_cast<int>(num_fraction_digits);
  const double magnitude =
      digits <= (uint64_t{1} << 53)
          ? static_cast<double>(digits) / kExactPowersOfTen[k]
          : RoundedQuotient(digits, k);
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
// digits; 'exact' when the form matched. 'kBounded' as for ScanShortDecimal
// (a byte other than a digit follows).
struct ShortCount {
  const char* stop = nullptr;
  bool exact = false;
  int64_t value = 0;
};

template <bool kBounded = true>
inline ShortCount ScanShortCount(const char* p, const char* end) {
  ShortCount result;
  const bool negative = (!kBounded || p != end) && *p == '-';
  if (negative) ++p;
  const char* const first_digit = p;
  uint64_t magnitude = 0;  // Wraps past 19 digits, which are not exact.
  for (; !kBounded || p != end; ++p) {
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
