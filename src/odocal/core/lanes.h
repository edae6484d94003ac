// Two doubles operated on together (one SSE2 register, baseline x86-64):
// a number type for the kinematics template whose two lanes integrate two
// independent logs in lockstep. Each lane does exactly the double
// operations of its own pass (no fused multiply-add: baseline x86-64 has
// none), so it equals that pass to the bit; the two chains of dependent
// steps run in one instruction stream instead of waiting on each other.
#ifndef ODOCAL_CORE_LANES_H_
#define ODOCAL_CORE_LANES_H_

#include <cmath>

namespace odocal::internal {

struct Lanes2 {
  using Vector = double __attribute__((vector_size(16)));
  Vector v;

  Lanes2() : v{0.0, 0.0} {}
  Lanes2(double x) : v{x, x} {}  // NOLINT: T(1.0) in the template.
  Lanes2(double a, double b) : v{a, b} {}
  static Lanes2 Of(Vector v) {
    Lanes2 lanes;
    lanes.v = v;
    return lanes;
  }
  double operator[](int lane) const { return v[lane]; }
  Lanes2& operator+=(const Lanes2& b) {
    v += b.v;
    return *this;
  }
};

inline Lanes2 operator+(const Lanes2& a, const Lanes2& b) {
  return Lanes2::Of(a.v + b.v);
}
inline Lanes2 operator-(const Lanes2& a, const Lanes2& b) {
  return Lanes2::Of(a.v - b.v);
}
inline Lanes2 operator*(const Lanes2& a, const Lanes2& b) {
  return Lanes2::Of(a.v * b.v);
}

// The template's SinCos, lane by lane (std::sin and std::cos, as for a
// double).
inline void SinCos(const Lanes2& u, Lanes2* sin_u, Lanes2* cos_u) {
  *sin_u = Lanes2(std::sin(u[0]), std::sin(u[1]));
  *cos_u = Lanes2(std::cos(u[0]), std::cos(u[1]));
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_LANES_H_
