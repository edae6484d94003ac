// Time differences of int64 nanosecond stamps without signed overflow: the
// stamps of a bag are read from the file and may lie anywhere in int64, so
// 'to_ns - from_ns' may not fit (undefined behaviour in C++).
//
// Units & frames: nanoseconds in, seconds out.
#ifndef ODOCAL_UTIL_TIME_SPAN_H_
#define ODOCAL_UTIL_TIME_SPAN_H_

#include <cstdint>

namespace odocal::internal {

// (to_ns - from_ns) * 1e-9: exact in int64 where the difference fits (every
// real recording), else from long double (64-bit mantissa on x86).
inline double SpanSeconds(int64_t from_ns, int64_t to_ns) {
  int64_t difference_ns = 0;
  if (!__builtin_sub_overflow(to_ns, from_ns, &difference_ns)) {
    return static_cast<double>(difference_ns) * 1e-9;
  }
  return static_cast<double>(
      (static_cast<long double>(to_ns) - static_cast<long double>(from_ns)) *
      1e-9L);
}

}  // namespace odocal::internal

#endif  // ODOCAL_UTIL_TIME_SPAN_H_
