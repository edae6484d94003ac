// Tests of the inline number readers (io/csv_number.h) against
// std::from_chars, the reference for every value they give.
#include "odocal/io/csv_number.h"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "gtest/gtest.h"

namespace odocal {
namespace {

// The double's bits: equal values and equal signs of zero.
uint64_t Bits(double value) {
  uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

// Checks that ScanShortDecimal, bounded by the text's end and reading up to
// a "\n" in a longer buffer, reads all of 'text' and gives from_chars'
// double; returns false (and fails) when not.
bool ReadsAsFromChars(const std::string& text) {
  const char* const end = text.data() + text.size();
  const internal::ShortDecimal bounded =
      internal::ScanShortDecimal(text.data(), end);
  // Then digits, which the reading must not take for the text's.
  const std::string line = text + "\n12345678,1";
  const internal::ShortDecimal unbounded =
      internal::ScanShortDecimal<false>(line.data(), line.data() + line.size());
  double expected = 0.0;
  const std::from_chars_result reference =
      std::from_chars(text.data(), end, expected);
  EXPECT_EQ(reference.ec, std::errc()) << text;
  EXPECT_EQ(reference.ptr, end) << text;
  EXPECT_TRUE(bounded.exact) << text;
  EXPECT_EQ(bounded.stop, end) << text;
  EXPECT_EQ(Bits(bounded.value), Bits(expected)) << text;
  EXPECT_TRUE(unbounded.exact) << text;
  EXPECT_EQ(unbounded.stop, line.data() + text.size()) << text;
  EXPECT_EQ(Bits(unbounded.value), Bits(expected)) << text;
  return reference.ec == std::errc() && bounded.exact && unbounded.exact &&
         Bits(bounded.value) == Bits(expected) &&
         Bits(unbounded.value) == Bits(expected);
}

// "d...d" with a point before its last 'k' digits ("0.5" for k = 1 and
// "5"), 'digits' unsigned, no leading zeros but one before the point.
std::string WithPoint(const std::string& digits, int k) {
  if (k == 0) return digits;
  std::string padded = digits;
  if (static_cast<int>(padded.size()) <= k) {
    padded.insert(0, static_cast<size_t>(k + 1) - padded.size(), '0');
  }
  padded.insert(padded.size() - static_cast<size_t>(k), ".");
  return padded;
}

// Decimals of 17 to 19 digits (m > 2^53, RoundedQuotient) and shorter ones
// (Clinger's path), random and as written by "%.17g" for the times of a
// 10 Hz log (0.30000000000000004): the same double as from_chars, bounded
// or not. 60 000 texts.
TEST(ScanShortDecimal, ReadsRandomAndLogDecimalsAsFromChars) {
  std::mt19937_64 random(29);
  int failures = 0;
  for (int i = 0; i < 40000 && failures < 10; ++i) {
    const int length = 1 + static_cast<int>(random() % 19);
    std::string digits(1, static_cast<char>('1' + random() % 9));
    while (static_cast<int>(digits.size()) < length) {
      digits += static_cast<char>('0' + random() % 10);
    }
    // At most 19 digits in all, a leading "0." included.
    int k = static_cast<int>(random() % static_cast<uint64_t>(length + 1));
    if (k == 19) k = 18;
    const std::string text = (i % 2 == 0 ? "" : "-") + WithPoint(digits, k);
    if (!ReadsAsFromChars(text)) ++failures;
  }
  double t_s = 0.0;
  char text[32];
  for (int i = 0; i < 20000 && failures < 10; ++i) {
    t_s += 0.1;
    std::snprintf(text, sizeof(text), "%.17g", t_s);
    if (!ReadsAsFromChars(text)) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

// The ties: decimals that are exactly the midpoint between two adjacent
// doubles (an odd multiple of half an ulp, written out in at most 19
// digits) round to the even one, as from_chars does; the decimals one unit
// of their last digit below and above round down and up. 3 x 20 000 texts.
TEST(ScanShortDecimal, RoundsMidpointsToEvenAsFromChars) {
  std::mt19937_64 random(53);
  int failures = 0;
  int ties = 0;
  for (int i = 0; i < 20000 && failures < 10; ++i) {
    // Midpoint = (2 s + 1) * 2^e for a significand s in [2^52, 2^53): its
    // digits are (2 s + 1) * 2^e for e >= 0, (2 s + 1) * 5^-e after -e
    // decimal places for e < 0.
    const uint64_t s = (uint64_t{1} << 52) + random() % (uint64_t{1} << 52);
    const int e = static_cast<int>(random() % 11) - 3;  // [-3, 7].
    internal::Uint128 m = 2 * internal::Uint128{s} + 1;
    int k = 0;
    for (int j = 0; j < e; ++j) m *= 2;
    for (int j = 0; j < -e; ++j, ++k) m *= 5;
    if (m + 1 >= internal::Uint128{10000000000000000000ull}) continue;
    const uint64_t digits = static_cast<uint64_t>(m);
    ++ties;
    for (const uint64_t neighbour : {digits - 1, digits, digits + 1}) {
      if (!ReadsAsFromChars(WithPoint(std::to_string(neighbour), k))) {
        ++failures;
      }
    }
    // A midpoint rounds to the even significand: from_chars' rule checked
    // by hand too, for the ones with an integer value (e = 0).
    if (e == 0) {
      const std::string text = std::to_string(digits);
      const internal::ShortDecimal tie =
          internal::ScanShortDecimal(text.data(), text.data() + text.size());
      const uint64_t even = (s % 2 == 0) ? 2 * s : 2 * s + 2;
      EXPECT_EQ(tie.value, static_cast<double>(even)) << digits;
    }
  }
  EXPECT_GT(ties, 15000);
  EXPECT_EQ(failures, 0);
}

// Near-ties no 19-digit decimal can write exactly: the 18-place decimals
// just below and just above the midpoint X = (2 s + 1) * 2^-54 between the
// doubles s * 2^-53 and (s + 1) * 2^-53 in [0.5, 1) lie within 10^-18 of
// it (an ulp there is 2^-53, 1.1e-16), often closer than the bits of the
// quotient below the rounding bit can tell (then only the division's
// remainder does): they round down and up. X * 10^18 = (2 s + 1) * 5^18 /
// 2^36 exactly. 2 x 20 000 texts.
TEST(ScanShortDecimal, RoundsDecimalsNextToAMidpointAwayFromIt) {
  std::mt19937_64 random(54);
  constexpr uint64_t kFivePow18 = 3814697265625ull;
  int failures = 0;
  for (int i = 0; i < 20000 && failures < 10; ++i) {
    const uint64_t s = (uint64_t{1} << 52) + random() % (uint64_t{1} << 52);
    const internal::Uint128 scaled =
        (2 * internal::Uint128{s} + 1) * kFivePow18;  // X * 10^18 * 2^36.
    const uint64_t below = static_cast<uint64_t>(scaled >> 36);
    for (const uint64_t digits : {below, below + 1}) {
      std::string text = std::to_string(digits);
      text.insert(0, 18 - text.size(), '0');
      text.insert(0, "0.");
      if (!ReadsAsFromChars(text)) ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

// The limits of the form: 19 digits are read, 20 go to from_chars (not
// exact); "1." and ".5" are not read; 10^19 - 1 and the smallest 19-digit
// fraction are.
TEST(ScanShortDecimal, ReadsAtMostNineteenDigits) {
  for (const std::string text : {"9999999999999999999",
                                 "0.000000000000000001",
                                 "999999999.9999999999",
                                 "9007199254740993",
                                 "-18446744073.70955161",
                                 "1.000000000000000001"}) {
    ReadsAsFromChars(text);
  }
  for (const std::string text :
       {"12345678901234567890", "0.0000000000000000001", "1.", ".5", "-"}) {
    const internal::ShortDecimal decimal =
        internal::ScanShortDecimal(text.data(), text.data() + text.size());
    EXPECT_FALSE(decimal.exact) << text;
  }
}

}  // namespace
}  // namespace odocal
