#include "odocal/util/time_span.h"

#include <cstdint>
#include <limits>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
constexpr int64_t kMax = std::numeric_limits<int64_t>::max();

TEST(SpanSeconds, IsExactWhereTheDifferenceFitsInt64) {
  EXPECT_EQ(SpanSeconds(1700000000000000007, 1700000000020000007), 0.02);
  EXPECT_EQ(SpanSeconds(5, 3), -2e-9);
  EXPECT_EQ(SpanSeconds(0, kMax), static_cast<double>(kMax) * 1e-9);
}

// Where to - from does not fit int64 (signed overflow, undefined in C++;
// UBSan reports it), the span is still right: 2^64 - 1 ns between the
// extremes, 18446744073.709551615 s.
TEST(SpanSeconds, HasNoOverflowAtTheExtremes) {
  // Hand-derived: (2^63 - 1) - (-2^63) = 2^64 - 1 ns; its double is 2^64.
  constexpr double kFullRange_s = 18446744073.709551615;
  // Tolerance: one part in 2^52 of the value (double rounding).
  constexpr double kRelativeTolerance = 2.3e-16;
  EXPECT_NEAR(
      SpanSeconds(kMin, kMax), kFullRange_s, kFullRange_s * kRelativeTolerance);
  EXPECT_NEAR(SpanSeconds(kMax, kMin),
              -kFullRange_s,
              kFullRange_s * kRelativeTolerance);
  EXPECT_GT(SpanSeconds(-1, kMax), 0.0);
}

}  // namespace
}  // namespace odocal::internal
