// The grid screen's passes (docs/refinement.md, "Global start"), all in
// one place: each log compressed into merged arcs (CompressForScreen), the
// compressed logs integrated at many parameter points at once with a
// polynomial sin/cos (PolynomialSinCos, in the lanes of lanes.h), and a
// bound on each end position's error against the exact pass (the merging's
// and the sin/cos's). What the screen does with them: problem.h
// (ScreenCostsWithBound: the costs and their bounds) and global_start.h
// (the grid and the decisions the bounds allow).
//
// Units & frames: metres, radians, encoder counts; poses from the origin of
// each log (frame b0).
#ifndef ODOCAL_REFINE_PASSES_SCREEN_H_
#define ODOCAL_REFINE_PASSES_SCREEN_H_

#include <cmath>
#include <initializer_list>
#include <vector>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/refine/passes/indexed_passes.h"
#include "odocal/refine/passes/lanes.h"
#include "odocal/refine/passes/logs.h"
#include "odocal/types.h"

namespace odocal::internal {

// The largest error of PolynomialSinCos: relative for the sine, absolute
// for the cosine (tests/refine/passes/screen_test.cc measures it against libm:
// below 3e-16 on [-pi/4, pi/4] and 3.5e-16 on [-pi/2, pi/2]).
constexpr double kPolynomialSinCosError = 1e-15;

// The Taylor polynomials of sin and cos to degree 15 (sine) and 16
// (cosine), whose truncation is below 5e-17 for |u| <= pi/4 (u^2 <= pi^2 /
// 16), in every lane; u2 = u * u.
template <int N>
void QuarterTurnSinCos(const Lanes<N>& u,
                       const Lanes<N>& u2,
                       Lanes<N>* sin_u,
                       Lanes<N>* cos_u) {
  // (-1)^k / (2k + 1)! and (-1)^k / (2k)!, Horner in u^2.
  Lanes<N> s(-1.0 / 1307674368000.0);
  for (double c : {1.0 / 6227020800.0,
                   -1.0 / 39916800.0,
                   1.0 / 362880.0,
                   -1.0 / 5040.0,
                   1.0 / 120.0,
                   -1.0 / 6.0}) {
    s = Lanes<N>(c) + u2 * s;
  }
  Lanes<N> c(1.0 / 20922789888000.0);
  for (double k : {-1.0 / 87178291200.0,
                   1.0 / 479001600.0,
                   -1.0 / 3628800.0,
                   1.0 / 40320.0,
                   -1.0 / 720.0,
                   1.0 / 24.0}) {
    c = Lanes<N>(k) + u2 * c;
  }
  *sin_u = u + u * u2 * s;
  *cos_u = (Lanes<N>(1.0) - Lanes<N>(0.5) * u2) + u2 * u2 * c;
}

// sin and cos of every lane in one pass of vector operations: the
// polynomials of QuarterTurnSinCos for |u| <= pi/4, and at u / 2 with the
// double angle (sin u = 2 s c, cos u = (c - s)(c + s)) for pi/4 < |u| <=
// pi/2 (a merged turn of the grid screen); lanes beyond that (or not
// finite) from libm. Not equal to std::sin / std::cos to the bit: for the
// grid screen's tables, whose bound allows for kPolynomialSinCosError.
template <int N>
void PolynomialSinCos(const Lanes<N>& u, Lanes<N>* sin_u, Lanes<N>* cos_u) {
  const Lanes<N> u2 = u * u;
  const auto quarter = LessOrEqual(u2, Lanes<N>(M_PI * M_PI / 16.0));
  bool all_quarter = true;
  for (int i = 0; i < N; ++i) all_quarter &= IsSet(quarter, i);
  if (all_quarter) {
    QuarterTurnSinCos(u, u2, sin_u, cos_u);
    return;
  }
  const Lanes<N> v = Select(quarter, u, Lanes<N>(0.5) * u);
  Lanes<N> s, c;
  QuarterTurnSinCos(v, v * v, &s, &c);
  const Lanes<N> doubled_sin = Lanes<N>(2.0) * s * c;
  const Lanes<N> doubled_cos = (c - s) * (c + s);
  *sin_u = Select(quarter, s, doubled_sin);
  *cos_u = Select(quarter, c, doubled_cos);
  const auto half = LessOrEqual(u2, Lanes<N>(M_PI * M_PI / 4.0));
  for (int i = 0; i < N; ++i) {
    if (!IsSet(half, i)) {
      sin_u->v[i] = std::sin(u[i]);
      cos_u->v[i] = std::cos(u[i]);
    }
  }
}

// PolynomialSinCos as the sin/cos of MakeArcIncrement
// (diff_drive_kinematics.h): the screen's tables.
struct PolynomialSinCosOf {
  template <int N>
  void operator()(const Lanes<N>& u, Lanes<N>* sin_u, Lanes<N>* cos_u) const {
    PolynomialSinCos(u, sin_u, cos_u);
  }
};

// How far kPolynomial can move a log's end position from kLibm's (metres),
// for a log whose counts sum to abs_left_counts, abs_right_counts in
// absolute value. Each step's (cos, sin) of its half-turn is off by at most
// e = kPolynomialSinCosError (and its chord by 2 e relative); the heading,
// carried by two such rotations a step, by at most 2 m e after m steps
// since its last resync (m <= kArcStateResyncSteps); so the position by at
// most (2 kArcStateResyncSteps + 4) e sum |chord|, and
// sum |chord| <= (k_L abs_left_counts + k_R abs_right_counts) / 2.
double PolynomialTrigBound(const WheelScales<double>& scales,
                           double abs_left_counts,
                           double abs_right_counts);

// A log compressed for the grid screen: runs of samples in which both
// wheels travel the same way (forward or backward), and runs in which they
// turn against each other the same way, merged into one arc each, and the
// parameter-free factor of the bound on the end-position error that the
// merging makes (segment_predictions.cc derives both kinds):
//   |p_compressed - p_exact| <= ScreenBoundScale(nominal, E) * bound_counts2.
// The heading is exact (linear in the counts). Samples without motion stay
// arcs of their own.
struct ScreenLog {
  std::vector<CountIncrement> arcs;
  double bound_counts2 = 0.0;
};

// Merges runs of at most kMaxScreenArcSamples samples while a run's bound
// factor stays below max_arc_bound_counts2.
ScreenLog CompressForScreen(const std::vector<CountIncrement>& increments,
                            double max_arc_bound_counts2);

// k_L k_R / b max(E_d, 1 / E_d) of the wheel scales at 'errors' (metres per
// count^2): the parameter part of the screen bound.
double ScreenBoundScale(const RobotParams& nominal, const double* errors);

// The screen's logs of a problem: each log compressed (CompressForScreen,
// at most 1 mm per merged arc at the nominal robot) and indexed at the
// first Integrate, with the factors of its bound.
class ScreenLogs {
 public:
  ScreenLogs(std::vector<IncrementsPtr> logs, const RobotParams& nominal);

  // Every log integrated at each of 'points' ([E_b, E_d, E_s] each) with
  // the polynomial sin/cos (Trigonometry::kPolynomial), and the bound on
  // each end position's error against the exact pass (metres: the
  // merging's and the sin/cos's), into poses and bounds_m [point][log]
  // (flat, num logs per point).
  void Integrate(const std::vector<const double*>& points,
                 std::vector<Pose2T<double>>* poses,
                 std::vector<double>* bounds_m);

 private:
  // Per log: the merging's factor (ScreenLog::bound_counts2) and the
  // counts of the polynomial sin/cos's (PolynomialTrigBound).
  struct Bound {
    double counts2;
    double abs_left_counts, abs_right_counts;
  };
  const std::vector<IncrementsPtr> logs_;
  const RobotParams nominal_;
  IndexedLogs indexed_;  // Empty (begin empty) until the first Integrate.
  std::vector<Bound> bounds_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_PASSES_SCREEN_H_
