// N doubles operated on together (Lanes<2>: one SSE2 register, baseline
// x86-64; Lanes<4>: one AVX2 register, in code compiled for it): a number
// type for the kinematics template whose lanes integrate independent logs
// (or parameter points) in lockstep. Each lane does exactly the double
// operations of its own pass (no fused multiply-add: neither baseline x86-64
// nor AVX2 has one), so it equals that pass to the bit; the chains of
// dependent steps run in one instruction stream instead of waiting on each
// other.
//
// Two implementations of the same operations: GCC's vector extensions where
// the compiler is g++, and portable C++ (an array of N doubles, a loop per
// operation) elsewhere or when CMake's ODOCAL_PORTABLE_LANES asks for it
// (src/CMakeLists.txt). clang++ (the sanitizer build, scripts/build) defines
// __GNUC__ too but lacks GCC's __builtin_shuffle: it takes the portable
// path. Both do the same double operations in every lane, so both equal the
// scalar passes to the bit (tests/refine/passes/).
#ifndef ODOCAL_REFINE_PASSES_LANES_H_
#define ODOCAL_REFINE_PASSES_LANES_H_

#include <cmath>

#include "odocal/core/diff_drive_kinematics.h"

#if defined(__GNUC__) && !defined(__clang__) && !defined(ODOCAL_PORTABLE_LANES)
#define ODOCAL_VECTOR_LANES 1
#endif

namespace odocal::internal {

#if defined(ODOCAL_VECTOR_LANES)

// GCC's vector of N doubles (the attribute takes no template argument),
// aligned to its size everywhere: without AVX enabled GCC would align a
// 32-byte vector to 16 bytes only, while code compiled for AVX2 assumes 32
// (and so does the allocator, which then uses aligned new).
template <int N>
struct LaneVector;
template <>
struct LaneVector<2> {
  typedef double Type __attribute__((vector_size(2 * sizeof(double))));
};
template <>
struct LaneVector<4> {
  typedef double Type
      __attribute__((vector_size(4 * sizeof(double)), aligned(32)));
};

template <int N>
struct Lanes {
  using Vector = typename LaneVector<N>::Type;
  Vector v;

  Lanes() : v{} {}
  Lanes(double x) {  // NOLINT: T(1.0) in the template.
    for (int i = 0; i < N; ++i) v[i] = x;
  }
  static Lanes Of(const Vector& v) {
    Lanes lanes;
    lanes.v = v;
    return lanes;
  }
  double operator[](int lane) const { return v[lane]; }
  Lanes& operator+=(const Lanes& b) {
    v += b.v;
    return *this;
  }
};

using Lanes2 = Lanes<2>;
using Lanes4 = Lanes<4>;

template <int N>
Lanes<N> operator+(const Lanes<N>& a, const Lanes<N>& b) {
  return Lanes<N>::Of(a.v + b.v);
}
template <int N>
Lanes<N> operator-(const Lanes<N>& a, const Lanes<N>& b) {
  return Lanes<N>::Of(a.v - b.v);
}
template <int N>
Lanes<N> operator*(const Lanes<N>& a, const Lanes<N>& b) {
  return Lanes<N>::Of(a.v * b.v);
}
template <int N>
Lanes<N> operator/(const Lanes<N>& a, const Lanes<N>& b) {
  return Lanes<N>::Of(a.v / b.v);
}

// A row of N doubles read as one vector (may_alias: it reads doubles). The
// row must be aligned to the vector (16 or 32 bytes): aligned loads are
// whole loads (GCC splits unaligned 32-byte ones). An out-parameter:
// returning a 32-byte vector by value is an ABI question outside AVX code.
template <int N>
void LoadRow(const double* row, typename LaneVector<N>::Type* out) {
  typedef typename LaneVector<N>::Type Row __attribute__((may_alias));
  *out = *static_cast<const Row*>(__builtin_assume_aligned(row, sizeof(Row)));
}

// out[f] = field f of the N rows (rows[i][f] in lane i), f < N: an N x N
// transposition of N row loads (LoadRow), as shuffles instead of one load
// per lane and field.
inline void LoadTransposed(const double* const* rows, Lanes<2>* out) {
  using Mask = long long __attribute__((vector_size(16)));
  Lanes<2>::Vector a, b;
  LoadRow<2>(rows[0], &a);
  LoadRow<2>(rows[1], &b);
  out[0].v = __builtin_shuffle(a, b, Mask{0, 2});
  out[1].v = __builtin_shuffle(a, b, Mask{1, 3});
}

inline void LoadTransposed(const double* const* rows, Lanes<4>* out) {
  using V = Lanes<4>::Vector;
  using Mask = long long __attribute__((vector_size(32)));
  V r[4];
  for (int i = 0; i < 4; ++i) LoadRow<4>(rows[i], &r[i]);
  const V even01 = __builtin_shuffle(r[0], r[1], Mask{0, 4, 2, 6});
  const V odd01 = __builtin_shuffle(r[0], r[1], Mask{1, 5, 3, 7});
  const V even23 = __builtin_shuffle(r[2], r[3], Mask{0, 4, 2, 6});
  const V odd23 = __builtin_shuffle(r[2], r[3], Mask{1, 5, 3, 7});
  out[0].v = __builtin_shuffle(even01, even23, Mask{0, 1, 4, 5});
  out[1].v = __builtin_shuffle(odd01, odd23, Mask{0, 1, 4, 5});
  out[2].v = __builtin_shuffle(even01, even23, Mask{2, 3, 6, 7});
  out[3].v = __builtin_shuffle(odd01, odd23, Mask{2, 3, 6, 7});
}

// Per-lane comparisons (a vector of -1 / 0 per lane, in a struct: a
// 32-byte vector returned by value is an ABI question outside AVX code),
// their test and the select.
template <int N>
struct LaneMask {
  using Vector =
      decltype(typename Lanes<N>::Vector() < typename Lanes<N>::Vector());
  Vector m;
};
template <int N>
LaneMask<N> LessThan(const Lanes<N>& a, const Lanes<N>& b) {
  return {a.v < b.v};
}
template <int N>
LaneMask<N> LessOrEqual(const Lanes<N>& a, const Lanes<N>& b) {
  return {a.v <= b.v};
}
template <int N>
bool IsSet(const LaneMask<N>& mask, int lane) {
  return mask.m[lane] != 0;
}
template <int N>
Lanes<N> Select(const LaneMask<N>& mask, const Lanes<N>& a, const Lanes<N>& b) {
  return Lanes<N>::Of(mask.m ? a.v : b.v);
}
template <int N>
Lanes<N> operator-(const Lanes<N>& a) {
  return Lanes<N>::Of(-a.v);
}

#else  // !ODOCAL_VECTOR_LANES

// The portable lanes: an array of N doubles, each operation a loop over
// the lanes (which the compiler may vectorise: the lanes are independent,
// and every lane still does its one double operation).
template <int N>
struct alignas(N * sizeof(double)) Lanes {
  struct Vector {
    double x[N];
    double& operator[](int lane) { return x[lane]; }
    double operator[](int lane) const { return x[lane]; }
  };
  Vector v;

  Lanes() : v{} {}
  Lanes(double x) {  // NOLINT: T(1.0) in the template.
    for (int i = 0; i < N; ++i) v[i] = x;
  }
  double operator[](int lane) const { return v[lane]; }
  Lanes& operator+=(const Lanes& b) {
    for (int i = 0; i < N; ++i) v[i] += b.v[i];
    return *this;
  }
};

using Lanes2 = Lanes<2>;
using Lanes4 = Lanes<4>;

template <int N>
Lanes<N> operator+(const Lanes<N>& a, const Lanes<N>& b) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] + b.v[i];
  return r;
}
template <int N>
Lanes<N> operator-(const Lanes<N>& a, const Lanes<N>& b) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] - b.v[i];
  return r;
}
template <int N>
Lanes<N> operator*(const Lanes<N>& a, const Lanes<N>& b) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] * b.v[i];
  return r;
}
template <int N>
Lanes<N> operator/(const Lanes<N>& a, const Lanes<N>& b) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = a.v[i] / b.v[i];
  return r;
}

template <int N>
Lanes<N> operator-(const Lanes<N>& a) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = -a.v[i];
  return r;
}

// out[f] = field f of the N rows (rows[i][f] in lane i), f < N.
template <int N>
void LoadTransposed(const double* const* rows, Lanes<N>* out) {
  for (int f = 0; f < N; ++f) {
    for (int i = 0; i < N; ++i) out[f].v[i] = rows[i][f];
  }
}

// Per-lane comparisons, their test and the select.
template <int N>
struct LaneMask {
  bool set[N];
  bool operator[](int lane) const { return set[lane]; }
};
template <int N>
LaneMask<N> LessThan(const Lanes<N>& a, const Lanes<N>& b) {
  LaneMask<N> m;
  for (int i = 0; i < N; ++i) m.set[i] = a.v[i] < b.v[i];
  return m;
}
template <int N>
LaneMask<N> LessOrEqual(const Lanes<N>& a, const Lanes<N>& b) {
  LaneMask<N> m;
  for (int i = 0; i < N; ++i) m.set[i] = a.v[i] <= b.v[i];
  return m;
}
template <int N>
bool IsSet(const LaneMask<N>& mask, int lane) {
  return mask[lane];
}
template <int N>
Lanes<N> Select(const LaneMask<N>& mask, const Lanes<N>& a, const Lanes<N>& b) {
  Lanes<N> r;
  for (int i = 0; i < N; ++i) r.v[i] = mask[i] ? a.v[i] : b.v[i];
  return r;
}

#endif  // ODOCAL_VECTOR_LANES

// A lane times a double in every lane (the template's scale * count).
template <int N>
Lanes<N> operator*(const Lanes<N>& a, double b) {
  return a * Lanes<N>(b);
}

// The template's SinCos, lane by lane (std::sin and std::cos, as for a
// double).
template <int N>
void SinCos(const Lanes<N>& u, Lanes<N>* sin_u, Lanes<N>* cos_u) {
  for (int i = 0; i < N; ++i) {
    sin_u->v[i] = std::sin(u[i]);
    cos_u->v[i] = std::cos(u[i]);
  }
}

// SincFromSin (diff_drive_kinematics.h) of every lane, with the same
// operations (SincTaylor for |u| < kSincTaylorThreshold, else sin u / u),
// as lane operations and a select: the template's sinc when it runs on
// lanes.
template <int N>
Lanes<N> SincFromSin(const Lanes<N>& u, const Lanes<N>& sin_u) {
  const Lanes<N> zero;
  const auto small = LessThan(Select(LessThan(u, zero), -u, u),
                              Lanes<N>(kSincTaylorThreshold));
  // A denominator of 1 where the Taylor series is taken (u may be 0 there).
  const Lanes<N> divisor = Select(small, Lanes<N>(1.0), u);
  return Select(small, SincTaylor(u * u), sin_u / divisor);
}

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PASSES_LANES_H_
